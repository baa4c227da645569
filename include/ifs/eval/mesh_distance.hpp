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
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <ifs/core/error.hpp>
#include <ifs/registration/kdtree.hpp>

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

}  // namespace ifs
