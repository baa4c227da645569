// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The NeighbourIndex conformance of the packaged KD-trees (FlannKdTree3 from ifs::flann,
// NanoflannKdTree3 from ifs::nanoflann) against the core's KdTree3: the same nearest neighbour
// (index and squared distance, exactly) on real 7-Scenes clouds and on random points, the
// same inclusive radius and tie rule, the same k nearest, and so the same ICP registration.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/core/error.hpp>
#include <ifs/core/icp.hpp>
#include <ifs/core/point_cloud.hpp>
#ifdef IFS_TEST_HAVE_FLANN
#include <ifs/flann/flann_kdtree.hpp>
#endif
#ifdef IFS_TEST_HAVE_NANOFLANN
#include <ifs/nanoflann/nanoflann_kdtree.hpp>
#endif
#ifdef IFS_HAS_CONCEPTS
#include <ifs/core/concepts.hpp>
#endif

#include "opencv/feature_fixtures.hpp"

namespace ifs {
namespace {

template <class I>
class KdTreeConformance : public ::testing::Test {};
using PackagedIndexes = ::testing::Types<KdTree3
#ifdef IFS_TEST_HAVE_FLANN
                                         ,
                                         FlannKdTree3
#endif
#ifdef IFS_TEST_HAVE_NANOFLANN
                                         ,
                                         NanoflannKdTree3
#endif
                                         >;
TYPED_TEST_SUITE(KdTreeConformance, PackagedIndexes);

#ifdef IFS_HAS_CONCEPTS
#ifdef IFS_TEST_HAVE_FLANN
static_assert(NeighbourIndexLike<FlannKdTree3>);
#endif
#ifdef IFS_TEST_HAVE_NANOFLANN
static_assert(NeighbourIndexLike<NanoflannKdTree3>);
#endif
#endif

template <class I>
I built_on(const std::vector<Eigen::Vector3d>& pts) {
  I idx;
  idx.build(pts);
  return idx;
}

/// Every query: the same nearest (index and squared distance) as KdTree3 unbounded, within the
/// ICP's correspondence distances, and exactly at / just inside its own nearest distance; the
/// same k nearest for k = 1 and `k`.
template <class I>
void expect_same_as_kdtree(const std::vector<Eigen::Vector3d>& pts, const std::vector<Eigen::Vector3d>& queries, int k) {
  const KdTree3 ref(pts);
  const I idx = built_on<I>(pts);
  ASSERT_EQ(idx.size(), pts.size());
  int found = 0;
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const Eigen::Vector3d& x = queries[q];
    double dr = 0.0, di = 0.0;
    for (double r2 : {std::numeric_limits<double>::infinity(), 0.25 * 0.25, 0.08 * 0.08, 0.01 * 0.01}) {
      const int jr = ref.nearest(x, r2, dr);
      ASSERT_EQ(idx.nearest(x, r2, di), jr) << "query " << q << " radius^2 " << r2;
      ASSERT_EQ(di, dr) << "query " << q;
      found += jr >= 0;
    }
    const int j = ref.nearest(x, std::numeric_limits<double>::infinity(), dr);
    ASSERT_EQ(idx.nearest(x, dr, di), j) << "query " << q << ": the radius is inclusive";
    if (dr > 0.0) {  // just inside the nearest distance: none (a query on a point has none inside)
      ASSERT_EQ(idx.nearest(x, std::nextafter(dr, 0.0), di), -1) << "query " << q;
    }
    ASSERT_EQ(idx.knn(x, 1), std::vector<int>{j});
    ASSERT_EQ(idx.knn(x, k), ref.knn(x, k)) << "query " << q;
  }
  EXPECT_GT(found, int(queries.size()));  // the bounded searches find something too
}

/// A 7-Scenes frame's cloud as ICP builds it (3000 points with normals), or all of it.
PointCloud seven_scenes_cloud(int i, int max_points) {
  CloudSettings cs;
  cs.max_points = max_points;
  cs.normals = max_points > 0;
  return cloud_from_depth(test::seven_scenes_frame(i), cs);
}

TYPED_TEST(KdTreeConformance, SameNearestNeighboursOnARealCloud) {
  // The candidate's points of a real pair, in the origin's frame by the ground truth: the
  // queries of ICP's last iterations. The brute-force check pins the reference itself.
  const PointCloud origin = seven_scenes_cloud(0, 3000), cand = seven_scenes_cloud(10, 3000);
  ASSERT_GT(origin.size(), 2900u);
  const Pose T(Eigen::Matrix4d(test::seven_scenes_pose(0).inverse() * test::seven_scenes_pose(10)));
  std::vector<Eigen::Vector3d> queries;
  for (const auto& p : cand.points) queries.push_back(T * p);
  expect_same_as_kdtree<TypeParam>(origin.points, queries, 20);
  const KdTree3 ref(origin.points);
  for (std::size_t q = 0; q < queries.size(); q += 7) {
    double best = std::numeric_limits<double>::infinity(), d2 = 0.0;
    int bj = -1;
    for (std::size_t i = 0; i < origin.size(); ++i)
      if ((origin.points[i] - queries[q]).squaredNorm() < best) best = (origin.points[i] - queries[q]).squaredNorm(), bj = int(i);
    ASSERT_EQ(ref.nearest(queries[q], 1e9, d2), bj);
  }
}

TYPED_TEST(KdTreeConformance, SameNearestNeighboursOnAFullResolutionCloud) {
  const PointCloud origin = seven_scenes_cloud(0, 0), cand = seven_scenes_cloud(5, 3000);
  ASSERT_GT(origin.size(), 200000u);
  expect_same_as_kdtree<TypeParam>(origin.points, cand.points, 8);
}

TYPED_TEST(KdTreeConformance, SameNearestNeighboursOnRandomPointsAndALattice) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> pts(5000), queries(500);
  for (auto& p : pts) p = {u(rng), u(rng), 0.3 * u(rng)};
  for (auto& q : queries) q = {1.2 * u(rng), 1.2 * u(rng), u(rng)};
  expect_same_as_kdtree<TypeParam>(pts, queries, 10);
  // Ties: a lattice queried at cell centres, edge midpoints and lattice points.
  std::vector<Eigen::Vector3d> lattice, lq;
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y)
      for (int z = 0; z < 6; ++z) lattice.emplace_back(0.1 * y, 0.1 * z, 0.1 * x);
  for (int x = 0; x < 9; ++x)
    for (int y = 0; y < 9; ++y) {
      lq.emplace_back(0.1 * x + 0.05, 0.1 * y + 0.05, 0.25);
      lq.emplace_back(0.1 * x, 0.1 * y + 0.05, 0.3);
      lq.emplace_back(0.1 * x, 0.1 * y, 0.2);
    }
  expect_same_as_kdtree<TypeParam>(lattice, lq, 6);
}

