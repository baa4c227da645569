// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Dense ICP on real 7-Scenes depth frames against the ground truth relative pose.
//
// The ground truth is KinectFusion's, read as the library reads it (rotations re-orthonormalised:
// the files' 0.9999-norm columns alone put two equal rotations ~1 deg apart, the "1 deg
// frame-to-frame jitter" of data/7scenes-seq/SOURCE.txt). Besides the bounds against it, two
// checks are ground-truth free: ICP's residual is no worse than the ground truth's, and relative
// poses compose (0->5->10 against 0->10).
#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/registration/icp.hpp>

#include "opencv/feature_fixtures.hpp"

namespace ifs {
namespace {

constexpr double kPi = 3.14159265358979323846;

double rotation_error_deg(const Pose& a, const Pose& b) {
  return rotation_angle_rad((a.linear().transpose() * b.linear()).eval()) * 180.0 / kPi;
}
double translation_error_m(const Pose& a, const Pose& b) { return (a.translation() - b.translation()).norm(); }

Pose gt_origin_candidate(int origin, int candidate) {
  const Pose T_w_o(test::seven_scenes_pose(origin)), T_w_c(test::seven_scenes_pose(candidate));
  return T_w_o.inverse() * T_w_c;
}

// Point-to-plane RMS residual of the candidate's points at pose T (pairs within 8 cm).
double residual_m(const PointCloud& origin, const PointCloud& cand, const Pose& T) {
  const KdTree3 tree(origin.points);
  IcpSettings s;
  const auto pairs = detail::icp_pairs(origin, tree, cand, T, s, 0.08);
  double sse = 0.0;
  for (const auto& p : pairs) {
    const double e = origin.normals[std::size_t(p.o)].dot(T * cand.points[std::size_t(p.c)] - origin.points[std::size_t(p.o)]);
    sse += e * e;
  }
  return pairs.empty() ? 1e9 : std::sqrt(sse / double(pairs.size()));
}

// Measured on these pairs (identity start, defaults, 3000 random points per frame):
//                       translation error (max)     rotation error (max)
//   point-to-point      27 mm (300-310)             1.24 deg (100-110)
//   point-to-plane      15 mm (900-910)             0.79 deg (100-110)
//   GICP                15 mm (900-910)             0.62 deg (100-110)
template <class E> constexpr double kTolM = 0.022;
template <> constexpr double kTolM<IcpPointToPoint> = 0.035;
template <class E> constexpr double kTolDeg = 1.0;
template <> constexpr double kTolDeg<IcpPointToPoint> = 1.6;

const std::vector<std::pair<int, int>> kPairs = {{0, 5}, {0, 10}, {100, 110}, {300, 310}, {500, 510}, {700, 710}, {900, 910}};

template <class E>
class IcpReal : public ::testing::Test {};
using Estimators = ::testing::Types<IcpPointToPoint, IcpPointToPlane, GeneralizedIcp>;
TYPED_TEST_SUITE(IcpReal, Estimators);

TYPED_TEST(IcpReal, AgreesWithGroundTruthOnNearbyPairs) {
  const TypeParam est;
  for (const auto& [i, j] : kPairs) {
    const PointCloud o = est.make_cloud(test::seven_scenes_frame(i));
    const PointCloud c = est.make_cloud(test::seven_scenes_frame(j));
    const RigidResult r = est.register_clouds(o, c);
    const Pose gt = gt_origin_candidate(i, j);
    ASSERT_TRUE(r.valid) << i << "-" << j << ": " << r.failure;
    EXPECT_LT(translation_error_m(r.T_origin_candidate, gt), kTolM<TypeParam>) << i << "-" << j;
    EXPECT_LT(rotation_error_deg(r.T_origin_candidate, gt), kTolDeg<TypeParam>) << i << "-" << j;
    EXPECT_GT(double(r.inliers) / double(c.size()), 0.9) << i << "-" << j;
    EXPECT_LT(r.inlier_rmse_m, 0.013) << i << "-" << j;  // measured 7.8-11.4 mm
    // Ground-truth free: the point-to-plane residual at the pose of an estimator that minimises
    // it (not point-to-point's: 11.4 against 10.4 mm at 300-310) is no worse than at the
    // ground truth's.
    if constexpr (!std::is_same_v<TypeParam, IcpPointToPoint>) {
      EXPECT_LT(residual_m(o, c, r.T_origin_candidate), residual_m(o, c, gt) + 0.0005) << i << "-" << j;
    }
  }
}

TYPED_TEST(IcpReal, RelativePosesCompose) {
  const TypeParam est;
  const PointCloud c0 = est.make_cloud(test::seven_scenes_frame(100));
  const PointCloud c5 = est.make_cloud(test::seven_scenes_frame(105));
  const PointCloud c10 = est.make_cloud(test::seven_scenes_frame(110));
  const RigidResult a = est.register_clouds(c0, c5), b = est.register_clouds(c5, c10), ab = est.register_clouds(c0, c10);
  ASSERT_TRUE(a.valid && b.valid && ab.valid);
  const Pose chained = a.T_origin_candidate * b.T_origin_candidate;
  EXPECT_LT(translation_error_m(chained, ab.T_origin_candidate), 0.015);
  EXPECT_LT(rotation_error_deg(chained, ab.T_origin_candidate), 0.6);
}

TYPED_TEST(IcpReal, IdentityOnTheSameFrame) {
  const TypeParam est;
  const Frame f = test::seven_scenes_frame(300);
  const RigidResult r = est.register_frames(f, f);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_LT(r.T_origin_candidate.translation().norm(), 1e-6);
  EXPECT_LT(rotation_error_deg(r.T_origin_candidate, Pose::Identity()), 1e-4);
}

// Far-apart views of the kitchen (0.5-0.8 m and 5-55 deg apart) from an identity start: ICP
// lands in a wrong local minimum, and must say so.
TYPED_TEST(IcpReal, NeverAFalseSuccessOnUnrelatedViews) {
  const TypeParam est;
  for (const auto& [i, j] : std::vector<std::pair<int, int>>{{0, 500}, {0, 900}, {200, 700}}) {
    const RigidResult r = est.register_frames(test::seven_scenes_frame(i), test::seven_scenes_frame(j));
    EXPECT_FALSE(r.valid) << i << "-" << j << ": error "
                          << translation_error_m(r.T_origin_candidate, gt_origin_candidate(i, j)) << " m";
    EXPECT_STRNE(r.failure, "");
  }
}

}  // namespace
}  // namespace ifs
