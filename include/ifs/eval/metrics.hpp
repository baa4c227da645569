// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Trajectory metrics as the field computes them: absolute pose error (APE / ATE), relative pose
// error (RPE) (waypoint error: eval/waypoints.hpp), with TUM-style or evo-style timestamp association and
// SE(3) / Sim(3) / first-pose / no alignment. Builds on alignment.hpp (associate_tum, umeyama,
// error_stats). Header-only, Eigen and std only.
//
// Definitions (P = estimate, Q = ground truth, both as T_world_camera):
//  - Association kTum: associate_tum (TUM associate.py): every pair with
//    |t_gt - (t_est + offset)| < max_diff is a candidate, taken greedily by smallest difference,
//    one-to-one. Default max_diff 0.02 s.
//  - Association kNearest (evo's sync.associate_trajectories): the trajectory with fewer poses
//    ("short"; on equal counts the estimate) is walked; each of its stamps takes the longer
//    trajectory's nearest stamp (offset applied to the estimate; the earlier one on a tie) when
//    the difference is <= max_diff. Not one-to-one: a stamp of the longer one may be used twice.
//    Default max_diff 0.01 s.
//  - Alignment of the estimate onto the ground truth, computed on the associated positions:
//    kSE3 (Horn / Umeyama, s = 1), kSim3 (Umeyama with scale), kOrigin (T = Q_0 P_0^-1 of the
//    first associated pair), kNone. Reflection-safe (umeyama). The transform applies to whole
//    poses: R_aligned = R_align R_est.
//  - APE: per pair the translation error |t(Q) - t(P_aligned)| [m] and the rotation error, the
//    angle of R_gt^T R_est_aligned [deg].
//  - RPE: per index pair (i, j) of the associated sequence, E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j)
//    (P aligned; only a Sim(3) scale changes E); translation error |t(E)| [m], rotation error
//    angle(R(E)) [deg]. Pairs, for every start i (overlapping, as TUM's evaluate_rpe with a fixed
//    delta and evo with all_pairs):
//      kFrames:  j = i + delta (delta rounded to a whole number >= 1).
//      kSeconds: TUM evaluate_rpe (--fixed_delta): over the whole estimate, j = the estimate
//                pose whose stamp is closest to t_est_i + delta; the pair is dropped when j is
//                the estimate's last pose (TUM's rule for a pair that ran off the end), j <= i,
//                or either pose has no associated ground truth. With delta 1 s the RMSE is
//                drift in m/s. With --assoc nearest --max-diff (2 x the median ground-truth
//                interval) the ground-truth poses are TUM's too (nearest within that window).
//      kMetres:  j = the first index after i where the ground truth's path length from i reaches
//                delta (no pair when it never does).
//      kDegrees: j = the first index after i where the ground truth's accumulated rotation
//                (sum of consecutive rotation angles) from i reaches delta [deg].
//    The ground-truth pose of each estimate pose is its associated one (any --assoc mode); TUM's
//    evaluate_rpe takes the nearest within 2 x the median ground-truth interval instead.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <ifs/eval/alignment.hpp>
#include <ifs/core/error.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/core/trajectory.hpp>

