// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// A NeighbourIndex (icp.hpp) on FLANN's single KD-tree for 3D points: exact search, the same
// nearest neighbours as the core's KdTree3. Needs ifs::flann; this header includes no FLANN
// header. Use: BasicIcpPointToPlane<FlannKdTree3>, BasicGeneralizedIcp<FlannKdTree3>, ...
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace ifs {

/// flann::KDTreeSingleIndex over L2_Simple<double> (one tree, split at the middle of the
/// widest bounding-box side, the points reordered into a copy of FLANN's), searched exactly (eps = 0, no
/// check limit). Results follow the NeighbourIndex rules: nearest within an inclusive squared
/// radius, k nearest nearest-first, ties between equidistant points to the lower index.
/// Deterministic (FLANN's single KD-tree draws nothing at random); queries are const and
/// thread-safe. Not copyable (BasicPreparedCloud shares its index); movable.
class FlannKdTree3 {
 public:
  FlannKdTree3();
  /// Throws InvalidArgument for leaf_size < 1.
  explicit FlannKdTree3(const std::vector<Eigen::Vector3d>& pts, int leaf_size = 10);
  ~FlannKdTree3();
  FlannKdTree3(FlannKdTree3&&) noexcept;
  FlannKdTree3& operator=(FlannKdTree3&&) noexcept;
  FlannKdTree3(const FlannKdTree3&) = delete;
  FlannKdTree3& operator=(const FlannKdTree3&) = delete;

  /// Indexes `pts` (FLANN copies them into tree order, but keep them alive and unchanged as
  /// for any NeighbourIndex). FLANN's default leaf size is 10.
  /// Throws InvalidArgument for leaf_size < 1.
  void build(const std::vector<Eigen::Vector3d>& pts, int leaf_size = 10);

  std::size_t size() const noexcept;
  bool empty() const noexcept { return size() == 0; }

  /// Index of the nearest point with squared distance <= max_dist2 (its squared distance in
  /// `dist2`), or -1 when there is none (`dist2` is then max_dist2).
  int nearest(const Eigen::Vector3d& q, double max_dist2, double& dist2) const;

  /// Indices of the k nearest points (fewer if the index holds fewer), nearest first.
  std::vector<int> knn(const Eigen::Vector3d& q, int k) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ifs
