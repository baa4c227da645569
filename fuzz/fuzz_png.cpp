// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// ifs's own PNG decoder (src/opencv/png_decoder.cpp, libdeflate) on the bytes as given.
#include <vector>

#include "../src/opencv/png_decoder.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return ifs::fuzz::expect_clean([&] {
    const std::vector<unsigned char> png(data, data + size);
    ifs::detail::decode_png(png, "fuzz.png");
  });
}
