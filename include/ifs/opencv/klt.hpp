// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Shi-Tomasi corners tracked with pyramidal Lucas-Kanade (KLT) as a correspondence policy:
// corners in the origin frame's gray image, tracked into the candidate, checked forward-
// backward, and lifted to 3D on both ends with the frames' depth. Needs ifs::opencv; this
// header itself includes no OpenCV header.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include <ifs/core/frame.hpp>
#include <ifs/core/rigid.hpp>

namespace ifs {

struct KltSettings {
  // Shi-Tomasi (cv::goodFeaturesToTrack on the origin's gray image).
  int max_corners = 500;           ///< > 0
  double quality_level = 0.01;     ///< in (0, 1): fraction of the strongest corner's response
  double min_distance_px = 8.0;    ///< >= 0: between two corners
  int block_size = 3;              ///< >= 1: window of the structure tensor
  bool refine_subpixel = true;     ///< cv::cornerSubPix on the corners (5x5 half window 2)
  // Pyramidal Lucas-Kanade (cv::calcOpticalFlowPyrLK).
  int window_px = 21;              ///< odd, >= 5: search window side at each level
  int max_level = 3;               ///< >= 0: pyramid levels above the full image
  int max_iterations = 30;         ///< > 0: per level
  double epsilon = 0.01;           ///< > 0: stop when the update is below this [px]
  /// Forward-backward check: each track is followed back into the origin; tracks whose round
  /// trip lands more than this from the corner are rejected. <= 0 turns the check off.
  double fb_max_px = 1.0;
  // Depth, as in FeatureSettings: valid range and depth-edge rejection (3x3 neighbourhood with
  // a hole, or spanning more than max_depth_step * z, rejects; else its median is used).
  float min_depth_m = 0.1f;
  float max_depth_m = 8.0f;
  float max_depth_step = 0.05f;    ///< 0: nearest depth pixel, no edge check
};

/// One corner and where KLT put it in the candidate (color-image pixels of each frame).
struct KltTrack {
  Eigen::Vector2f origin_px = Eigen::Vector2f::Zero();
  Eigen::Vector2f candidate_px = Eigen::Vector2f::Zero();
  float fb_error_px = 0.0f;  ///< round-trip miss (0 when the check is off or the track was lost)
  bool tracked = false;      ///< KLT found it in the candidate (inside the image)
  bool fb_ok = false;        ///< tracked and passed the forward-backward check
  bool lifted = false;       ///< fb_ok and both ends have valid depth: it is a correspondence
};

struct KltResult {
  std::vector<KltTrack> tracks;     ///< one per corner, in detection order (strongest first)
  Correspondences correspondences;  ///< the lifted tracks, in track order
  std::vector<int> track_of;        ///< correspondence i comes from tracks[track_of[i]]
  std::size_t corners() const noexcept { return tracks.size(); }
  std::size_t tracked() const noexcept;
  std::size_t fb_passed() const noexcept;
};

/// The KLT correspondence policy. Deterministic: the same frames give the same result.
class KltTracker {
 public:
  KltSettings settings;

  KltTracker() = default;
  explicit KltTracker(KltSettings s) : settings(s) {}

  /// 3D-3D correspondences origin -> candidate (points in each camera's frame).
  /// An image without corners (uniform, or under 32 px a side) gives an empty result.
  /// Throws InvalidArgument for bad settings, a frame without color, color images of
  /// different sizes, or zero focal lengths.
  Correspondences track(const Frame& origin, const Frame& candidate) const;

  /// The same with the 2D tracks and the per-track outcome.
  KltResult track_detailed(const Frame& origin, const Frame& candidate) const;
};

/// Throws InvalidArgument for settings outside the ranges documented at KltSettings.
void check_klt_settings(const KltSettings& s);

}  // namespace ifs
