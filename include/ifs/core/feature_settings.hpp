// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// FeatureType and FeatureSettings: how keypoints are detected and described (ifs::opencv extracts them).
#pragma once

#include <string>
#include <string_view>

#include <ifs/core/error.hpp>

namespace ifs {

/// The detector / descriptor. ORB, AKAZE and BRISK give binary descriptors (Hamming),
/// SIFT and SURF float descriptors (L2).
enum class FeatureType { kOrb, kSift, kAkaze, kBrisk, kSurf };

/// How ORB's keypoints are detected (the descriptor is OpenCV's rBRIEF either way, so features of
/// both detectors match with every matcher).
enum class OrbDetector {
  /// In the manner of ORB-SLAM2: per pyramid level a budget proportional to the level's area,
  /// FAST per cell of a ~32 px grid (at orb_fast_threshold, again at orb_fast_min_threshold
  /// where a cell has no corner), a quadtree that keeps the strongest corner (FAST score) per
  /// node so that keypoints spread over the image, intensity-centroid orientation. Finds corners
  /// on plain, low-contrast walls and blurred frames.
  kGrid,
  /// cv::ORB as is (FAST at orb_fast_threshold, Harris ranking over the whole level): its
  /// keypoints cluster on the most textured spots.
  kOpenCv,
};

/// "grid" or "opencv".
constexpr const char* orb_detector_name(OrbDetector d) noexcept {
  return d == OrbDetector::kOpenCv ? "opencv" : "grid";
}

/// The detector named `name` (as orb_detector_name spells it); InvalidArgument for any other.
inline OrbDetector parse_orb_detector(std::string_view name) {
  for (OrbDetector d : {OrbDetector::kGrid, OrbDetector::kOpenCv})
    if (name == orb_detector_name(d)) return d;
  throw InvalidArgument("unknown ORB detector '" + std::string(name) + "': use grid or opencv");
}

/// How features are extracted. The defaults are OpenCV's own, except `max_features` and
/// `orb_detector` (ifs's grid detector).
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

  // ORB: pyramid scale factor (> 1), pyramid levels (>= 1), FAST threshold [gray levels, >= 0].
  float orb_scale_factor = 1.2f;
  int orb_levels = 8;
  int orb_fast_threshold = 20;
  /// The ORB keypoint detector (see OrbDetector).
  OrbDetector orb_detector = OrbDetector::kGrid;
  /// kGrid only: FAST threshold [gray levels] of the second pass in grid cells where
  /// orb_fast_threshold finds no corner. 0 <= orb_fast_min_threshold <= orb_fast_threshold
  /// (checked with kGrid; kOpenCv ignores it).
  int orb_fast_min_threshold = 7;
  // SIFT (cv::SIFT): contrast threshold (> 0) and edge threshold (> 0).
  double sift_contrast_threshold = 0.04;
  double sift_edge_threshold = 10.0;
  // AKAZE (cv::AKAZE, MLDB binary descriptor): detector response threshold (> 0).
  float akaze_threshold = 0.001f;
  // BRISK (cv::BRISK): AGAST threshold (>= 0) and octaves (>= 0).
  int brisk_threshold = 30;
  int brisk_octaves = 3;
  // SURF (64 floats; ifs's own with IFS_ENABLE_NONFREE, else cv::xfeatures2d::SURF where OpenCV
  // has it): Hessian threshold (>= 0) on det(H) of the box filters, in OpenCV's units (ifs's
  // SURF, normalised as the paper, divides it by 25 to compare with the same blobs).
  double surf_hessian_threshold = 100.0;
  /// U-SURF: no orientation (descriptors in the image's axes): faster, and more distinctive
  /// where the camera does not roll, but not rotation invariant.
  bool surf_upright = false;
};

}  // namespace ifs