namespace ifs {

enum class Association { kTum, kNearest };
enum class AlignMode { kNone, kSE3, kSim3, kOrigin };
enum class DeltaUnit { kFrames, kSeconds, kMetres, kDegrees };

/// Default association window [s]: TUM associate.py 0.02, evo 0.01.
inline double default_max_diff_s(Association a) { return a == Association::kTum ? 0.02 : 0.01; }

/// evo-style nearest association, see the file comment. Returns (ground truth, estimate) index
/// pairs sorted by the ground-truth index (then the estimate index).
inline std::vector<std::pair<std::size_t, std::size_t>> associate_nearest(const Trajectory& gt,
                                                                          const Trajectory& est,
                                                                          double max_diff_s = 0.01,
                                                                          double offset_s = 0.0) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  if (gt.empty() || est.empty()) return out;
  const bool est_longer = est.size() > gt.size();
  const Trajectory& shorter = est_longer ? gt : est;
  const Trajectory& longer = est_longer ? est : gt;
  // Stamps compared: the estimate's carry the offset.
  const double off_short = est_longer ? 0.0 : offset_s, off_long = est_longer ? offset_s : 0.0;
  std::vector<double> tl(longer.size());
  for (std::size_t k = 0; k < longer.size(); ++k) tl[k] = longer[k].timestamp_s + off_long;
  for (std::size_t s = 0; s < shorter.size(); ++s) {
    const double t = shorter[s].timestamp_s + off_short;
    const auto it = std::lower_bound(tl.begin(), tl.end(), t);
    std::size_t best = tl.size();
    double best_d = 0.0;
    if (it != tl.begin()) best = std::size_t(it - tl.begin()) - 1, best_d = std::abs(tl[best] - t);
    if (it != tl.end()) {
      const double d = std::abs(*it - t);
      if (best == tl.size() || d < best_d) best = std::size_t(it - tl.begin()), best_d = d;
    }
    if (best_d <= max_diff_s) out.emplace_back(est_longer ? s : best, est_longer ? best : s);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Options shared by the APE and RPE evaluations. max_diff_s < 0 takes the mode's default.
struct EvalOptions {
  Association association = Association::kTum;
  double max_diff_s = -1.0;
  double offset_s = 0.0;  ///< added to the estimate's stamps
  AlignMode align = AlignMode::kSE3;
  std::string gt_name = "ground truth";  ///< names used in errors
  std::string est_name = "estimate";
};

/// The associated, aligned poses both metrics start from.
struct AlignedPairs {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  ///< (ground truth, estimate) indices
  std::vector<double> t_gt_s, t_est_s;
  std::vector<Pose> gt, est_aligned;
  Similarity alignment;  ///< estimate -> ground-truth frame
};

namespace detail {

/// Alignment of `est` positions onto `gt` positions. Throws InputError naming est_name for fewer
/// than 3 pairs (SE3/Sim3) or a degenerate configuration.
inline Similarity align_points(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& gt,
                               AlignMode mode, const std::string& est_name) {
  Similarity sim;
  if (mode == AlignMode::kNone) return sim;
  if (mode == AlignMode::kOrigin) {
    if (est.empty()) throw InputError(est_name, "no associated pose to align the origin on");
    sim.t = gt.front() - est.front();
    return sim;
  }
  if (est.size() < 3)
    throw InputError(est_name, "alignment needs at least 3 associated poses, found " + std::to_string(est.size()));
  const auto s = umeyama(est, gt, mode == AlignMode::kSim3);
  if (!s) throw InputError(est_name, "alignment is degenerate (associated positions collinear or coincident)");
  return *s;
}

inline std::vector<double> cumulative_path_m(const std::vector<Pose>& poses) {
  std::vector<double> c(poses.size(), 0.0);
  for (std::size_t k = 1; k < poses.size(); ++k) {
    const auto step = poses.begin() + std::ptrdiff_t(k - 1);
    c[k] = c[k - 1] + path_length_m(step, step + 2);
  }
  return c;
}

inline std::vector<double> cumulative_rotation_deg(const std::vector<Pose>& poses) {
  std::vector<double> c(poses.size(), 0.0);
  for (std::size_t k = 1; k < poses.size(); ++k)
    c[k] = c[k - 1] +
           rotation_angle_rad(poses[k - 1].linear().transpose() * poses[k].linear()) * detail::kDegPerRad;
  return c;
}

}  // namespace detail

/// Associates and aligns. Throws InputError (naming the estimate) when no pair associates or
/// the alignment lacks pairs.
inline AlignedPairs associate_and_align(const Trajectory& gt, const Trajectory& est, const EvalOptions& o) {
  if (gt.empty()) throw InputError(o.gt_name, "trajectory has no poses");
  if (est.empty()) throw InputError(o.est_name, "trajectory has no poses");
  const double max_diff = o.max_diff_s < 0.0 ? default_max_diff_s(o.association) : o.max_diff_s;
  AlignedPairs r;
  r.pairs = o.association == Association::kTum ? associate_tum(gt, est, max_diff, o.offset_s)
                                               : associate_nearest(gt, est, max_diff, o.offset_s);
  if (r.pairs.empty())
    throw InputError(o.est_name, "no pose associates with " + o.gt_name + " within " + std::to_string(max_diff) +
                                     " s (offset " + std::to_string(o.offset_s) + " s)");
  std::vector<Eigen::Vector3d> g, e;
  for (const auto& [i, j] : r.pairs) {
    g.push_back(gt[i].T_world_camera.translation());
    e.push_back(est[j].T_world_camera.translation());
  }
  if (o.align == AlignMode::kOrigin) {
    const Pose& Q0 = gt[r.pairs.front().first].T_world_camera;
    const Pose& P0 = est[r.pairs.front().second].T_world_camera;
    const Pose T = Q0 * P0.inverse();
    r.alignment.R = T.linear();
    r.alignment.t = T.translation();
  } else {
    r.alignment = detail::align_points(e, g, o.align, o.est_name);
  }
  for (const auto& [i, j] : r.pairs) {
    r.t_gt_s.push_back(gt[i].timestamp_s);
    r.t_est_s.push_back(est[j].timestamp_s);
    r.gt.push_back(gt[i].T_world_camera);
    r.est_aligned.push_back(r.alignment.apply(est[j].T_world_camera));
  }
  return r;
}

/// The whole estimate moved by an alignment (for --save-aligned).
inline Trajectory apply_alignment(const Trajectory& est, const Similarity& s) {
  Trajectory out;
  for (const auto& p : est) out.push_back(p.timestamp_s, s.apply(p.T_world_camera));
  return out;
}

struct ApeResult {
  ErrorStats translation;   ///< [m]
  ErrorStats rotation_deg;  ///< angle of R_gt^T R_est_aligned [deg]
  AlignedPairs data;
  std::vector<double> errors_m, errors_deg;
};

/// Absolute pose error, see the file comment.
inline ApeResult absolute_pose_error(const Trajectory& gt, const Trajectory& est, const EvalOptions& o = {}) {
  ApeResult r;
  r.data = associate_and_align(gt, est, o);
  for (std::size_t k = 0; k < r.data.gt.size(); ++k) {
    const Pose& Q = r.data.gt[k];
    const Pose& P = r.data.est_aligned[k];
    r.errors_m.push_back((Q.translation() - P.translation()).norm());
    r.errors_deg.push_back(rotation_angle_rad(Q.linear().transpose() * P.linear()) * detail::kDegPerRad);
  }
  r.translation = error_stats(r.errors_m);
  r.rotation_deg = error_stats(r.errors_deg);
  return r;
}

struct RpeOptions : EvalOptions {
  double delta = 1.0;
  DeltaUnit unit = DeltaUnit::kFrames;
};

/// Index pairs (i, j) into a sequence of poses, see the file comment. kSeconds reads only
/// stamps_s, the other units only `reference` (the ground-truth poses for kMetres / kDegrees).
/// Throws InvalidArgument for delta <= 0 (or not finite).
inline std::vector<std::pair<std::size_t, std::size_t>> rpe_pairs(const std::vector<double>& stamps_s,
                                                                  const std::vector<Pose>& reference, double delta,
                                                                  DeltaUnit unit) {
  if (!(delta > 0.0) || !std::isfinite(delta)) throw InvalidArgument("RPE delta must be > 0");
  const std::size_t n = unit == DeltaUnit::kSeconds ? stamps_s.size() : reference.size();
  std::vector<std::pair<std::size_t, std::size_t>> out;
  if (n < 2) return out;
  switch (unit) {
    case DeltaUnit::kFrames: {
      const auto d = std::size_t(std::max(1.0, std::round(delta)));
      for (std::size_t i = 0; i + d < n; ++i) out.emplace_back(i, i + d);
      break;
    }
    case DeltaUnit::kSeconds: {
      for (std::size_t i = 0; i < n; ++i) {
        const double t = stamps_s[i] + delta;
        const auto it = std::lower_bound(stamps_s.begin(), stamps_s.end(), t);
        std::size_t j = std::size_t(it - stamps_s.begin());
        if (j == n || (j > 0 && std::abs(stamps_s[j - 1] - t) <= std::abs(stamps_s[j] - t))) --j;
        if (j > i && j != n - 1) out.emplace_back(i, j);
      }
      break;
    }
    case DeltaUnit::kMetres:
    case DeltaUnit::kDegrees: {
      const auto c = unit == DeltaUnit::kMetres ? detail::cumulative_path_m(reference)
                                                : detail::cumulative_rotation_deg(reference);
      std::size_t j = 0;
      for (std::size_t i = 0; i < n; ++i) {
        j = std::max(j, i + 1);
        while (j < n && c[j] - c[i] < delta) ++j;
        if (j >= n) break;
        out.emplace_back(i, j);
      }
      break;
    }
  }
  return out;
}

struct RpeResult {
  ErrorStats translation;   ///< |t(E)| [m]
  ErrorStats rotation_deg;  ///< angle(R(E)) [deg]
  AlignedPairs data;
  std::vector<std::pair<std::size_t, std::size_t>> index_pairs;  ///< into data's sequences
  std::vector<double> errors_m, errors_deg;
};

/// Relative pose error, see the file comment. Throws InputError naming the estimate when no
/// pair reaches the delta.
inline RpeResult relative_pose_error(const Trajectory& gt, const Trajectory& est, const RpeOptions& o = {}) {
  RpeResult r;
  r.data = associate_and_align(gt, est, o);
  if (o.unit == DeltaUnit::kSeconds) {
    // TUM evaluate_rpe: pairs over all the estimate's stamps; a pair counts when both its
    // poses are associated with ground truth.
    std::vector<double> t_all;
    for (const auto& p : est) t_all.push_back(p.timestamp_s);
    std::vector<std::ptrdiff_t> seq(est.size(), -1);
    for (std::size_t k = r.data.pairs.size(); k-- > 0;) seq[r.data.pairs[k].second] = std::ptrdiff_t(k);
    for (const auto& [i, j] : rpe_pairs(t_all, {}, o.delta, o.unit))
      if (seq[i] >= 0 && seq[j] >= 0) r.index_pairs.emplace_back(std::size_t(seq[i]), std::size_t(seq[j]));
  } else {
    r.index_pairs = rpe_pairs(r.data.t_gt_s, r.data.gt, o.delta, o.unit);
  }
  if (r.index_pairs.empty())
    throw InputError(o.est_name, "no pose pair reaches the RPE delta " + std::to_string(o.delta) + " among " +
                                     std::to_string(r.data.pairs.size()) + " associated poses");
  for (const auto& [i, j] : r.index_pairs) {
    const Pose dQ = r.data.gt[i].inverse() * r.data.gt[j];
    const Pose dP = r.data.est_aligned[i].inverse() * r.data.est_aligned[j];
    // Pose::inverse() assumes an isometry: after a Sim(3) alignment the linear part is still a
    // rotation (the scale is applied to translations only), so this holds.
    const PoseDifference e = pose_difference(dQ, dP);
    r.errors_m.push_back(e.translation_m);
    r.errors_deg.push_back(e.rotation_deg);
  }
  r.translation = error_stats(r.errors_m);
  r.rotation_deg = error_stats(r.errors_deg);
  return r;
}

}  // namespace ifs
