// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Distances between two models given as point sets (a mesh's vertices, a point cloud): the
// nearest-neighbour distances each way and the symmetric Chamfer distance. Eigen only.
//
// Definitions. For point sets A and B, d(a, B) = min over b in B of |a - b| (Euclidean, metres).
// "A to B" is the distribution of d(a, B) over every a in A: its mean, median, 90th and 95th
// percentiles and maximum. The symmetric Chamfer distance is the mean of the two means,
//   chamfer(A, B) = ( mean_a d(a, B) + mean_b d(b, A) ) / 2,
// the un-squared form (metres, not square metres). It is zero iff A = B as sets; a subset S of A
// has S-to-A zero everywhere and A-to-S measures what S misses. Points, not surfaces: two meshes
// of one surface sampled on different vertices are about a vertex spacing apart, not zero (on the
// TSDF meshes here vertices lie on voxel edges: the floor is ~ voxel / 4 for offset grids).
//
// Percentiles interpolate linearly between order statistics (q (n - 1) in the sorted list), so
// the median of an even count is the mean of the two middle values. Deterministic: an exact
// KD-tree search (registration/kdtree.hpp), single-threaded, no sampling.
//
// Model alignment. Two models of one scene made from trajectories that were aligned by their
// camera positions (ATE's SE(3) alignment) still differ by the small rotation that positions
// along a short path leave undetermined: at 2-3 m from the cameras a tenth of a degree is
// millimetres, a degree is centimetres. refine_model_alignment removes that rigid offset before
// the distances are taken (ICP of A onto B, as the Tanks and Temples benchmark refines its
// trajectory-based alignment: point-to-plane against B's vertex normals where B is a mesh,
// point-to-point otherwise); what remains is the models' shape error up to a rigid motion.
// Deterministic: a fixed stride subsample of A, exact nearest neighbours.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <ifs/core/error.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/registration/icp_solver.hpp>
#include <ifs/registration/kdtree.hpp>
#include <ifs/registration/rigid.hpp>

namespace ifs {

/// Summary of a set of distances [m].
struct DistanceStats {
  std::size_t count = 0;
  double mean = 0.0, median = 0.0, p90 = 0.0, p95 = 0.0, max = 0.0;
};

/// The q-quantile (q in [0, 1]) of `v`, linear between order statistics; NaN for an empty v.
/// `v` is reordered.
inline double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  q = std::clamp(q, 0.0, 1.0);
  const double pos = q * double(v.size() - 1);
  const auto lo = std::size_t(std::floor(pos));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(lo), v.end());
  const double a = v[lo];
  if (lo + 1 >= v.size()) return a;
  const double b = *std::min_element(v.begin() + std::ptrdiff_t(lo + 1), v.end());
  return a + (pos - double(lo)) * (b - a);
}

/// Mean, median, p90, p95 and max of `d` (all zero for an empty d).
inline DistanceStats distance_stats(std::vector<double> d) {
  DistanceStats s;
  s.count = d.size();
  if (d.empty()) return s;
  double sum = 0.0;
  for (double x : d) sum += x;
  s.mean = sum / double(d.size());
  s.max = *std::max_element(d.begin(), d.end());
  s.median = quantile(d, 0.5);
  s.p90 = quantile(d, 0.90);
  s.p95 = quantile(d, 0.95);
  return s;
}

/// d(p, to) for every p in `from`: the distance to the nearest point of `to` [m], in from's order.
/// Throws InvalidArgument when `to` is empty and `from` is not.
inline std::vector<double> nearest_distances(const std::vector<Eigen::Vector3d>& from,
                                             const std::vector<Eigen::Vector3d>& to) {
  std::vector<double> out;
  if (from.empty()) return out;
  if (to.empty()) throw InvalidArgument("nearest_distances: the target point set is empty");
  const KdTree3 tree(to);
  out.reserve(from.size());
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& p : from) {
    double d2 = inf;
    tree.nearest(p, inf, d2);
    out.push_back(std::sqrt(d2));
  }
  return out;
}

