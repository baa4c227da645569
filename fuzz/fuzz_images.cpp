// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The frame decoders behind the folder sources, by file: read_color_mat and read_depth_mat on the
// bytes as a .png and as a .jpg (ifs's PNG decoder where it applies, OpenCV's otherwise).
#include <ifs/opencv/cv_adaptors.hpp>

#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  for (const char* ext : {".png", ".jpg"}) {
    const std::string path = ifs::fuzz::as_file(data, size, ext);
    ifs::fuzz::expect_clean([&] { ifs::read_color_mat(path); });
    ifs::fuzz::expect_clean([&] { ifs::read_depth_mat(path); });
  }
  return 0;
}
