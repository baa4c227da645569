// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Image encoding and decoding in memory without OpenCV's imgcodecs module (whose GDAL, HEIF,
// OpenEXR, ... dependencies cost every process about 0.1 s of dynamic loading): PNG through
// ifs's libdeflate decoder and libspng (Debian libspng-dev), JPEG through TurboJPEG (Debian
// libturbojpeg0-dev), binary PGM / PPM by hand. The layouts are cv::imdecode's and
// cv::imencode's: colour in BGR order, 16-bit where the file is.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ifs {

/// Decodes a PNG, JPEG or binary PNM (P5 grey, P6 colour; 8 or 16 bits) held in `bytes`, as
/// cv::imdecode(IMREAD_UNCHANGED) would: CV_8U or CV_16U, 1 channel (grey), 3 (BGR) or 4
/// (BGRA: PNG with alpha); palette PNGs are expanded to BGR(A). Throws InputError naming `path`
/// when the bytes are no such image, are corrupt or truncated.
cv::Mat decode_image(const std::vector<unsigned char>& bytes, const std::string& path);

/// The same image as 8-bit grey, as cv::imdecode(IMREAD_GRAYSCALE) gives it: a JPEG's luma as
/// decoded; a colour PNG as OpenCV has libpng convert it (0.299 R + 0.587 G + 0.114 B in
/// linear light, through 8-bit gamma 2.2 tables); a colour PPM by OpenCV's 14-bit Rec. 601 weights;
/// 16-bit samples reduced to their high byte.
cv::Mat decode_image_grey(const std::vector<unsigned char>& bytes, const std::string& path);

/// PNG bytes of `image`: CV_8U with 1, 3 (BGR) or 4 (BGRA) channels, or CV_16U with 1 or 3
/// (BGR); zlib `compression` level 0-9. Throws InvalidArgument for another type or level.
std::vector<unsigned char> encode_png(const cv::Mat& image, int compression = 6);

/// JPEG bytes of `image` (CV_8UC3 BGR or CV_8UC1 grey) at `quality` 1-100, 4:2:0 chroma.
/// Throws InvalidArgument for another type or quality, std::runtime_error when TurboJPEG fails.
std::vector<unsigned char> encode_jpeg(const cv::Mat& image, int quality = 90);

}  // namespace ifs
