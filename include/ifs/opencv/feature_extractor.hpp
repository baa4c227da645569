// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Keypoint detection and description for the pipeline: one call per frame gives the
// FrameFeatures (keypoints with valid depth, descriptors, 3D points, sharpness) that the
// pipeline keeps while the frame's window passes. Needs ifs::opencv; this header itself
// includes no OpenCV header.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include <ifs/core/feature_settings.hpp>
#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>

namespace ifs {

/// "orb", "sift", "akaze", "brisk", "surf".
const char* feature_type_name(FeatureType type) noexcept;

/// The type named `name` (case-insensitive, as feature_type_name spells it).
/// Throws InvalidArgument naming the accepted values for any other name.
FeatureType parse_feature_type(std::string_view name);

/// Whether this build can extract `type`. Always true except for SURF, which needs an
/// OpenCV with the xfeatures2d module built with the non-free algorithms enabled.
bool feature_type_available(FeatureType type) noexcept;

/// Extracts FrameFeatures from frames with one fixed FeatureSettings.
///
/// The color image (RGB or BGR as Frame::color_order says, or already one channel) is
/// converted to gray, keypoints are detected and described, the strongest `max_features` kept,
/// and each keypoint's depth looked up at the nearest depth pixel (coordinates scaled when the
/// depth image is not the size of the color image). Keypoints with valid depth in range are
/// back-projected with Frame::intrinsics (which describe the depth image) and kept, in
/// detection order. The result is deterministic: the same frame gives the same features.
///
/// A frame without texture, without valid depth or smaller than 32x32 pixels gives empty
/// features (no exception). A frame without color, with a channel count other than 1 or 3, or
/// with zero focal lengths is a bad argument (InvalidArgument). extract() may be called from
/// several threads; calls on one extractor are serialized (use one extractor per thread for
/// parallel extraction).
class FeatureExtractor {
 public:
  /// Throws InvalidArgument for settings outside their domain (see FeatureSettings) and for
  /// SURF when feature_type_available(FeatureType::kSurf) is false.
  explicit FeatureExtractor(FeatureSettings settings = {});
  ~FeatureExtractor();
  FeatureExtractor(FeatureExtractor&&) noexcept;
  FeatureExtractor& operator=(FeatureExtractor&&) noexcept;
  FeatureExtractor(const FeatureExtractor&) = delete;
  FeatureExtractor& operator=(const FeatureExtractor&) = delete;

  /// The features of `frame`; frame_index and timestamp_s are copied from it.
  FrameFeatures extract(const Frame& frame) const;

  const FeatureSettings& settings() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Sharpness of the frame's color image: the variance of the Laplacian (3x3 kernel
/// [0 1 0; 1 -4 1; 0 1 0]) of the gray image downsampled 2x by area averaging. The
/// downsampling makes it about 3x cheaper than on the full image (0.16 vs 0.5 ms at 640x480,
/// gray conversion aside) and less dominated by pixel noise and JPEG artefacts. Gray levels
/// 0..255; higher is sharper; 0 for a uniform image. Values are comparable between frames of
/// the same size and camera only. Throws InvalidArgument as FeatureExtractor::extract does
/// for a frame without usable color.
double image_sharpness(const Frame& frame);

}  // namespace ifs
