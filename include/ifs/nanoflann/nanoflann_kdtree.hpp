// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// A NeighbourIndex (icp.hpp) on nanoflann's KDTreeSingleIndexAdaptor for 3D points: exact
// search, the same nearest neighbours as the core's KdTree3. Header only; needs ifs::nanoflann
// (an INTERFACE target over Debian's libnanoflann-dev, nanoflann 1.4). Use:
// BasicIcpPointToPlane<NanoflannKdTree3>, BasicGeneralizedIcp<NanoflannKdTree3>, ...
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <nanoflann.hpp>

#include <ifs/core/error.hpp>
#include <ifs/registration/point_cloud.hpp>

namespace ifs {

/// nanoflann::KDTreeSingleIndexAdaptor (L2_Simple, fixed dimension 3) over the points in
/// place (no copy: keep them alive and unchanged while the index is used), searched exactly
/// (eps = 0). Results follow the NeighbourIndex rules: nearest within an inclusive squared
/// radius, k nearest nearest-first, ties between equidistant points to the lower index.
/// Deterministic (nanoflann draws nothing at random); queries are const and thread-safe. Not
/// copyable (BasicPreparedCloud shares its index); movable.
class NanoflannKdTree3 {
 public:
  NanoflannKdTree3() = default;
  /// Throws InvalidArgument for leaf_size < 1.
  explicit NanoflannKdTree3(const std::vector<Eigen::Vector3d>& pts, int leaf_size = 10) { build(pts, leaf_size); }

  /// Indexes `pts`. nanoflann's default leaf size is 10. Throws InvalidArgument for
  /// leaf_size < 1.
  void build(const std::vector<Eigen::Vector3d>& pts, int leaf_size = 10) {
    if (leaf_size < 1) throw InvalidArgument("NanoflannKdTree3: leaf_size must be at least 1");
    if (pts.size() > std::size_t(std::numeric_limits<int>::max()))
      throw InvalidArgument("NanoflannKdTree3: too many points for int indices");
    state_.reset();
    if (pts.empty()) return;
    auto s = std::make_unique<State>(pts);
    s->tree = std::make_unique<Tree>(3, s->points, nanoflann::KDTreeSingleIndexAdaptorParams(std::size_t(leaf_size)));
    state_ = std::move(s);
  }

  std::size_t size() const noexcept { return state_ ? state_->points.pts->size() : 0; }
  bool empty() const noexcept { return size() == 0; }

  /// Index of the nearest point with squared distance <= max_dist2 (its squared distance in
  /// `dist2`), or -1 when there is none (`dist2` is then max_dist2).
  int nearest(const Eigen::Vector3d& q, double max_dist2, double& dist2) const {
    detail::NearestResult r(max_dist2);
    search(q, r);
    dist2 = r.dist2;
    return r.index;
  }

  /// Indices of the k nearest points (fewer if the index holds fewer), nearest first.
  std::vector<int> knn(const Eigen::Vector3d& q, int k) const {
    if (k <= 0) return {};
    detail::KnnResult r{std::size_t(k)};
    search(q, r);
    return r.indices();
  }

 private:
  /// nanoflann's dataset interface over the caller's points.
  struct Points {
    const std::vector<Eigen::Vector3d>* pts;
    std::size_t kdtree_get_point_count() const { return pts->size(); }
    double kdtree_get_pt(std::uint32_t i, std::size_t d) const { return (*pts)[i](Eigen::Index(d)); }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;  // nanoflann computes it
    }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Points, double, std::uint32_t>,
                                                   Points, 3, std::uint32_t>;
  /// The tree keeps a reference to its dataset adaptor: both live at a fixed address.
  struct State {
    explicit State(const std::vector<Eigen::Vector3d>& p) : points{&p} {}
    Points points;
    std::unique_ptr<Tree> tree;
  };

  /// nanoflann's view of a core result (detail::NearestResult or KnnResult). nanoflann admits
  /// a point only when its distance is strictly below worstDist(), so worstDist() is a little
  /// above the bound (detail::admit_bound): a point exactly at the bound reaches offer(),
  /// which applies the inclusive radius and the lower-index tie rule.
  template <class Result>
  struct ResultAdaptor {
    Result& r;
    bool full() const { return true; }
    bool addPoint(double dist, std::uint32_t index) {
      r.offer(dist, int(index));
      return true;  // keep searching
    }
    double worstDist() const { return detail::admit_bound(r.bound()); }
  };

  template <class Result>
  void search(const Eigen::Vector3d& q, Result& r) const {
    if (!state_) return;
    ResultAdaptor<Result> adaptor{r};
    state_->tree->findNeighbors(adaptor, q.data(), nanoflann::SearchParams(32, 0.0f, true));
  }

  std::unique_ptr<State> state_;
};

}  // namespace ifs
