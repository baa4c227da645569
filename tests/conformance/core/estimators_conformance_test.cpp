// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The built-in RigidEstimators enrolled in RigidEstimatorConformance (ifs/testing/rigid_estimator.hpp).
#include <memory>
#include <string>

#include <ifs/pipeline/any.hpp>
#include <ifs/registration/dense.hpp>
#include <ifs/registration/icp.hpp>
#include <ifs/registration/ransac.hpp>
#include <ifs/testing/rigid_estimator.hpp>

namespace {

/// DenseEstimator<Dense> in one mode (the features: FrameData with the frame's cloud, the
/// suite's default for an estimator with `dense.make_cloud`).
template <class Dense, ifs::DenseMode Mode>
struct DenseIn {
  using policy_type = ifs::DenseEstimator<Dense>;
  static policy_type make() {
    policy_type e;
    e.mode = Mode;
    return e;
  }
};
template <class Dense> using Hybrid = DenseIn<Dense, ifs::DenseMode::kHybrid>;
/// The hybrid as `ifs run` has it: refinement deferred to complete().
template <class Dense>
struct DeferredHybrid {
  using policy_type = ifs::DenseEstimator<Dense>;
  static policy_type make() {
    policy_type e;
    e.mode = ifs::DenseMode::kHybrid;
    e.defer_refinement = true;
    return e;
  }
};
template <class Dense> using DenseOnly = DenseIn<Dense, ifs::DenseMode::kDenseOnly>;

struct AnyRansac {
  using policy_type = ifs::AnyRigidEstimator;
  static ifs::AnyRigidEstimator make() { return ifs::AnyRigidEstimator(ifs::RansacSvdEstimator{}); }
};
/// AnyRigidEstimator over a dense estimator: the suite cannot see the wrapped `dense`, so the
/// setup says how a view becomes FrameData (as WithDenseCloud<..., GeneralizedIcp> would).
struct AnyHybridGicp {
  using policy_type = ifs::AnyRigidEstimator;
  static ifs::AnyRigidEstimator make() { return ifs::AnyRigidEstimator(Hybrid<ifs::GeneralizedIcp>::make()); }
  static ifs::FrameData features(const ifs::AnyRigidEstimator&, const ifs::Frame& view, const ifs::FrameFeatures& base) {
    ifs::FrameData d(base);
    d.cloud = std::make_shared<const ifs::PreparedCloud>(ifs::GeneralizedIcp{}.make_cloud(view));
    return d;
  }
};

}  // namespace

INSTANTIATE_TYPED_TEST_SUITE_P(Ransac, RigidEstimatorConformance, ::testing::Types<ifs::RansacSvdEstimator>);
using DenseHybridRigidEstimatorTypes = ::testing::Types<Hybrid<ifs::IcpPointToPoint>, Hybrid<ifs::IcpPointToPlane>,
                                                Hybrid<ifs::GeneralizedIcp>, DeferredHybrid<ifs::GeneralizedIcp>>;
INSTANTIATE_TYPED_TEST_SUITE_P(DenseHybrid, RigidEstimatorConformance, DenseHybridRigidEstimatorTypes);
using DenseOnlyRigidEstimatorTypes = ::testing::Types<DenseOnly<ifs::IcpPointToPoint>, DenseOnly<ifs::IcpPointToPlane>,
                                                DenseOnly<ifs::GeneralizedIcp>>;
INSTANTIATE_TYPED_TEST_SUITE_P(DenseOnly, RigidEstimatorConformance, DenseOnlyRigidEstimatorTypes);
using AnyRigidEstimatorTypes = ::testing::Types<AnyRansac, AnyHybridGicp>;
INSTANTIATE_TYPED_TEST_SUITE_P(Any, RigidEstimatorConformance, AnyRigidEstimatorTypes);

