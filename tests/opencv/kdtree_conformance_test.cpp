// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The packaged KD-trees (FlannKdTree3 from ifs::flann, NanoflannKdTree3 from ifs::nanoflann)
// enrolled in NeighbourIndexConformance (ifs/testing/neighbour_index.hpp: random points, ties,
// inclusive radius, knn, empty and rebuilt indexes against exhaustive search), and checked
// against the core's KdTree3 on real 7-Scenes clouds: the same nearest neighbour (index and
// squared distance, exactly), the same k nearest, and so the same ICP registration.
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/core/error.hpp>
#include <ifs/registration/icp.hpp>
#include <ifs/registration/point_cloud.hpp>
#ifdef IFS_TEST_HAVE_FLANN
#include <ifs/flann/flann_kdtree.hpp>
#endif
#ifdef IFS_TEST_HAVE_NANOFLANN
#include <ifs/nanoflann/nanoflann_kdtree.hpp>
#endif
#include <ifs/pipeline/contracts.hpp>
#include <ifs/testing/neighbour_index.hpp>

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
static_assert(contract::NeighbourIndex<FlannKdTree3>);
#endif
#ifdef IFS_TEST_HAVE_NANOFLANN
static_assert(contract::NeighbourIndex<NanoflannKdTree3>);
#endif
#endif

template <class I>
I built_on(const std::vector<Eigen::Vector3d>& pts) {
  I idx;
  idx.build(pts);
  return idx;
}

/// Every query: the same answers as KdTree3 (ifs::testing::same_neighbours: nearest within the
/// ICP's correspondence distances and unbounded, exactly at / just inside its own nearest
/// distance, k nearest for k = 1 and `k`).
template <class I>
void expect_same_as_kdtree(const std::vector<Eigen::Vector3d>& pts, const std::vector<Eigen::Vector3d>& queries, int k) {
  const KdTree3 ref(pts);
  const I idx = built_on<I>(pts);
  EXPECT_TRUE(ifs::testing::same_neighbours(idx, ref, queries, k));
  int found = 0;
  double d2 = 0.0;
  for (const auto& q : queries) found += ref.nearest(q, 0.01 * 0.01, d2) >= 0;
  EXPECT_GT(found, 0);  // the bounded searches find something too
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

TYPED_TEST(KdTreeConformance, AMissLeavesTheBoundInD2) {
  const std::vector<Eigen::Vector3d> none, one{Eigen::Vector3d(1, 2, 3)};
  double d2 = 0.0;
  EXPECT_EQ(built_on<TypeParam>(none).nearest(Eigen::Vector3d::Zero(), 1.0, d2), -1);
  EXPECT_EQ(d2, 1.0);
  EXPECT_EQ(built_on<TypeParam>(one).nearest(Eigen::Vector3d::Zero(), 2.0, d2), -1);
  EXPECT_EQ(d2, 2.0);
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

#ifdef IFS_TEST_HAVE_FLANN
INSTANTIATE_TYPED_TEST_SUITE_P(Flann, NeighbourIndexConformance, ::testing::Types<ifs::FlannKdTree3>);
#endif
#ifdef IFS_TEST_HAVE_NANOFLANN
INSTANTIATE_TYPED_TEST_SUITE_P(Nanoflann, NeighbourIndexConformance, ::testing::Types<ifs::NanoflannKdTree3>);
#endif
