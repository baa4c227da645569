// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Helpers of the image decoder tests: a file's bytes, and pixel-for-pixel equality of images.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include <opencv2/core.hpp>

namespace ifs::test {

inline std::vector<unsigned char> bytes_of(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Same size, same type, every sample equal.
inline bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a.reshape(1) != b.reshape(1)) == 0;
}

}  // namespace ifs::test
