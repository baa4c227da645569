// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Point clouds for dense registration (icp.hpp): back-projected from a frame's organised depth
// image, subsampled to a point budget, with normals from the organised image (PCA over a small
// pixel neighbourhood) and plane-to-plane covariances for Generalized ICP (Segal et al. 2009).
// The 3D KD-tree the registration uses for nearest neighbours is in kdtree.hpp.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <ifs/core/frame.hpp>
#include <ifs/registration/kdtree.hpp>

namespace ifs {

/// A 3D point set in one camera frame [m]. `normals` and `covariances` are either empty or one
/// per point. Normals are unit vectors facing the camera; covariances are GICP's plane-to-plane
/// ones (dimensionless: eigenvalues (eps, 1, 1) with eps along the normal).
struct PointCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
  std::vector<Eigen::Matrix3d> covariances;

  std::size_t size() const noexcept { return points.size(); }
  bool empty() const noexcept { return points.empty(); }
  bool has_normals() const noexcept { return !points.empty() && normals.size() == points.size(); }
  bool has_covariances() const noexcept { return !points.empty() && covariances.size() == points.size(); }
};

/// How cloud_from_depth picks its points among the valid depth pixels.
enum class CloudSampling {
  kRandom,  ///< a seeded uniform sample of the valid pixels (denser where the image sees more)
  kVoxel,   ///< one point per voxel (the pixel nearest the voxel centre in scan order wins),
            ///< then a seeded random sample down to the budget: spatially even
};

/// Settings of cloud_from_depth. Distances in metres, pixel radii in pixels.
struct CloudSettings {
  int max_points = 3000;                  ///< point budget (0: no limit)
  CloudSampling sampling = CloudSampling::kRandom;
  double voxel_size_m = 0.03;             ///< kVoxel only
  double min_depth_m = 0.3;               ///< nearer depths are ignored
  double max_depth_m = 4.0;               ///< farther depths are ignored (Kinect noise grows with z^2)
  bool normals = true;                    ///< compute normals from the organised image
  int normal_radius_px = 4;               ///< PCA window half-size
  int normal_step_px = 2;                 ///< stride inside the window
  double normal_max_depth_jump = 0.05;    ///< neighbours with |dz| > this * z are another surface
  int normal_min_neighbours = 6;          ///< fewer valid neighbours: the point is dropped
  std::uint64_t seed = 0x1c95eedULL;      ///< sampling seed: same frame, same cloud
};

namespace detail {

// Distinct sorted indices: a partial Fisher-Yates of 0..n-1 with rng() % k, so the sequence is
// the same on every standard library. The permutation is kept sparse (only the entries a swap
// touched), so drawing k of n costs O(k), not O(n): clouds draw a few thousand of a frame's
// 300k pixels.
inline std::vector<std::size_t> sample_indices(std::size_t n, std::size_t k, std::uint64_t seed) {
  std::vector<std::size_t> idx;
  if (k >= n) {
    idx.resize(n);
    for (std::size_t i = 0; i < n; ++i) idx[i] = i;
    return idx;
  }
  std::unordered_map<std::size_t, std::size_t> moved;  // position -> value where not the identity
  moved.reserve(2 * k);
  auto at = [&moved](std::size_t i) {
    const auto it = moved.find(i);
    return it == moved.end() ? i : it->second;
  };
  idx.resize(k);
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t j = i + std::size_t(rng() % std::uint64_t(n - i));
    const std::size_t vi = at(i), vj = at(j);
    idx[i] = vj;
    moved[j] = vi;  // position i is never read again
  }
  std::sort(idx.begin(), idx.end());
  return idx;
}

// Unit normal at pixel (u, v) by PCA over the window, facing the camera; false when there is
// too little support or the neighbourhood is not planar enough to fix a direction.
inline bool organised_normal(const Frame& f, int u, int v, const CloudSettings& s, Eigen::Vector3d& n) {
  const DepthView& d = f.depth;
  const double z0 = d.at_m(u, v);
  const int r = std::max(1, s.normal_radius_px), step = std::max(1, s.normal_step_px);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sq = Eigen::Matrix3d::Zero();
  int count = 0;
  for (int dv = -r; dv <= r; dv += step) {
    const int y = v + dv;
    if (y < 0 || y >= d.height()) continue;
    for (int du = -r; du <= r; du += step) {
      const int x = u + du;
      if (x < 0 || x >= d.width()) continue;
      const double z = d.at_m(x, y);
      if (!(z > 0.0) || std::abs(z - z0) > s.normal_max_depth_jump * z0) continue;
      const Eigen::Vector3d p = f.intrinsics.back_project(x, y, z);
      sum += p;
      sq += p * p.transpose();
      ++count;
    }
  }
  if (count < std::max(3, s.normal_min_neighbours)) return false;
  const Eigen::Vector3d mean = sum / count;
  const Eigen::Matrix3d C = sq / count - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  const Eigen::Vector3d ev = es.eigenvalues();  // ascending
  if (!(ev(1) > 0.0) || ev(0) > 0.3 * ev(1)) return false;  // a line or no surface
  n = es.eigenvectors().col(0);
  if (n.dot(f.intrinsics.back_project(u, v, z0)) > 0.0) n = -n;
  return true;
}

}  // namespace detail

