// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Trajectory association and alignment, and the absolute trajectory error (ATE).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SVD>

#include <ifs/core/pose.hpp>
#include <ifs/core/trajectory.hpp>

namespace ifs {

/// Pairs of indices (into the first, the second trajectory) matched by timestamp as TUM's
/// associate.py does: every pair with |t_a - (t_b + offset_s)| < max_diff_s is a candidate;
/// candidates are taken greedily by smallest difference, each index used once; the result is
/// sorted by the first index.
inline std::vector<std::pair<std::size_t, std::size_t>> associate_tum(const Trajectory& a, const Trajectory& b,
                                                                      double max_diff_s = 0.02, double offset_s = 0.0) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> cand;
  std::size_t lo = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double t = a[i].timestamp_s;
    while (lo < b.size() && b[lo].timestamp_s + offset_s <= t - max_diff_s) ++lo;
    for (std::size_t j = lo; j < b.size() && b[j].timestamp_s + offset_s < t + max_diff_s; ++j) {
      const double d = std::abs(t - (b[j].timestamp_s + offset_s));
      if (d < max_diff_s) cand.emplace_back(d, i, j);
    }
  }
  std::sort(cand.begin(), cand.end());
  std::vector<bool> used_a(a.size()), used_b(b.size());
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const auto& [d, i, j] : cand) {
    if (used_a[i] || used_b[j]) continue;
    used_a[i] = used_b[j] = true;
    out.emplace_back(i, j);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// A similarity transform y = scale * R * x + t.
struct Similarity {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double scale = 1.0;
  Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return scale * (R * x) + t; }
  Pose apply(const Pose& T) const {
    Pose out = Pose::Identity();
    out.linear() = R * T.linear();
    out.translation() = apply(Eigen::Vector3d(T.translation()));
    return out;
  }
};

/// Umeyama (1991) least-squares alignment of `model` onto `data` (data_i ~ s R model_i + t),
/// reflection-safe; with_scale = false fixes s = 1 (SE(3), Horn's method). Returns nullopt
/// for fewer than 3 points or a degenerate configuration.
inline std::optional<Similarity> umeyama(const std::vector<Eigen::Vector3d>& model,
                                         const std::vector<Eigen::Vector3d>& data, bool with_scale = false) {
  const std::size_t n = model.size();
  if (n < 3 || data.size() != n) return std::nullopt;
  Eigen::Vector3d mm = Eigen::Vector3d::Zero(), md = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) mm += model[i], md += data[i];
  mm /= double(n);
  md /= double(n);
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  double var_m = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    S += (data[i] - md) * (model[i] - mm).transpose();
    var_m += (model[i] - mm).squaredNorm();
  }
  S /= double(n);
  var_m /= double(n);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (!(svd.singularValues()(1) > 1e-15)) return std::nullopt;
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  Similarity sim;
  sim.R = svd.matrixU() * D * svd.matrixV().transpose();
  sim.scale = with_scale && var_m > 0.0 ? (svd.singularValues().asDiagonal() * D).trace() / var_m : 1.0;
  sim.t = md - sim.scale * sim.R * mm;
  return sim;
}

/// Translational error statistics [m].
struct ErrorStats {
  std::size_t pairs = 0;
  double rmse = 0.0, mean = 0.0, median = 0.0, std = 0.0, min = 0.0, max = 0.0, sse = 0.0;
};

inline ErrorStats error_stats(std::vector<double> e) {
  ErrorStats s;
  s.pairs = e.size();
  if (e.empty()) return s;
  double sum = 0.0;
  for (double x : e) sum += x, s.sse += x * x;
  s.mean = sum / double(e.size());
  s.rmse = std::sqrt(s.sse / double(e.size()));
  double var = 0.0;
  for (double x : e) var += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(var / double(e.size()));
  std::sort(e.begin(), e.end());
  s.min = e.front();
  s.max = e.back();
  const std::size_t m = e.size() / 2;
  s.median = e.size() % 2 ? e[m] : 0.5 * (e[m - 1] + e[m]);
  return s;
}

/// ATE of `estimate` against `ground_truth`: associate by timestamp, align the estimate's
/// positions onto the ground truth's (SE(3) unless with_scale), then the position errors.
struct AteResult {
  ErrorStats translation;
  Similarity alignment;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  ///< (ground truth, estimate) indices
  std::vector<double> errors_m;
  bool valid = false;  ///< fewer than 3 associated poses cannot be aligned
};

inline AteResult absolute_trajectory_error(const Trajectory& ground_truth, const Trajectory& estimate,
                                           double max_diff_s = 0.02, bool with_scale = false) {
  AteResult r;
  r.pairs = associate_tum(ground_truth, estimate, max_diff_s);
  std::vector<Eigen::Vector3d> g, e;
  for (const auto& [i, j] : r.pairs) {
    g.push_back(ground_truth[i].T_world_camera.translation());
    e.push_back(estimate[j].T_world_camera.translation());
  }
  const auto sim = umeyama(e, g, with_scale);
  if (!sim) return r;
  r.alignment = *sim;
  for (std::size_t k = 0; k < g.size(); ++k) r.errors_m.push_back((sim->apply(e[k]) - g[k]).norm());
  r.translation = error_stats(r.errors_m);
  r.valid = true;
  return r;
}

}  // namespace ifs
