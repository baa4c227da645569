// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// A pose for every frame (frames.tum): keyframes at their final poses, every other frame by its
// own registration to its reference keyframe, the rest interpolated within their segment.
#pragma once

#include <algorithm>
#include <cstddef>
#include <map>
#include <vector>

#include <Eigen/Geometry>

#include <ifs/core/pose.hpp>
#include <ifs/core/trajectory.hpp>
#include <ifs/pipeline/records.hpp>

namespace ifs {

/// A keyframe's final pose (after the back-end, when it ran).
struct KeyframePose {
  std::size_t frame_index = 0;
  Pose T_world_camera = Pose::Identity();
};

/// SE(3) interpolation from `a` (s = 0) to `b` (s = 1): the translation linearly, the rotation
/// along the shortest arc (quaternion slerp).
inline Pose interpolate_pose(const Pose& a, const Pose& b, double s) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  Pose T = Pose::Identity();
  T.linear() = qa.slerp(s, qb).normalized().toRotationMatrix();
  T.translation() = (1.0 - s) * a.translation() + s * b.translation();
  return T;
}

/// Places every frame of `frames` (any order) and sets each record's `placement`:
///  - a selected frame found in `keyframes`: kKeyframe, its final pose;
///  - a frame of a segment (segment >= 0) with a reference_frame_index found in `keyframes`:
///    kRegistered, T_world_reference * T_reference_frame (its own registration, composed with
///    its reference keyframe's final pose);
///  - any other frame of a segment between two placed frames of the same segment (in frame
///    order): kInterpolated, interpolate_pose between the nearest placed frame before and after
///    it, by timestamp (by frame index where the two share a timestamp);
///  - the rest (in no segment, or before the first / past the last placed frame of its
///    segment): kNone, no pose.
/// Returns the placed frames' poses in frame-index order, stamped with their timestamps.
/// Deterministic: it depends on the records and poses only.
inline Trajectory place_frames(std::vector<FrameRecord>& frames, const std::vector<KeyframePose>& keyframes) {
  std::map<std::size_t, Pose> final_pose;
  for (const KeyframePose& k : keyframes) final_pose[k.frame_index] = k.T_world_camera;
  std::vector<std::size_t> order(frames.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return frames[a].frame_index < frames[b].frame_index; });

  std::vector<Pose> pose(frames.size(), Pose::Identity());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    FrameRecord& f = frames[i];
    f.placement = FramePlacement::kNone;
    if (f.segment < 0) continue;
    if (f.selected) {
      if (const auto it = final_pose.find(f.frame_index); it != final_pose.end()) {
        f.placement = FramePlacement::kKeyframe;
        pose[i] = it->second;
      }
    } else if (f.reference_frame_index) {
      if (const auto it = final_pose.find(*f.reference_frame_index); it != final_pose.end()) {
        f.placement = FramePlacement::kRegistered;
        pose[i] = it->second * f.T_reference_frame;
      }
    }
  }
  // The nearest placed frame of the same segment after each frame (in frame order), then a
  // forward sweep with the nearest one before it.
  constexpr std::size_t kNoFrame = static_cast<std::size_t>(-1);
  std::vector<std::size_t> next(frames.size(), kNoFrame);
  {
    std::map<int, std::size_t> seen;
    for (std::size_t k = order.size(); k-- > 0;) {
      const FrameRecord& f = frames[order[k]];
      if (f.segment < 0) continue;
      if (const auto it = seen.find(f.segment); it != seen.end()) next[order[k]] = it->second;
      if (f.placement != FramePlacement::kNone) seen[f.segment] = order[k];
    }
  }
  std::map<int, std::size_t> previous;
  for (const std::size_t i : order) {
    FrameRecord& f = frames[i];
    if (f.segment < 0) continue;
    if (f.placement != FramePlacement::kNone) {
      previous[f.segment] = i;
      continue;
    }
    const auto p = previous.find(f.segment);
    if (p == previous.end() || next[i] == kNoFrame) continue;
    const FrameRecord &a = frames[p->second], &b = frames[next[i]];
    double s = 0.5;
    if (b.timestamp_s > a.timestamp_s)
      s = (f.timestamp_s - a.timestamp_s) / (b.timestamp_s - a.timestamp_s);
    else if (b.frame_index > a.frame_index)
      s = double(f.frame_index - a.frame_index) / double(b.frame_index - a.frame_index);
    pose[i] = interpolate_pose(pose[p->second], pose[next[i]], std::clamp(s, 0.0, 1.0));
    f.placement = FramePlacement::kInterpolated;  // (not a `previous`: interpolate between placed ones only)
  }
  Trajectory t;
  for (const std::size_t i : order)
    if (frames[i].placement != FramePlacement::kNone) t.push_back(frames[i].timestamp_s, pose[i]);
  return t;
}

}  // namespace ifs