/// The cloud of a frame's depth image in its camera frame, subsampled to settings.max_points,
/// with normals when settings.normals (points whose normal cannot be estimated are dropped
/// then). An empty or depth-less frame gives an empty cloud. Distortion is ignored.
inline PointCloud cloud_from_depth(const Frame& f, const CloudSettings& s = {}) {
  PointCloud cloud;
  const DepthView& d = f.depth;
  if (d.empty() || !f.intrinsics.valid()) return cloud;
  const int w = d.width(), h = d.height();
  auto in_range = [&s](double z) { return z >= s.min_depth_m && z <= s.max_depth_m; };
  auto point_of = [&](std::size_t id) {
    const int u = int(id % std::size_t(w)), v = int(id / std::size_t(w));
    return f.intrinsics.back_project(u, v, d.at_m(u, v));
  };
  // The candidates, in scan order: every valid pixel (kRandom: only counted here; the drawn
  // ones are found by their rank below) or one per voxel (kVoxel).
  std::vector<std::size_t> valid;  // pixel ids v * w + u; kVoxel only
  std::size_t candidates = 0;
  if (s.sampling == CloudSampling::kVoxel && s.voxel_size_m > 0.0) {
    valid.reserve(std::size_t(w) * std::size_t(h));
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u)
        if (in_range(d.at_m(u, v))) valid.push_back(std::size_t(v) * std::size_t(w) + std::size_t(u));
    // One pixel per voxel: the one nearest the voxel centre.
    struct Cell {
      std::size_t id;
      double d2;
    };
    std::unordered_map<std::int64_t, Cell> cells;
    cells.reserve(valid.size() / 4 + 1);
    std::vector<std::int64_t> order;  // first-seen order keeps the result deterministic
    const double inv = 1.0 / s.voxel_size_m;
    for (std::size_t id : valid) {
      const Eigen::Vector3d p = point_of(id);
      const Eigen::Vector3d g = (p * inv).array().floor();
      const std::int64_t key = ((std::int64_t(g.x()) & 0x1fffff) << 42) | ((std::int64_t(g.y()) & 0x1fffff) << 21) |
                               (std::int64_t(g.z()) & 0x1fffff);
      const double d2 = (p * inv - g - Eigen::Vector3d::Constant(0.5)).squaredNorm();
      auto it = cells.find(key);
      if (it == cells.end()) {
        cells.emplace(key, Cell{id, d2});
        order.push_back(key);
      } else if (d2 < it->second.d2) {
        it->second = Cell{id, d2};
      }
    }
    std::vector<std::size_t> picked;
    picked.reserve(order.size());
    for (std::int64_t key : order) picked.push_back(cells[key].id);
    std::sort(picked.begin(), picked.end());
    valid = std::move(picked);
    candidates = valid.size();
  } else {
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) candidates += in_range(d.at_m(u, v)) ? 1 : 0;
  }
  // Oversample a little when normals may drop points, then cut to the budget.
  const std::size_t budget = s.max_points > 0 ? std::size_t(s.max_points) : candidates;
  const std::size_t draw = s.normals ? std::min(candidates, budget + budget / 4) : budget;
  std::vector<std::size_t> pick = detail::sample_indices(candidates, draw, s.seed);  // sorted ranks
  if (valid.empty()) {  // kRandom: the ranks to pixel ids, in one scan
    std::size_t rank = 0, next = 0;
    for (int v = 0; v < h && next < pick.size(); ++v)
      for (int u = 0; u < w && next < pick.size(); ++u) {
        if (!in_range(d.at_m(u, v))) continue;
        if (rank++ == pick[next]) pick[next++] = std::size_t(v) * std::size_t(w) + std::size_t(u);
      }
  } else {
    for (std::size_t& k : pick) k = valid[k];
  }
  std::vector<std::size_t> kept;
  kept.reserve(pick.size());
  std::vector<Eigen::Vector3d> nrm;
  for (std::size_t id : pick) {
    if (s.normals) {
      Eigen::Vector3d n;
      if (!detail::organised_normal(f, int(id % std::size_t(w)), int(id / std::size_t(w)), s, n)) continue;
      nrm.push_back(n);
    }
    kept.push_back(id);
  }
  std::vector<std::size_t> final_pick = detail::sample_indices(kept.size(), budget, s.seed ^ 0x9e3779b97f4a7c15ULL);
  cloud.points.reserve(final_pick.size());
  for (std::size_t k : final_pick) {
    cloud.points.push_back(point_of(kept[k]));
    if (s.normals) cloud.normals.push_back(nrm[k]);
  }
  return cloud;
}

