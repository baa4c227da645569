// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Coverage against the ground truth: path length between two times, the longest consistent stretch, coverage.
#pragma once

#include <algorithm>
#include <cstddef>
#include <optional>
#include <vector>

#include <ifs/core/error.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/core/trajectory.hpp>
#include <ifs/eval/alignment.hpp>

namespace ifs {

/// A step between successive keyframes that is off the ground truth's by more than this breaks
/// the model as visibly as a tracking break does (a texture matched one period off: 0.6-3 m):
/// the thresholds `ifs compare` judges consistency by.
constexpr double kConsistentStepM = 0.25;
constexpr double kConsistentStepDeg = 5.0;

/// A stretch of time [first_s, last_s].
struct TimeSpan {
  double first_s = 0.0;
  double last_s = 0.0;
};

/// Length of the path of `traj` between two times [m]: the steps between consecutive poses that
/// both lie within [t0_s, t1_s] (1 us of slack at either end). Precondition: timestamps
/// non-decreasing (as Trajectory::nearest).
inline double path_length_m(const Trajectory& traj, double t0_s, double t1_s) {
  const auto& p = traj.poses();
  const auto first = std::lower_bound(p.begin(), p.end(), t0_s - 1e-6,
                                      [](const StampedPose& x, double t) { return x.timestamp_s < t; });
  const auto last = std::upper_bound(first, p.end(), t1_s + 1e-6,
                                     [](double t, const StampedPose& x) { return t < x.timestamp_s; });
  return path_length_m(first, last);
}

/// The longest stretch of an estimate that is one consistent model: consecutive keyframes of
/// one segment whose every step (the relative pose between successive keyframes) agrees with
/// the ground truth's step within `max_step_m` and `max_step_deg`. A wrong registration inside
/// a segment (a repetitive texture matched one period off) ends a stretch as a tracking break
/// does. `segment_of[i]` is the segment of est[i]; poses are associated with the ground truth
/// as TUM does (within max_diff_s); a keyframe without a ground-truth pose ends a stretch.
struct ConsistentStretch {
  double first_s = 0.0, last_s = 0.0;  ///< timestamps of its first and last keyframe
  std::size_t keyframes = 0;           ///< 0: not even one keyframe associates
};

inline ConsistentStretch longest_consistent_stretch(const Trajectory& gt, const Trajectory& est,
                                                    const std::vector<int>& segment_of, double max_step_m,
                                                    double max_step_deg, double max_diff_s = 0.02) {
  if (segment_of.size() != est.size())
    throw InvalidArgument("longest_consistent_stretch: one segment per pose");
  std::vector<std::optional<std::size_t>> gt_of(est.size());
  for (const auto& [g, e] : associate_tum(gt, est, max_diff_s)) gt_of[e] = g;
  ConsistentStretch best, cur;
  for (std::size_t i = 0; i < est.size(); ++i) {
    bool continues = false;
    if (i > 0 && cur.keyframes > 0 && gt_of[i] && segment_of[i] == segment_of[i - 1]) {
      const Pose step_est = est[i - 1].T_world_camera.inverse() * est[i].T_world_camera;
      const Pose step_gt = gt[*gt_of[i - 1]].T_world_camera.inverse() * gt[*gt_of[i]].T_world_camera;
      const PoseDifference e = pose_difference(step_gt, step_est);
      continues = e.translation_m <= max_step_m && e.rotation_deg <= max_step_deg;
    }
    if (continues) {
      cur.last_s = est[i].timestamp_s;
      ++cur.keyframes;
    } else if (gt_of[i]) {
      cur = {est[i].timestamp_s, est[i].timestamp_s, 1};
    } else {
      cur = {};
    }
    if (cur.keyframes > 0 && (best.keyframes == 0 || cur.last_s - cur.first_s > best.last_s - best.first_s))
      best = cur;  // the longest in time
  }
  return best;
}

/// Coverage: the share of the ground truth's path over `run` (the time the run read) that the
/// longest of `segments` spans, at most 1. nullopt when the ground truth has no path over `run`.
inline std::optional<double> coverage(const Trajectory& gt, TimeSpan run,
                                      const std::vector<TimeSpan>& segments) {
  const double whole = path_length_m(gt, run.first_s, run.last_s);
  if (!(whole > 0.0)) return std::nullopt;
  double best = 0.0;
  for (const TimeSpan& s : segments) best = std::max(best, path_length_m(gt, s.first_s, s.last_s));
  return std::min(1.0, best / whole);
}

/// Consistent coverage: the share of the ground truth's path over `run` that the longest
/// consistent stretch of `est` spans (longest_consistent_stretch; `segment_of[i]` is the segment
/// of est[i]), at most 1; 0 when no stretch has two keyframes. nullopt when the ground truth has
/// no path over `run`.
inline std::optional<double> consistent_coverage(const Trajectory& gt, TimeSpan run, const Trajectory& est,
                                                 const std::vector<int>& segment_of,
                                                 double max_step_m = kConsistentStepM,
                                                 double max_step_deg = kConsistentStepDeg) {
  const double whole = path_length_m(gt, run.first_s, run.last_s);
  if (!(whole > 0.0)) return std::nullopt;
  const ConsistentStretch c = longest_consistent_stretch(gt, est, segment_of, max_step_m, max_step_deg);
  return c.keyframes < 2 ? 0.0 : std::min(1.0, path_length_m(gt, c.first_s, c.last_s) / whole);
}

}  // namespace ifs
