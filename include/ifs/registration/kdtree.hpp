// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// KdTree3, the core's exact 3D NeighbourIndex, and the result types every NeighbourIndex shares.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace ifs {

namespace detail {

/// A little above `bound` (at least its successor; +-infinity unchanged): the strict "below the
/// worst distance" test of FLANN and nanoflann then lets a point exactly at the bound through to
/// offer(), which decides exactly. Cheaper than std::nextafter on every leaf.
inline double admit_bound(double bound) noexcept {
  if (!std::isfinite(bound)) return bound;
  return bound + (std::abs(bound) * std::numeric_limits<double>::epsilon() + std::numeric_limits<double>::denorm_min());
}

/// What every NeighbourIndex's nearest() returns: the nearest point with squared distance <=
/// the bound, ties between equidistant points to the lower index. Adaptors of other libraries
/// feed their candidates through offer() so that all indexes agree exactly.
struct NearestResult {
  int index = -1;
  double dist2;
  explicit NearestResult(double max_dist2) noexcept : dist2(max_dist2) {}
  /// Squared distances above this cannot change the result.
  double bound() const noexcept { return dist2; }
  void offer(double d2, int j) noexcept {
    if (d2 < dist2 || (d2 == dist2 && (index < 0 || j < index))) {
      dist2 = d2;
      index = j;
    }
  }
};

/// What every NeighbourIndex's knn() returns: the k nearest points, nearest first, ties to the
/// lower index.
class KnnResult {
 public:
  explicit KnnResult(std::size_t k) : k_(k) { heap_.reserve(k + 1); }
  /// Squared distances above this cannot change the result (infinite while fewer than k, below
  /// every distance for k = 0).
  double bound() const noexcept {
    if (heap_.size() < k_) return std::numeric_limits<double>::infinity();
    return heap_.empty() ? -std::numeric_limits<double>::infinity() : heap_.back().first;
  }
  void offer(double d2, int j) {
    const std::pair<double, int> e{d2, j};
    if (k_ == 0 || (heap_.size() == k_ && !(e < heap_.back()))) return;
    heap_.insert(std::upper_bound(heap_.begin(), heap_.end(), e), e);
    if (heap_.size() > k_) heap_.pop_back();
  }
  std::vector<int> indices() const {
    std::vector<int> out(heap_.size());
    for (std::size_t i = 0; i < heap_.size(); ++i) out[i] = heap_[i].second;
    return out;
  }

 private:
  std::size_t k_;
  std::vector<std::pair<double, int>> heap_;  // sorted ascending, at most k
};

/// Whether a NeighbourIndex has the optional hinted lookup
/// `int nearest(const Eigen::Vector3d& q, double max_d2, double& d2, int hint) const`: the same
/// result as without the hint, found faster when the hint (an index, or -1) is at or near the
/// answer (ICP's previous iteration's neighbour).
template <class I, class = void>
struct has_nearest_hint : std::false_type {};
template <class I>
struct has_nearest_hint<I, std::void_t<decltype(std::declval<const I&>().nearest(
                               std::declval<const Eigen::Vector3d&>(), 1.0, std::declval<double&>(), 0))>>
    : std::true_type {};
template <class I>
inline constexpr bool has_nearest_hint_v = has_nearest_hint<I>::value;

}  // namespace detail

/// A KD-tree over 3D points (median split on the widest axis, small leaves): nearest neighbour
/// within a radius and k nearest neighbours. Holds a pointer to the points: keep them alive and
/// unchanged while the tree is used. Deterministic; queries are const and thread-safe.
///
/// The core's NeighbourIndex (pipeline/contracts.hpp states that contract; C++20:
/// contract::NeighbourIndex) and the default of the ICP estimators. Packaged alternatives with the
/// same results: FlannKdTree3 (ifs::flann, <ifs/flann/flann_kdtree.hpp>) and NanoflannKdTree3
/// (ifs::nanoflann, <ifs/nanoflann/nanoflann_kdtree.hpp>); BENCHMARK.md compares the three.
class KdTree3 {
 public:
  KdTree3() = default;
  explicit KdTree3(const std::vector<Eigen::Vector3d>& pts, int leaf_size = 8) { build(pts, leaf_size); }

