// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The ICP estimators' NeighbourIndex policy (icp.hpp): KdTree3 and a counting brute-force index
// enrolled in NeighbourIndexConformance (ifs/testing/neighbour_index.hpp: the rules, inclusive
// radius and ties to the lower index, against exhaustive search), and estimators instantiated on
// another index giving the very same registration. The packaged indexes (FLANN, nanoflann) are
// enrolled, and checked against KdTree3 on real clouds, in tests/opencv/kdtree_conformance_test.cpp.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/pipeline/contracts.hpp>
#include <ifs/registration/icp.hpp>
#include <ifs/registration/point_cloud.hpp>
#include <ifs/testing/neighbour_index.hpp>

namespace ifs {
namespace {

/// The rules of a NeighbourIndex, by exhaustive search; counts its builds.
class BruteForceIndex {
 public:
  void build(const std::vector<Eigen::Vector3d>& pts) {
    pts_ = &pts;
    ++builds;
  }
  std::size_t size() const noexcept { return pts_ ? pts_->size() : 0; }
  int nearest(const Eigen::Vector3d& q, double max_dist2, double& dist2) const {
    detail::NearestResult r(max_dist2);
    for (std::size_t i = 0; i < size(); ++i) r.offer(((*pts_)[i] - q).squaredNorm(), int(i));
    dist2 = r.dist2;
    return r.index;
  }
  std::vector<int> knn(const Eigen::Vector3d& q, int k) const {
    detail::KnnResult r(std::size_t(std::max(0, k)));
    for (std::size_t i = 0; i < size(); ++i) r.offer(((*pts_)[i] - q).squaredNorm(), int(i));
    return r.indices();
  }
  int builds = 0;

 private:
  const std::vector<Eigen::Vector3d>* pts_ = nullptr;
};

#ifdef IFS_HAS_CONCEPTS
static_assert(contract::NeighbourIndex<BruteForceIndex>);
#endif

// Three walls and a box, noisy: a scene ICP registers in a few iterations.
std::vector<Eigen::Vector3d> corner(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double a = u(rng), b = u(rng), pick = u(rng);
    Eigen::Vector3d p = pick < 0.4 ? Eigen::Vector3d(2.0 * a - 1.0, 1.6 * b - 0.8, 2.5)
                        : pick < 0.7 ? Eigen::Vector3d(2.0 * a - 1.0, 0.8, 1.0 + 1.5 * b)
                        : pick < 0.9 ? Eigen::Vector3d(-1.0, 1.6 * a - 0.8, 1.0 + 1.5 * b)
                                     : Eigen::Vector3d(0.2 + 0.4 * a, 0.5, 1.6 + 0.4 * b);
    pts.push_back(p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  return pts;
}

PointCloud cloud_of(std::vector<Eigen::Vector3d> pts) {
  PointCloud c;
  c.points = std::move(pts);
  estimate_normals_knn(c, 15);
  estimate_covariances(c, 20, 1e-3);
  return c;
}

TEST(NeighbourIndex, KdTree3MissLeavesTheBoundInD2) {
  std::vector<Eigen::Vector3d> pts;
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 8; ++y)
      for (int z = 0; z < 8; ++z) pts.emplace_back(z, x, y);
  const KdTree3 tree(pts, 4);
  double d2 = 0.0;
  const double bound = std::nextafter(0.75, 0.0);  // (3.5, 3.5, 3.5): eight points at 0.75
  EXPECT_EQ(tree.nearest(Eigen::Vector3d(3.5, 3.5, 3.5), bound, d2), -1);
  EXPECT_EQ(d2, bound);
}

template <class E>
class IcpWithAnotherIndex : public ::testing::Test {};
using EstimatorPairs =
    ::testing::Types<std::pair<IcpPointToPoint, BasicIcpPointToPoint<BruteForceIndex>>,
                     std::pair<IcpPointToPlane, BasicIcpPointToPlane<BruteForceIndex>>,
                     std::pair<GeneralizedIcp, BasicGeneralizedIcp<BruteForceIndex>>>;
TYPED_TEST_SUITE(IcpWithAnotherIndex, EstimatorPairs);

TYPED_TEST(IcpWithAnotherIndex, GivesTheSameRegistration) {
  using Own = typename TypeParam::first_type;
  using Other = typename TypeParam::second_type;
  static_assert(std::is_same_v<typename Own::NeighbourIndex, KdTree3>);
  static_assert(std::is_same_v<typename Other::Prepared, BasicPreparedCloud<BruteForceIndex>>);
  const Pose T = make_pose({0.03, -0.02, 0.02}, Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 2, 0.5).normalized())));
  const PointCloud origin = cloud_of(corner(2000, 21));
  std::vector<Eigen::Vector3d> cand_pts = corner(2000, 22);
  for (auto& p : cand_pts) p = T.inverse() * p;
  const PointCloud cand = cloud_of(std::move(cand_pts));
  const RigidResult a = Own().register_clouds(origin, cand);
  const RigidResult b = Other().register_clouds(origin, cand);
  ASSERT_TRUE(a.valid) << a.failure;
  EXPECT_EQ(b.valid, a.valid);
  EXPECT_EQ(b.iterations, a.iterations);
  EXPECT_EQ(b.inlier_indices, a.inlier_indices);
  EXPECT_EQ(b.inlier_rmse_m, a.inlier_rmse_m);
  EXPECT_EQ(std::memcmp(a.T_origin_candidate.matrix().data(), b.T_origin_candidate.matrix().data(), 16 * sizeof(double)), 0);
  // The prepared path: one build for the origin, shared by copies, the same answer.
  const typename Other::Prepared prepared(origin);
  const typename Other::Prepared copy = prepared;  // NOLINT(performance-unnecessary-copy-initialization)
  EXPECT_EQ(&copy.tree(), &prepared.tree());
  EXPECT_EQ(copy.tree().builds, 1);
  const RigidResult p = Other().register_prepared(copy, cand);
  EXPECT_EQ(p.T_origin_candidate.matrix(), b.T_origin_candidate.matrix());
}

TEST(NeighbourIndex, CovariancesAndNormalsThroughAnyIndex) {
  PointCloud a, b;
  a.points = b.points = corner(1500, 31);
  estimate_covariances(a, 20, 1e-3);
  estimate_covariances<BruteForceIndex>(b, 20, 1e-3);
  estimate_normals_knn(a, 15);
  estimate_normals_knn<BruteForceIndex>(b, 15);
  ASSERT_EQ(a.covariances.size(), b.covariances.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.covariances[i], b.covariances[i]);
    EXPECT_EQ(a.normals[i], b.normals[i]);
  }
}

TEST(NeighbourIndex, EmptyPreparedCloudIsInvalidNotAnException) {
  const BasicPreparedCloud<BruteForceIndex> empty;
  EXPECT_EQ(empty.tree().size(), 0u);
  const RigidResult r = BasicGeneralizedIcp<BruteForceIndex>().register_prepared(empty, cloud_of(corner(100, 41)));
  EXPECT_FALSE(r.valid);
  EXPECT_STREQ(r.failure, "empty cloud");
}

}  // namespace
}  // namespace ifs

using CoreIndexTypes = ::testing::Types<ifs::KdTree3, ifs::BruteForceIndex>;
INSTANTIATE_TYPED_TEST_SUITE_P(Core, NeighbourIndexConformance, CoreIndexTypes);
