// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// TUM trajectories (`timestamp tx ty tz qx qy qz qw`): read_tum, as `ifs eval` reads them.
#include <sstream>

#include <ifs/io/tum_io.hpp>

#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return ifs::fuzz::expect_clean([&] {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    ifs::read_tum(in, "fuzz.txt");
  });
}