  void build(const std::vector<Eigen::Vector3d>& pts, int leaf_size = 8) {
    pts_ = &pts;
    leaf_size_ = std::max(1, leaf_size);
    idx_.resize(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) idx_[i] = int(i);
    nodes_.clear();
    nodes_.reserve(2 * pts.size() / std::size_t(leaf_size_) + 2);
    if (!pts.empty()) build_node(0, int(pts.size()));
    leaf_points_.resize(pts.size());  // the leaves' points side by side: a leaf is one cache run
    for (std::size_t i = 0; i < pts.size(); ++i) leaf_points_[i] = pts[std::size_t(idx_[i])];
  }

  std::size_t size() const noexcept { return idx_.size(); }
  bool empty() const noexcept { return idx_.empty(); }

  /// Index of the nearest point with squared distance <= max_dist2 (its squared distance in
  /// `dist2`), or -1 when there is none (`dist2` is then max_dist2).
  int nearest(const Eigen::Vector3d& q, double max_dist2, double& dist2) const {
    detail::NearestResult r(max_dist2);
    if (!nodes_.empty()) search(0, q, r);
    dist2 = r.dist2;
    return r.index;
  }

  /// The same, starting from `hint` (a point index, or -1): where the hint is at or near the
  /// nearest point (ICP's neighbour of the previous iteration) the search starts with a tight
  /// bound and prunes most of the tree. The result does not depend on the hint.
  int nearest(const Eigen::Vector3d& q, double max_dist2, double& dist2, int hint) const {
    detail::NearestResult r(max_dist2);
    if (hint >= 0 && std::size_t(hint) < idx_.size()) {
      const double d2 = ((*pts_)[std::size_t(hint)] - q).squaredNorm();
      if (d2 <= max_dist2) r.offer(d2, hint);
    }
    if (!nodes_.empty()) search(0, q, r);
    dist2 = r.dist2;
    return r.index;
  }

  /// Indices of the k nearest points (fewer if the tree holds fewer), nearest first.
  std::vector<int> knn(const Eigen::Vector3d& q, int k) const {
    detail::KnnResult r(std::size_t(std::max(0, k)));
    if (k > 0 && !nodes_.empty()) search(0, q, r);
    return r.indices();
  }

 private:
  struct Node {
    int begin = 0, end = 0;  // range of idx_ (leaves)
    int axis = -1;           // -1: leaf
    double split = 0.0;
    int left = -1, right = -1;
  };

  int build_node(int begin, int end) {
    const int id = int(nodes_.size());
    nodes_.push_back(Node{begin, end, -1, 0.0, -1, -1});
    if (end - begin <= leaf_size_) return id;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (int i = begin; i < end; ++i) {
      lo = lo.cwiseMin((*pts_)[std::size_t(idx_[std::size_t(i)])]);
      hi = hi.cwiseMax((*pts_)[std::size_t(idx_[std::size_t(i)])]);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const int mid = begin + (end - begin) / 2;
    const auto& P = *pts_;
    std::nth_element(idx_.begin() + begin, idx_.begin() + mid, idx_.begin() + end, [&](int a, int b) {
      const double pa = P[std::size_t(a)](axis), pb = P[std::size_t(b)](axis);
      return pa < pb || (pa == pb && a < b);
    });
    const double split = P[std::size_t(idx_[std::size_t(mid)])](axis);
    const int l = build_node(begin, mid);
    const int r = build_node(mid, end);
    Node& n = nodes_[std::size_t(id)];
    n.axis = axis;
    n.split = split;
    n.left = l;
    n.right = r;
    return id;
  }

  /// Depth-first search, the near side first; `r` is a NearestResult or a KnnResult.
  template <class Result>
  void search(int id, const Eigen::Vector3d& q, Result& r) const {
    const Node& n = nodes_[std::size_t(id)];
    if (n.axis < 0) {
      for (int i = n.begin; i < n.end; ++i) r.offer((leaf_points_[std::size_t(i)] - q).squaredNorm(), idx_[std::size_t(i)]);
      return;
    }
    const double diff = q(n.axis) - n.split;
    const int near = diff < 0.0 ? n.left : n.right, far = diff < 0.0 ? n.right : n.left;
    search(near, q, r);
    if (diff * diff <= r.bound()) search(far, q, r);
  }

  const std::vector<Eigen::Vector3d>* pts_ = nullptr;
  std::vector<int> idx_;
  std::vector<Eigen::Vector3d> leaf_points_;  // (*pts_)[idx_[i]]
  std::vector<Node> nodes_;
  int leaf_size_ = 8;
};

}  // namespace ifs
