// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The ONI container scanner (src/openni2/oni_scan.cpp): the structural walk that explains why a
// recording cannot be played, before OpenNI2 ever sees it.
#include "../src/openni2/oni_format.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ifs::fuzz::as_file(data, size, ".oni");
  return ifs::fuzz::expect_clean([&] { ifs::oni_detail::scan_oni(path); });
}
