// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Accuracy at marks on the floor (the evaluation paper's measure, section III): the paths are
// marked with tape, the frame number is logged when the sensor passes a mark, and the
// estimated position at that frame is compared with the mark's real position. Table I's
// "cumulated deviation" is the sum over the marks of that distance. Header-only, Eigen and std.
#pragma once

#include <cmath>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <ifs/core/error.hpp>
#include <ifs/core/trajectory.hpp>
#include <ifs/eval/alignment.hpp>
#include <ifs/eval/metrics.hpp>

namespace ifs {

/// A mark passed while recording: the frame logged then, the frame's timestamp where the log
/// has it, and the mark's real position (world frame [m]) once surveyed (or exact: synthetic).
struct Mark {
  std::size_t frame_index = 0;
  std::optional<double> timestamp_s;
  std::optional<Eigen::Vector3d> position;
};

struct WaypointOptions {
  /// Alignment of the estimated positions onto the marks' (as for APE; kOrigin: the
  /// translation of the first matched mark only, as marks carry no orientation).
  AlignMode align = AlignMode::kSE3;
  /// Without frame times: a mark's time is its timestamp, else frame_index / fps.
  double fps = 30.0;
  /// How far the estimate's nearest pose may be from a mark's time [s]; < 0: half a frame at
  /// fps (with frame times: 1 ms, the files' precision being 1 us).
  double max_diff_s = -1.0;
  std::string est_name = "estimate";  ///< names used in errors
  std::string marks_name = "marks";
};

/// One matched mark.
struct MarkDeviation {
  std::size_t mark = 0;  ///< index into the marks
  std::size_t frame_index = 0;
  double timestamp_s = 0.0;  ///< of the estimate's pose used
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< the mark's real position
  Eigen::Vector3d estimate_m = Eigen::Vector3d::Zero();  ///< the estimated position, aligned
  double error_m = 0.0;                                  ///< |estimate_m - position_m|
};

struct WaypointDeviation {
  std::vector<MarkDeviation> marks;   ///< the matched marks, in mark order
  std::vector<std::size_t> unmatched;  ///< indices of the marks with no estimated pose
  double cumulated_m = 0.0;  ///< the paper's cumulated deviation: the sum of the errors
  ErrorStats translation;    ///< mean, RMSE, max... of the errors [m]
  Similarity alignment;      ///< estimate -> the marks' frame
};

/// The deviation of `estimate` at each mark. A mark's time: with `frame_times` (frame index ->
/// timestamp, a run's frames.csv) the time of its frame (a mark whose frame is not there is
/// unmatched); else its own timestamp, else frame_index / fps. The estimate's pose nearest to
/// that time within max_diff_s is used (none: unmatched). The matched estimated positions are
/// aligned onto the marks' (options.align). Throws InputError naming marks_name when a mark
/// has no position or there are no marks, naming est_name when no mark matches or the alignment
/// lacks marks; InvalidArgument for fps <= 0.
inline WaypointDeviation waypoint_deviation(const std::vector<Mark>& marks, const Trajectory& estimate,
                                            const std::map<std::size_t, double>& frame_times,
                                            const WaypointOptions& options = {}) {
  if (!(options.fps > 0.0) || !std::isfinite(options.fps)) throw InvalidArgument("fps must be > 0");
  if (marks.empty()) throw InputError(options.marks_name, "no marks");
  const double max_diff = options.max_diff_s >= 0.0 ? options.max_diff_s
                          : frame_times.empty()     ? 0.5 / options.fps
                                                    : 1e-3;
  WaypointDeviation r;
  std::vector<Eigen::Vector3d> est, real;
  for (std::size_t k = 0; k < marks.size(); ++k) {
    const Mark& m = marks[k];
    if (!m.position)
      throw InputError(options.marks_name, "mark " + std::to_string(k + 1) + " (frame " +
                                               std::to_string(m.frame_index) + ") has no position");
    std::optional<double> t;
    if (!frame_times.empty()) {
      if (const auto it = frame_times.find(m.frame_index); it != frame_times.end()) t = it->second;
    } else {
      t = m.timestamp_s ? *m.timestamp_s : double(m.frame_index) / options.fps;
    }
    const std::ptrdiff_t i = t ? estimate.nearest(*t, max_diff) : -1;
    if (i < 0) {
      r.unmatched.push_back(k);
      continue;
    }
    MarkDeviation d;
    d.mark = k;
    d.frame_index = m.frame_index;
    d.timestamp_s = estimate[std::size_t(i)].timestamp_s;
    d.position_m = *m.position;
    r.marks.push_back(d);
    est.push_back(estimate[std::size_t(i)].T_world_camera.translation());
    real.push_back(*m.position);
  }
  if (r.marks.empty())
    throw InputError(options.est_name, "no estimated pose at any of the " + std::to_string(marks.size()) + " marks' frames");
  r.alignment = detail::align_points(est, real, options.align, options.est_name);
  std::vector<double> errors;
  for (std::size_t k = 0; k < r.marks.size(); ++k) {
    MarkDeviation& d = r.marks[k];
    d.estimate_m = r.alignment.apply(est[k]);
    d.error_m = (d.estimate_m - d.position_m).norm();
    r.cumulated_m += d.error_m;
    errors.push_back(d.error_m);
  }
  r.translation = error_stats(std::move(errors));
  return r;
}

/// A known position at a frame (waypoint evaluation by frame index / fps).
struct Waypoint {
  long frame_index = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct WaypointResult {
  ErrorStats translation;  ///< [m]
  Similarity alignment;
  std::vector<std::size_t> matched;  ///< waypoint indices with an estimated pose
  std::vector<Eigen::Vector3d> waypoint_m, estimate_aligned_m;
  std::vector<double> errors_m;
  std::size_t unmatched = 0;
};

/// Waypoint error: waypoint_deviation with each waypoint at frame_index / fps (within half a
/// frame). Throws InputError naming est_name when no waypoint matches or the alignment lacks
/// pairs; InvalidArgument for fps <= 0.
inline WaypointResult waypoint_error(const std::vector<Waypoint>& waypoints, const Trajectory& est, double fps,
                                     AlignMode mode = AlignMode::kSE3, const std::string& est_name = "estimate") {
  std::vector<Mark> marks;
  for (const Waypoint& w : waypoints) marks.push_back({std::size_t(w.frame_index), std::nullopt, w.position});
  WaypointOptions o;
  o.align = mode;
  o.fps = fps;
  o.est_name = est_name;
  if (!(fps > 0.0) || !std::isfinite(fps)) throw InvalidArgument("fps must be > 0");
  if (marks.empty()) throw InputError(est_name, "no estimated pose at any waypoint frame");
  const WaypointDeviation d = waypoint_deviation(marks, est, {}, o);
  WaypointResult r;
  r.translation = d.translation;
  r.alignment = d.alignment;
  r.unmatched = d.unmatched.size();
  for (const MarkDeviation& m : d.marks) {
    r.matched.push_back(m.mark);
    r.waypoint_m.push_back(m.position_m);
    r.estimate_aligned_m.push_back(m.estimate_m);
    r.errors_m.push_back(m.error_m);
  }
  return r;
}

}  // namespace ifs
