// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// What kind of image a file's bytes begin as: the signatures the decoders (image_codec.cpp) and
// the completeness checks of the readers (image_io.cpp) dispatch on. Internal to ifs_opencv.
#pragma once

#include <algorithm>
#include <cctype>
#include <vector>

namespace ifs::detail {

/// The PNG signature: 89 'PNG' CR LF 1A LF.
inline bool is_png(const std::vector<unsigned char>& b) {
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  return b.size() >= 8 && std::equal(sig, sig + 8, b.begin());
}

/// A JPEG's start-of-image marker (FF D8) and the next marker's FF.
inline bool is_jpeg(const std::vector<unsigned char>& b) {
  return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF;
}

/// A binary PNM: P5 (grey) or P6 (colour) and white space.
inline bool is_pnm(const std::vector<unsigned char>& b) {
  return b.size() >= 3 && b[0] == 'P' && (b[1] == '5' || b[1] == '6') && std::isspace(b[2]);
}

}  // namespace ifs::detail