TYPED_TEST(KdTreeConformance, EmptyAndTinyIndexes) {
  const std::vector<Eigen::Vector3d> none, one{Eigen::Vector3d(1, 2, 3)};
  const TypeParam a = built_on<TypeParam>(none);
  double d2 = 0.0;
  EXPECT_EQ(a.size(), 0u);
  EXPECT_EQ(a.nearest(Eigen::Vector3d::Zero(), 1.0, d2), -1);
  EXPECT_EQ(d2, 1.0);
  EXPECT_TRUE(a.knn(Eigen::Vector3d::Zero(), 3).empty());
  const TypeParam b = built_on<TypeParam>(one);
  EXPECT_EQ(b.nearest(Eigen::Vector3d(1, 2, 4), 1.0, d2), 0);
  EXPECT_EQ(d2, 1.0);
  EXPECT_EQ(b.knn(Eigen::Vector3d::Zero(), 3), std::vector<int>{0});
  EXPECT_TRUE(b.knn(Eigen::Vector3d::Zero(), 0).empty());
  // Rebuilt on other points: only those count.
  TypeParam c;
  c.build(one);
  c.build(none);
  EXPECT_EQ(c.nearest(Eigen::Vector3d(1, 2, 3), 1.0, d2), -1);
}

TYPED_TEST(KdTreeConformance, SameRegistrationOnARealPair) {
  const BasicGeneralizedIcp<TypeParam> gicp;
  const GeneralizedIcp own;
  const Frame f0 = test::seven_scenes_frame(100), f1 = test::seven_scenes_frame(110);
  const auto origin = gicp.make_prepared(f0);
  const RigidResult a = gicp.register_prepared(origin, gicp.make_cloud(f1));
  const RigidResult b = own.register_prepared(own.make_prepared(f0), own.make_cloud(f1));
  ASSERT_TRUE(b.valid) << b.failure;
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.inlier_indices, b.inlier_indices);
  EXPECT_EQ(std::memcmp(a.T_origin_candidate.matrix().data(), b.T_origin_candidate.matrix().data(), 16 * sizeof(double)), 0);
  const BasicIcpPointToPlane<TypeParam> plane;
  const RigidResult c = plane.register_frames(f0, f1), d = IcpPointToPlane().register_frames(f0, f1);
  EXPECT_EQ(c.iterations, d.iterations);
  EXPECT_EQ(c.T_origin_candidate.matrix(), d.T_origin_candidate.matrix());
}

#ifdef IFS_TEST_HAVE_FLANN
TEST(FlannKdTree3, BadLeafSizeIsAnInvalidArgument) {
  EXPECT_THROW(FlannKdTree3(std::vector<Eigen::Vector3d>{}, 0), InvalidArgument);
}
#endif
#ifdef IFS_TEST_HAVE_NANOFLANN
TEST(NanoflannKdTree3, BadLeafSizeIsAnInvalidArgument) {
  EXPECT_THROW(NanoflannKdTree3(std::vector<Eigen::Vector3d>{}, 0), InvalidArgument);
}
#endif

}  // namespace
}  // namespace ifs
