// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <ifs/flann/flann_kdtree.hpp>

#include <cmath>
#include <limits>
#include <utility>

#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_single_index.h>
#include <flann/util/matrix.h>
#include <flann/util/params.h>
#include <flann/util/result_set.h>

#include <ifs/core/error.hpp>
#include <ifs/registration/point_cloud.hpp>

namespace ifs {

namespace {

using Tree = flann::KDTreeSingleIndex<flann::L2_Simple<double>>;

/// FLANN's view of a core result (detail::NearestResult or KnnResult). FLANN admits a point
/// only when its distance is strictly below worstDist(), so worstDist() is a little above the
/// bound (detail::admit_bound): a point exactly at the bound reaches offer(), which applies
/// the inclusive radius and the lower-index tie rule.
template <class Result>
class ResultAdaptor final : public flann::ResultSet<double> {
 public:
  explicit ResultAdaptor(Result& r) : r_(r) {}
  bool full() const override { return true; }
  void addPoint(double dist, size_t index) override { r_.offer(dist, int(index)); }
  double worstDist() const override { return detail::admit_bound(r_.bound()); }

 private:
  Result& r_;
};

}  // namespace

struct FlannKdTree3::Impl {
  std::unique_ptr<Tree> tree;
  std::size_t n = 0;
  flann::SearchParams exact;

  Impl() {
    exact.checks = flann::FLANN_CHECKS_UNLIMITED;
    exact.eps = 0.0f;
    exact.sorted = true;
  }

  template <class Result>
  void search(const Eigen::Vector3d& q, Result& r) const {
    if (!tree) return;
    ResultAdaptor<Result> adaptor(r);
    tree->findNeighbors(adaptor, q.data(), exact);
  }
};

FlannKdTree3::FlannKdTree3() : impl_(std::make_unique<Impl>()) {}
FlannKdTree3::FlannKdTree3(const std::vector<Eigen::Vector3d>& pts, int leaf_size) : FlannKdTree3() {
  build(pts, leaf_size);
}
FlannKdTree3::~FlannKdTree3() = default;
FlannKdTree3::FlannKdTree3(FlannKdTree3&&) noexcept = default;
FlannKdTree3& FlannKdTree3::operator=(FlannKdTree3&&) noexcept = default;

void FlannKdTree3::build(const std::vector<Eigen::Vector3d>& pts, int leaf_size) {
  if (leaf_size < 1) throw InvalidArgument("FlannKdTree3: leaf_size must be at least 1");
  if (!impl_) impl_ = std::make_unique<Impl>();
  impl_->tree.reset();
  impl_->n = pts.size();
  if (pts.empty()) return;  // FLANN does not build on zero points; queries find nothing
  // Eigen::Vector3d is three packed doubles: the vector is an n x 3 row-major matrix. FLANN
  // only reads it (its Matrix wants a non-const pointer) and, with reorder, copies it.
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));
  const flann::Matrix<double> data(const_cast<double*>(pts.front().data()), pts.size(), 3, sizeof(Eigen::Vector3d));
  impl_->tree = std::make_unique<Tree>(data, flann::KDTreeSingleIndexParams(leaf_size, true));
  impl_->tree->buildIndex();
}

std::size_t FlannKdTree3::size() const noexcept { return impl_ ? impl_->n : 0; }

int FlannKdTree3::nearest(const Eigen::Vector3d& q, double max_dist2, double& dist2) const {
  detail::NearestResult r(max_dist2);
  if (impl_) impl_->search(q, r);
  dist2 = r.dist2;
  return r.index;
}

std::vector<int> FlannKdTree3::knn(const Eigen::Vector3d& q, int k) const {
  if (k <= 0) return {};
  detail::KnnResult r{std::size_t(k)};
  if (impl_) impl_->search(q, r);
  return r.indices();
}

}  // namespace ifs
