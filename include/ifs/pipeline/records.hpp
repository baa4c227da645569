// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// What the pipeline produces as frames stream: keyframes, frame and window records, breaks, stage times.
#pragma once

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include <ifs/core/frame.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/pipeline/window.hpp>
#include <ifs/registration/guided_matching.hpp>
#include <ifs/registration/rigid_result.hpp>

namespace ifs {

/// Settings of the pipeline itself (each policy has its own).
struct PipelineSettings {
  std::size_t window_size = 30;      ///< N: frames after the origin it may be registered to
  std::size_t min_features = 10;     ///< a frame with fewer features cannot start a segment
  std::size_t max_buffer = 0;        ///< frames buffered at most before deciding (0: 4 N)
  /// The frames buffered at most: max_buffer, or 4 N when it is 0.
  std::size_t buffer_limit() const noexcept { return max_buffer ? max_buffer : 4 * window_size; }
  /// Keyframe events carry the frame's pixels (for map fusion). When false, pixels are dropped
  /// as soon as the features are extracted: memory is then the features of the window only.
  bool keep_keyframe_pixels = true;
  /// When no frame of the origin's window registers to it (a dead end), the previous keyframe
  /// is tried on the same frames before a tracking break is declared: the dead-end keyframe
  /// stays in the trajectory and the next one is registered to the keyframe before it.
  /// Selectors may opt out (`static constexpr bool backtracks = false`: the manual list).
  bool backtrack = true;
  /// Motion-aware matching: a registration with too few inliers is retried with matches
  /// searched near a motion prediction (GuidedSettings). The prediction is the window's nearest
  /// earlier registered frame (the origin itself for the first), carried forward at the
  /// constant velocity of the last keyframe step; it only narrows the search: the pose is the
  /// registration's own. Needs descriptor matches (not KLT correspondences).
  GuidedSettings guided;
  /// When no frame of a window registers by features, to the origin nor (backtracking) to the
  /// keyframe before it, frames are registered densely (the estimator's estimate_dense, from the
  /// prediction) before a tracking break is declared: the furthest frame whose dense
  /// registration is valid, with an overlap within 10% of the window's best, becomes the next
  /// origin (rule "dense"). Directions the geometry leaves unobserved keep the prediction.
  bool dense_fallback = true;
  /// A registration that turns the camera faster than this [deg/s] over the time between its
  /// two frames is invalid ("implausible rotation rate"); 0: off. A hand-held or dog-borne
  /// sensor turns at about 200 deg/s at most (the ground truth of the hallway gaits peaks at
  /// 190, 7-Scenes at 42, TUM fr1/xyz at 59); 600 leaves a 3x margin and still rejects the
  /// half-turn flips that symmetric structure gives between frames a few apart. Needs the
  /// frames' timestamps: pairs with no time between them are not checked.
  double max_rotation_rate_dps = 600.0;
};

/// A keyframe: a frame selected as origin, with its pose.
struct KeyframeEvent {
  Frame frame;                 ///< the frame (pixels only when keep_keyframe_pixels)
  Pose T_world_camera = Pose::Identity();
  int segment = 0;             ///< segments are separated by tracking breaks
  bool segment_start = false;  ///< first keyframe of its segment: no registration to a previous one
  RigidResult registration;    ///< T_origin_candidate to the reference keyframe (invalid at a segment start)
  /// The keyframe it was registered to: the previous one, or the one before it after a
  /// backtrack (unset at a segment start).
  std::optional<std::size_t> reference_frame_index;
};

/// One frame as it left the buffer.
struct FrameRecord {
  std::size_t frame_index = 0;
  double timestamp_s = 0.0;
  int inliers = -1;       ///< to the last origin it was registered to; -1 when never registered
  bool valid = false;     ///< that registration was valid
  bool selected = false;  ///< became a keyframe
  double sharpness = 0.0;
  std::size_t features = 0;
  int segment = -1;       ///< -1 when the frame belongs to no segment
};

/// One origin's window and the decision taken on it.
struct WindowRecord {
  std::size_t origin_frame_index = 0;
  std::vector<std::size_t> frame_indices;
  std::vector<int> inliers;  ///< -1 where the selector did not register the frame
  std::vector<bool> valid;
  Selection selection;
  std::optional<std::size_t> chosen_frame_index;
  bool backtrack = false;  ///< the origin is the keyframe before a dead end (PipelineSettings::backtrack)
};

/// A tracking break: no frame of the origin's window could be registered.
struct TrackingBreak {
  std::size_t after_frame_index = 0;  ///< the last keyframe of the ended segment
  int new_segment = 0;
};

/// What one push() or finish() produced.
struct StepOutput {
  std::vector<KeyframeEvent> keyframes;
  std::vector<FrameRecord> frames;
  std::vector<WindowRecord> windows;
  std::vector<TrackingBreak> breaks;
  void append(StepOutput&& o) {
    for (auto& k : o.keyframes) keyframes.push_back(std::move(k));
    frames.insert(frames.end(), o.frames.begin(), o.frames.end());
    windows.insert(windows.end(), o.windows.begin(), o.windows.end());
    breaks.insert(breaks.end(), o.breaks.begin(), o.breaks.end());
  }
};

/// Accumulated time per stage [s].
struct StageTimes {
  double features_s = 0.0;
  double matching_s = 0.0;
  double ransac_s = 0.0;
  double selection_s = 0.0;  ///< selector logic, excluding the registrations it asked for
  std::size_t registrations = 0;
  std::size_t backtracks = 0;  ///< dead ends bridged from the keyframe before them
};

}  // namespace ifs