namespace detail {
/// Scatter matrix sum (p - mean)(p - mean)^T of the points `nb` indexes (not empty).
inline Eigen::Matrix3d scatter(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& nb) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int j : nb) mean += points[std::size_t(j)];
  mean /= double(nb.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int j : nb) {
    const Eigen::Vector3d dj = points[std::size_t(j)] - mean;
    C += dj * dj.transpose();
  }
  return C;
}
}  // namespace detail

/// Normals from the k nearest neighbours (PCA), facing `viewpoint` (the camera centre by
/// default); for clouds that do not come from a depth image. A point with fewer than three
/// neighbours or no plane gets the normal facing the viewpoint. `Index`: the NeighbourIndex
/// that finds the neighbours (icp.hpp).
template <class Index = KdTree3>
void estimate_normals_knn(PointCloud& cloud, int k = 20, const Eigen::Vector3d& viewpoint = Eigen::Vector3d::Zero()) {
  cloud.normals.assign(cloud.size(), Eigen::Vector3d::Zero());
  if (cloud.empty()) return;
  Index tree;
  tree.build(cloud.points);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::vector<int> nb = tree.knn(cloud.points[i], std::max(3, k));
    const Eigen::Matrix3d C = detail::scatter(cloud.points, nb);
    Eigen::Vector3d n = (viewpoint - cloud.points[i]).normalized();
    if (nb.size() >= 3) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
      if (es.eigenvalues()(1) > 0.0) n = es.eigenvectors().col(0);
    }
    if (n.dot(viewpoint - cloud.points[i]) < 0.0) n = -n;
    cloud.normals[i] = n;
  }
}

/// GICP's plane-to-plane covariances (Segal et al. 2009, Sec. III.B) from the cloud's normals:
/// C = R diag(eps, 1, 1) R^T with R's first column the unit normal n, i.e.
/// C = I - (1 - eps) n n^T: variance eps (dimensionless, against 1 in the plane) along the
/// normal. No neighbour search: for clouds from cloud_from_depth, whose normals come from the
/// organised image (a point without a valid normal is not in the cloud). Needs has_normals(); a
/// cloud without normals is left unchanged. A normal that is not a finite non-zero vector gives
/// the isotropic identity (point-to-point behaviour). Segal et al. use eps = 1e-3.
inline void covariances_from_normals(PointCloud& cloud, double eps = 1e-3) {
  if (!cloud.has_normals()) return;
  cloud.covariances.assign(cloud.size(), Eigen::Matrix3d::Identity());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& m = cloud.normals[i];
    const double len = m.norm();
    if (!(len > 1e-12) || !std::isfinite(len)) continue;
    const Eigen::Vector3d n = m / len;
    cloud.covariances[i].noalias() -= (1.0 - eps) * n * n.transpose();
  }
}

/// GICP's plane-to-plane covariances (Segal et al. 2009, Sec. III.B) from the neighbourhood,
/// for clouds without normals: the covariance of each point's k nearest neighbours, its eigenvalues replaced by (eps, 1, 1), the eps along the
/// smallest-variance direction (the surface normal). A point with fewer than three neighbours,
/// or whose neighbours lie on a line, gets the isotropic identity (point-to-point behaviour).
/// `Index`: the NeighbourIndex that finds the neighbours (icp.hpp).
template <class Index = KdTree3>
void estimate_covariances(PointCloud& cloud, int k = 20, double eps = 1e-3) {
  cloud.covariances.assign(cloud.size(), Eigen::Matrix3d::Identity());
  if (cloud.empty()) return;
  Index tree;
  tree.build(cloud.points);
  const Eigen::Vector3d ev(eps, 1.0, 1.0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::vector<int> nb = tree.knn(cloud.points[i], std::max(3, k));
    if (nb.size() < 3) continue;
    const Eigen::Matrix3d C = detail::scatter(cloud.points, nb);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
    if (!(es.eigenvalues()(1) > 1e-12)) continue;
    const Eigen::Matrix3d& V = es.eigenvectors();
    cloud.covariances[i] = V * ev.asDiagonal() * V.transpose();
  }
}

}  // namespace ifs