/// Both directions and the symmetric Chamfer distance (see the file comment).
struct ChamferResult {
  DistanceStats a_to_b;  ///< d(a, B) over A
  DistanceStats b_to_a;  ///< d(b, A) over B
  double chamfer = 0.0;  ///< (a_to_b.mean + b_to_a.mean) / 2 [m]
};

/// The Chamfer comparison of point sets `a` and `b`. Throws InvalidArgument naming the empty one
/// (`a_name`, `b_name`) when either is empty.
inline ChamferResult chamfer_distance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                                      const std::string& a_name = "A", const std::string& b_name = "B") {
  if (a.empty()) throw InvalidArgument("chamfer_distance: " + a_name + " has no points");
  if (b.empty()) throw InvalidArgument("chamfer_distance: " + b_name + " has no points");
  ChamferResult r;
  r.a_to_b = distance_stats(nearest_distances(a, b));
  r.b_to_a = distance_stats(nearest_distances(b, a));
  r.chamfer = 0.5 * (r.a_to_b.mean + r.b_to_a.mean);
  return r;
}

/// Unit vertex normals of a triangle mesh: each the normalised, area-weighted sum of the normals
/// of the triangles that use the vertex (zero for a vertex that no triangle uses or whose
/// triangles cancel). Throws InvalidArgument for a triangle index out of range.
inline std::vector<Eigen::Vector3d> vertex_normals(const std::vector<Eigen::Vector3d>& vertices,
                                                   const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  std::vector<Eigen::Vector3d> n(vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& t : triangles) {
    if (t[0] >= vertices.size() || t[1] >= vertices.size() || t[2] >= vertices.size())
      throw InvalidArgument("vertex_normals: a triangle names a vertex out of range");
    // The cross product's length is twice the area: the sum is area-weighted.
    const Eigen::Vector3d c = (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
    for (const std::uint32_t i : t) n[i] += c;
  }
  for (auto& v : n) {
    const double len = v.norm();
    v = len > 0.0 ? Eigen::Vector3d(v / len) : Eigen::Vector3d::Zero();
  }
  return n;
}

/// Settings of refine_model_alignment.
struct ModelAlignmentSettings {
  /// Pairs farther apart than this [m] are left out of a fit (parts one model has and the other
  /// lacks). 0.10, a few times the 2-3 cm offset a trajectory alignment leaves: on the 7-Scenes
  /// models 0.02-0.20 gave a Chamfer distance of 1.76-1.83 cm, but below 0.10 the pairs kept
  /// changing and the iterations ran out before convergence (13 iterations at 0.10 and 0.20).
  double max_pair_distance_m = 0.10;
  int max_iterations = 100;
  /// Converged when an iteration moves the transform by less than this [m] (and the rotation by
  /// less than this in radians).
  double tolerance = 1e-7;
  /// A's points used for the fit at most (every k-th in order): six degrees of freedom are
  /// determined long before a million vertices.
  std::size_t max_points = 50000;
};

struct ModelAlignment {
  Pose T_b_a = Pose::Identity();  ///< applied to A's points, brings them onto B
  int iterations = 0;
  bool converged = false;
  bool point_to_plane = false;    ///< B's normals were used
  std::size_t pairs = 0;          ///< pairs of the last iteration
  /// Their RMS distance, at the transform they were found with (the last iteration's start):
  /// point-to-plane where B's normals were used, else point-to-point.
  double pair_rmse_m = 0.0;
};

/// The rigid motion that best brings point set `a` onto `b` (see the file comment), by ICP from
/// the identity: point-to-plane when `b_normals` gives one normal per point of b (a mesh's
/// vertex_normals; pairs with a zero normal are left out), else point-to-point (which on
/// sampled surfaces converges slowly and may stop a sample spacing short: give normals where
/// there are any). Throws InvalidArgument for an empty set, normals of the wrong count, invalid
/// settings, or an iteration with fewer than six pairs within max_pair_distance_m or a fit they
/// do not determine (the models then do not overlap: no alignment is better than a made-up one).
inline ModelAlignment refine_model_alignment(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                                             const std::vector<Eigen::Vector3d>& b_normals = {},
                                             const ModelAlignmentSettings& s = {}) {
  if (a.empty() || b.empty()) throw InvalidArgument("refine_model_alignment: a point set is empty");
  if (!b_normals.empty() && b_normals.size() != b.size())
    throw InvalidArgument("refine_model_alignment: " + std::to_string(b_normals.size()) + " normals for " +
                          std::to_string(b.size()) + " points");
  if (!(s.max_pair_distance_m > 0.0) || s.max_iterations < 1 || s.max_points < 6 || !(s.tolerance >= 0.0))
    throw InvalidArgument("refine_model_alignment: invalid settings");
  const bool planes = !b_normals.empty();
  const KdTree3 tree(b);
  const std::size_t stride = (a.size() + s.max_points - 1) / s.max_points;
  std::vector<Eigen::Vector3d> src;
  src.reserve(a.size() / stride + 1);
  for (std::size_t i = 0; i < a.size(); i += stride) src.push_back(a[i]);
  const double max_d2 = s.max_pair_distance_m * s.max_pair_distance_m;
  auto refuse = [&](std::size_t pairs) {
    return InvalidArgument("refine_model_alignment: the models do not overlap enough (" + std::to_string(pairs) +
                           " pairs within " + std::to_string(s.max_pair_distance_m) + " m)");
  };
  ModelAlignment out;
  out.point_to_plane = planes;
  Correspondences c;
  double sum2 = 0.0;
  for (int it = 0; it < s.max_iterations; ++it) {
    c.origin.clear();
    c.candidate.clear();
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    sum2 = 0.0;
    for (const auto& p : src) {
      const Eigen::Vector3d q = out.T_b_a * p;
      double d2 = 0.0;
      const int j = tree.nearest(q, max_d2, d2);
      if (j < 0) continue;
      const auto k = std::size_t(j);
      if (planes) {
        const Eigen::Vector3d& n = b_normals[k];
        if (n.isZero(0.0)) continue;
        // r = n . (q - b_k); dr/d(omega, t) = (q x n, n) for q -> q + omega x q + t.
        const double r = n.dot(q - b[k]);
        Eigen::Matrix<double, 6, 1> J;
        J << q.cross(n), n;
        H.noalias() += J * J.transpose();
        g.noalias() += J * r;
        sum2 += r * r;
      } else {
        sum2 += d2;
      }
      c.origin.push_back(b[k]);
      c.candidate.push_back(p);
    }
    if (c.size() < 6) throw refuse(c.size());
    Pose next;
    if (planes) {
      // The dense estimators' Gauss-Newton step (registration/icp_solver.hpp).
      const std::optional<Eigen::Matrix<double, 6, 1>> x = detail::solve_normal_equations(H, g);
      if (!x) throw refuse(c.size());
      next = detail::apply_twist(*x, out.T_b_a);
    } else {
      const std::optional<Pose> T = fit_rigid(c);
      if (!T) throw refuse(c.size());
      next = *T;
    }
    const PoseDifference moved = pose_difference(out.T_b_a, next);
    out.T_b_a = next;
    out.iterations = it + 1;
    if (moved.translation_m < s.tolerance && moved.rotation_deg / detail::kDegPerRad < s.tolerance) {
      out.converged = true;
      break;
    }
  }
  out.pairs = c.size();
  out.pair_rmse_m = std::sqrt(sum2 / double(c.size()));
  return out;
}

/// `points` moved by T.
inline std::vector<Eigen::Vector3d> transformed_points(const std::vector<Eigen::Vector3d>& points, const Pose& T) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(T * p);
  return out;
}

}  // namespace ifs