namespace {

// Deferring the hybrid's refinement changes what estimate() returns (RANSAC's result, enough for
// the selector), never what a kept registration is: complete(estimate()) with deferral is
// estimate() without it, bit for bit, and the deferred estimate() keeps the visual inlier count.
TEST(DeferredHybrid, CompletedIsTheUndeferredResult) {
  using Gicp = DeferredHybrid<ifs::GeneralizedIcp>;
  const auto deferred = Gicp::make();
  auto plain = deferred;
  plain.defer_refinement = false;
  int refined = 0;
  for (const ifs::Pose& T : ifs::testing::motions_for<Gicp>()) {
    const auto c = ifs::testing::estimator_case<Gicp>(deferred, T);
    const ifs::RigidResult cheap = deferred.estimate(c.correspondences, c.origin, c.candidate);
    const ifs::RigidResult full = plain.estimate(c.correspondences, c.origin, c.candidate);
    const ifs::RigidResult completed = deferred.complete(cheap, c.origin, c.candidate);
    ASSERT_TRUE(cheap.valid);
    EXPECT_STREQ(cheap.method, "ransac");
    EXPECT_EQ(cheap.inliers, full.inliers) << "the selector sees the same inlier count";
    EXPECT_EQ(completed.valid, full.valid);
    EXPECT_STREQ(completed.method, full.method);
    EXPECT_EQ(completed.inliers, full.inliers);
    EXPECT_EQ(completed.T_origin_candidate.matrix(), full.T_origin_candidate.matrix());
    refined += std::string(full.method) == "ransac+icp";
    // Completing what is complete changes nothing; the undeferred estimator's complete() is a no-op.
    EXPECT_EQ(plain.complete(full, c.origin, c.candidate).T_origin_candidate.matrix(), full.T_origin_candidate.matrix());
  }
  EXPECT_GT(refined, 0) << "no motion exercised the refinement";
}

}  // namespace

namespace {

using AutoEstimator = DenseIn<ifs::IcpPointToPlane, ifs::DenseMode::kFeaturesFirst>;

// A weak keyframe step (fewer RANSAC inliers than refine_below_inliers) that RANSAC got
// `off_deg` wrong about `axis`, its position `off_m` wrong along x, as few clustered inliers
// on dim texture can.
ifs::RigidResult weak_ransac_step(const AutoEstimator::policy_type& e, const ifs::Pose& T, double off_deg, double off_m) {
  ifs::RigidResult r;
  r.valid = true;
  r.inliers = e.gate.refine_below_inliers - 1;
  r.method = "ransac";
  r.T_origin_candidate = T * ifs::testing::motion({off_m, 0.0, 0.0}, off_deg, {0.2, 1.0, 0.1});
  return r;
}

// The `auto` estimator's refinement where RANSAC's rotation is 8 deg wrong: ICP from it reaches
// the true motion, beyond the agreement bounds (0.10 m / 5 deg), and its pose replaces RANSAC's
// ("icp>ransac"): the room's geometry leaves no direction unobserved and the position moved
// little. With the override off (override_max_dof -1), or where ICP would move the position
// further than override_max_translation_m, RANSAC's pose is kept as it was; within the bounds
// the refinement is the usual "ransac+icp".
TEST(FeaturesFirst, ICPReplacesAWeakStepsRotationBeyondTheBoundsWhereTheGeometryPinsIt) {
  const auto e = AutoEstimator::make();
  const ifs::Pose T = ifs::testing::motion({0.02, -0.01, 0.015}, 1.5, {1.0, 2.0, 0.5});
  const auto c = ifs::testing::estimator_case<AutoEstimator>(e, T);
  const ifs::RigidResult wrong = weak_ransac_step(e, T, 8.0, 0.03);
  ASSERT_GT(ifs::pose_difference(T, wrong.T_origin_candidate).rotation_deg, e.gate.max_rotation_deg);

  const ifs::RigidResult out = e.refine(wrong, c.origin, c.candidate);
  EXPECT_TRUE(out.valid);
  EXPECT_STREQ(out.method, "icp>ransac");
  EXPECT_EQ(out.degenerate_dof, 0);
  EXPECT_EQ(out.inliers, wrong.inliers) << "the inliers stay the features' own";
  const ifs::PoseDifference d = ifs::pose_difference(T, out.T_origin_candidate);
  EXPECT_LT(d.rotation_deg, 0.5);
  EXPECT_LT(d.translation_m, 0.01);

  auto never = e;
  never.gate.override_max_dof = -1;
  const ifs::RigidResult kept = never.refine(wrong, c.origin, c.candidate);
  EXPECT_STREQ(kept.method, "ransac");
  EXPECT_EQ(kept.T_origin_candidate.matrix(), wrong.T_origin_candidate.matrix());

  auto near = e;
  near.gate.override_max_translation_m = 0.5 * ifs::pose_difference(out.T_origin_candidate, wrong.T_origin_candidate).translation_m;
  EXPECT_STREQ(near.refine(wrong, c.origin, c.candidate).method, "ransac");

  const ifs::RigidResult close = weak_ransac_step(e, T, 2.0, 0.03);
  const ifs::RigidResult refined = never.refine(close, c.origin, c.candidate);
  EXPECT_STREQ(refined.method, "ransac+icp");
  EXPECT_LT(ifs::pose_difference(T, refined.T_origin_candidate).rotation_deg, 0.5);
}

}  // namespace
