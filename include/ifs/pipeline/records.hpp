// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// What the pipeline produces as frames stream: keyframes, frame and window records, breaks, stage times.
#pragma once

#include <cmath>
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
  /// 190, 7-Scenes at 42, TUM fr1/xyz at 59); 400 leaves a 2x margin, rejects the half-turn
  /// flips that symmetric structure gives between frames a few apart and the 10-15 deg one-frame
  /// turns that a few inliers on a dim wall can agree on (chosen on the hallway tune split,
  /// confirmed on the held-out ones: README, "Defaults"). Needs the frames' timestamps: pairs with
  /// no time between them are not checked.
  double max_rotation_rate_dps = 400.0;
  /// Motion gate: a window frame's feature registration to its reference keyframe is invalid
  /// ("far from the track's velocity") when the camera position it gives is further than
  /// `motion_gate_m` + `motion_gate_fraction` x the predicted travel from where the track's
  /// velocity over at least the last `motion_gate_horizon` frames of keyframes puts it; 0: off. On
  /// repetitive texture a few inliers can agree on a motion one texture period off (a corridor's
  /// ceiling lights, doors), and when that frame is the window's best-supported one no witness
  /// is asked. A sensor carried at walking or running pace does not change its velocity by
  /// metres per second within a window (0.5 m + half the travel: set from that bound, not tuned;
  /// see README for its figures). Not applied where no velocity is known (a segment's first
  /// keyframes), to the selector's checks between window frames, nor to the dense fallback
  /// (which starts from the prediction).
  double motion_gate_m = 0.5;
  double motion_gate_fraction = 0.5;
  std::size_t motion_gate_horizon = 15;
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

/// How a frame's pose in frames.tum was found (frames.csv's pose column).
enum class FramePlacement {
  kNone,          ///< no pose: in no segment, or past the last placed frame of its segment
  kKeyframe,      ///< a keyframe: its final pose (trajectory.tum's)
  kRegistered,    ///< its own registration to its reference keyframe, composed with that keyframe's final pose
  kInterpolated,  ///< no valid registration: SE(3)-interpolated between the nearest placed frames of its segment
};

/// The name frames.csv writes: keyframe | registered | interpolated | none.
inline const char* placement_name(FramePlacement p) {
  switch (p) {
    case FramePlacement::kKeyframe: return "keyframe";
    case FramePlacement::kRegistered: return "registered";
    case FramePlacement::kInterpolated: return "interpolated";
    case FramePlacement::kNone: break;
  }
  return "none";
}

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
  /// Unless it became a keyframe: the keyframe its last valid registration was made to (the
  /// origin of its window, or the keyframe before it after a backtrack), and that
  /// registration's pose T_reference_frame; unset when its last registration was invalid or
  /// none was made. What frames.tum places the frame by (pipeline/frame_poses.hpp).
  std::optional<std::size_t> reference_frame_index;
  Pose T_reference_frame = Pose::Identity();
  /// How frames.tum placed it (place_frames, after the run; frames.csv's pose column).
  FramePlacement placement = FramePlacement::kNone;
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

/// Count, mean and standard deviation of a series of durations [s], in constant memory.
struct DurationStats {
  std::size_t count = 0;
  double sum_s = 0.0;
  double sum_sq_s2 = 0.0;
  void add(double s) noexcept { ++count, sum_s += s, sum_sq_s2 += s * s; }
  double mean_s() const noexcept { return count ? sum_s / double(count) : 0.0; }
  /// The population standard deviation (0 for fewer than two samples).
  double stddev_s() const noexcept {
    if (count < 2) return 0.0;
    const double m = mean_s(), v = sum_sq_s2 / double(count) - m * m;
    return v > 0.0 ? std::sqrt(v) : 0.0;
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
  /// Each registration the selector asked for (matching, the estimator, a guided retry; a
  /// dense one from the prediction), timed on its own: the papers' time per registration.
  DurationStats registration;
  /// Each refinement of a kept step (RigidEstimator complete() and refine(): the hybrid's
  /// dense alignment, auto's point-to-plane), timed on its own.
  DurationStats refinement;
};

}  // namespace ifs
