// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <thread>

#include <gtest/gtest.h>

#include <ifs/core/threads.hpp>

namespace ifs {
namespace {

TEST(Threads, APositiveCountIsKeptAndZeroOrLessMeansEveryCore) {
  EXPECT_EQ(resolve_threads(1), 1u);
  EXPECT_EQ(resolve_threads(3), 3u);
  const unsigned all = std::thread::hardware_concurrency() ? std::thread::hardware_concurrency() : 1u;
  EXPECT_EQ(resolve_threads(0), all);
  EXPECT_EQ(resolve_threads(-2), all);
}

}  // namespace
}  // namespace ifs
