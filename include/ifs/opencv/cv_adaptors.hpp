// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// OpenCV adaptors: cv::Mat <-> ifs::Frame without copying pixels, and the checked image
// readers the folder sources use. This header includes OpenCV (opencv2/core.hpp); the rest
// of ifs's public headers do not.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include <ifs/core/camera.hpp>
#include <ifs/core/error.hpp>
#include <ifs/core/frame.hpp>

namespace ifs {

namespace detail {

/// What a wrapped frame's Frame::storage holds: the Mat headers, whose reference counts keep
/// the pixels alive.
struct MatFramePixels {
  cv::Mat color;
  cv::Mat depth;
};

}  // namespace detail

/// A frame whose views point into `color` and `depth` without copying a pixel. The Mats'
/// headers are kept in Frame::storage, so pixels allocated by OpenCV (imread, clone, ...) live
/// as long as the frame or a copy of it does. A Mat over a foreign buffer (cv::Mat(h, w, type,
/// ptr)) does not own it: then the caller keeps the buffer alive. Writing to the Mats later
/// changes the frame's pixels.
///
/// color: CV_8UC3 in `order` (OpenCV decodes to BGR, the default) or empty.
/// depth: CV_16UC1 raw units of `metres_per_unit` metres, or CV_32FC1 metres, or empty.
/// Intrinsics with width/height 0 take the size of the depth image (else of the color image).
/// Throws InvalidArgument for other Mat types.
inline Frame wrap(const cv::Mat& color, const cv::Mat& depth, double metres_per_unit,
                  const PinholeIntrinsics& k, std::size_t index, double timestamp_s,
                  ColorOrder order = ColorOrder::kBGR) {
  if (!color.empty() && color.type() != CV_8UC3)
    throw InvalidArgument("ifs::wrap: color must be CV_8UC3, found type " + std::to_string(color.type()));
  if (!depth.empty() && depth.type() != CV_16UC1 && depth.type() != CV_32FC1)
    throw InvalidArgument("ifs::wrap: depth must be CV_16UC1 or CV_32FC1, found type " +
                          std::to_string(depth.type()));
  if (color.dims > 2 || depth.dims > 2) throw InvalidArgument("ifs::wrap: Mats must be 2-dimensional");
  auto px = std::make_shared<detail::MatFramePixels>();
  px->color = color;  // header copies: reference counts, no pixels
  px->depth = depth;
  Frame f;
  f.index = index;
  f.timestamp_s = timestamp_s;
  f.color_order = order;
  if (!px->color.empty())
    f.color = ImageView<const std::uint8_t>(px->color.ptr<std::uint8_t>(), px->color.cols, px->color.rows, 3,
                                            std::ptrdiff_t(px->color.step1()));
  if (!px->depth.empty()) {
    if (px->depth.type() == CV_16UC1) {
      f.depth.raw = ImageView<const std::uint16_t>(px->depth.ptr<std::uint16_t>(), px->depth.cols,
                                                   px->depth.rows, 1, std::ptrdiff_t(px->depth.step1()));
      f.depth.metres_per_unit = metres_per_unit;
    } else {
      f.depth.metres = ImageView<const float>(px->depth.ptr<float>(), px->depth.cols, px->depth.rows, 1,
                                              std::ptrdiff_t(px->depth.step1()));
    }
  }
  f.intrinsics = k;
  if (f.intrinsics.width <= 0 || f.intrinsics.height <= 0) {
    const cv::Mat& ref = depth.empty() ? color : depth;
    f.intrinsics.width = ref.cols;
    f.intrinsics.height = ref.rows;
  }
  f.storage = std::move(px);
  return f;
}

/// A cv::Mat header over a frame's color pixels (CV_8UC3 in f.color_order; empty when the
/// frame has no color). No copy: valid while the frame (or its storage) lives; do not write.
inline cv::Mat color_mat(const Frame& f) {
  if (f.color.empty()) return {};
  return cv::Mat(f.color.height, f.color.width, CV_8UC(f.color.channels),
                 const_cast<std::uint8_t*>(f.color.data),
                 std::size_t(f.color.row_stride) * sizeof(std::uint8_t));
}

/// A cv::Mat header over a frame's depth: CV_16UC1 raw units (scale f.depth.metres_per_unit)
/// or CV_32FC1 metres; empty when the frame has no depth. No copy, as color_mat.
inline cv::Mat depth_mat(const Frame& f) {
  if (f.depth.is_raw())
    return cv::Mat(f.depth.raw.height, f.depth.raw.width, CV_16UC1,
                   const_cast<std::uint16_t*>(f.depth.raw.data),
                   std::size_t(f.depth.raw.row_stride) * sizeof(std::uint16_t));
  if (!f.depth.metres.empty())
    return cv::Mat(f.depth.metres.height, f.depth.metres.width, CV_32FC1,
                   const_cast<float*>(f.depth.metres.data),
                   std::size_t(f.depth.metres.row_stride) * sizeof(float));
  return {};
}

/// Reads a color image (JPEG, PNG, binary PPM or PGM; decode_image in image_codec.hpp) as
/// CV_8UC3 BGR, decoding it once. 8-bit gray and BGRA images are converted to BGR. Throws InputError naming `path` when the file is missing
/// or empty, when a JPEG lacks its end-of-image marker or a PNG its IEND chunk (truncated
/// files, which OpenCV would otherwise decode partially), when a binary PNM holds fewer pixel
/// bytes than its header says, when the image cannot be decoded, or when it is not 8-bit.
cv::Mat read_color_mat(const std::string& path);

/// Reads a depth image as CV_16UC1 (PNG, or binary PGM "P5" with maxval > 255, which is
/// big-endian by the format; other formats, TIFF among them, are refused). Same checks as
/// read_color_mat; an image that is not 16-bit single-channel throws InputError naming it.
cv::Mat read_depth_mat(const std::string& path);

}  // namespace ifs
