// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The plan of `ifs compare --plan FILE` (JSON): src/cli/compare_plan.cpp.
#include "../src/cli/compare_plan.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ifs::fuzz::as_file(data, size, ".json");
  return ifs::fuzz::expect_clean([&] { ifs::cli::read_plan(path); });
}
