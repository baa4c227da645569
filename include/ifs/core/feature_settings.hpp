// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// FeatureType and FeatureSettings: how keypoints are detected and described (ifs::opencv extracts them).
#pragma once

namespace ifs {

/// The detector / descriptor. ORB, AKAZE and BRISK give binary descriptors (Hamming),
/// SIFT and SURF float descriptors (L2).
enum class FeatureType { kOrb, kSift, kAkaze, kBrisk, kSurf };

/// How features are extracted. The defaults are OpenCV's own, except `max_features`.
struct FeatureSettings {
  FeatureType type = FeatureType::kOrb;
  /// At most this many keypoints are detected (the strongest by detector response) before the
  /// depth check; at most this many survive it. Must be > 0.
  int max_features = 1000;
  /// Keypoints whose depth (nearest depth pixel) lies outside [min_depth_m, max_depth_m], or is
  /// invalid, are dropped. 0 < min_depth_m <= max_depth_m.
  float min_depth_m = 0.1f;
  float max_depth_m = 8.0f;
  /// Keypoints on a depth edge are dropped: those whose 3x3 depth neighbourhood has a hole or
  /// spans more than max_depth_step * z (their depth is ambiguous); the others take the
  /// neighbourhood's median depth. 0 turns the check off (nearest depth pixel).
  float max_depth_step = 0.05f;
  /// Fill FrameFeatures::sharpness (see image_sharpness); else it stays 0.
  bool compute_sharpness = true;

  // ORB (cv::ORB): pyramid scale factor (> 1), pyramid levels (>= 1), FAST threshold.
  float orb_scale_factor = 1.2f;
  int orb_levels = 8;
  int orb_fast_threshold = 20;
  // SIFT (cv::SIFT): contrast threshold (> 0) and edge threshold (> 0).
  double sift_contrast_threshold = 0.04;
  double sift_edge_threshold = 10.0;
  // AKAZE (cv::AKAZE, MLDB binary descriptor): detector response threshold (> 0).
  float akaze_threshold = 0.001f;
  // BRISK (cv::BRISK): AGAST threshold (>= 0) and octaves (>= 0).
  int brisk_threshold = 30;
  int brisk_octaves = 3;
  // SURF (cv::xfeatures2d::SURF, 64 floats): Hessian threshold (>= 0).
  double surf_hessian_threshold = 100.0;
};

}  // namespace ifs
