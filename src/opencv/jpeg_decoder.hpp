// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// JPEG decoding through TurboJPEG (Debian libturbojpeg0-dev; the same libjpeg-turbo OpenCV
// decodes with, so the same pixels), for its errors: OpenCV's imdecode lets libjpeg print a
// warning that names no file and returns the damaged image. Internal to ifs_opencv.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ifs::detail {

/// Decodes a baseline or progressive JPEG as CV_8UC3 (BGR) or, for a greyscale one, CV_8UC1:
/// what cv::imdecode(IMREAD_UNCHANGED) gives. Throws InputError naming `path` for a file
/// libjpeg cannot decode, or whose data ends early ("premature end of data segment": the
/// lower part of the image would be grey); libjpeg's other warnings (extraneous bytes before a
/// marker) leave a whole image and are accepted. An empty Mat for a colour space it does not
/// convert (CMYK), which the caller decodes otherwise. With `grey`, always CV_8UC1: the luma as
/// decoded (what cv::imdecode(IMREAD_GRAYSCALE) gives).
cv::Mat decode_jpeg(const std::vector<unsigned char>& jpeg, const std::string& path, bool grey = false);

}  // namespace ifs::detail
