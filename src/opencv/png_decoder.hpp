// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// A PNG decoder for the images RGB-D data sets store (16-bit grey depth, 8-bit grey or RGB
// colour), inflating with libdeflate: about twice as fast as OpenCV's libpng on 7-Scenes depth
// (bench/bench_decode.cpp). Internal to ifs_opencv.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ifs::detail {

/// Decodes `png` when it is a non-interlaced PNG of 16-bit or 8-bit grey, or 8-bit RGB (as
/// CV_16UC1, CV_8UC1, CV_8UC3 in BGR order, the layout cv::imdecode gives); an empty Mat for
/// any other PNG (other depths, palettes, alpha, interlacing), which the caller decodes
/// otherwise. Throws InputError naming `path` for a corrupt file: a bad signature, chunk, CRC,
/// header, compressed stream or filter, or pixel data of the wrong size.
cv::Mat decode_png(const std::vector<unsigned char>& png, const std::string& path);

}  // namespace ifs::detail
