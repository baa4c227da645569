// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// TUM image lists (rgb.txt, depth.txt: `timestamp path`), and the association of two of them.
#include <sstream>

#include <ifs/io/tum_lists.hpp>

#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return ifs::fuzz::expect_clean([&] {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const std::size_t half = text.find('\f');  // rgb.txt, a form feed, depth.txt (else one list twice)
    std::istringstream a(text.substr(0, half)), b(half == std::string::npos ? text : text.substr(half + 1));
    const auto rgb = ifs::parse_tum_list(a, "rgb.txt");
    const auto depth = ifs::parse_tum_list(b, "depth.txt");
    ifs::associate_tum_lists(rgb, depth, 0.02);
  });
}
