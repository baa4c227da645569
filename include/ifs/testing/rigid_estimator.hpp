// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// RigidEstimatorConformance: the RigidEstimator contract (pipeline/contracts.hpp) checked on exact correspondences and rendered depth frames.
//
//   INSTANTIATE_TYPED_TEST_SUITE_P(Mine, RigidEstimatorConformance, ::testing::Types<MyEstimator>);
//
// Each case is a pair of views of the synthetic room (synthetic.hpp) under a known motion
// T_origin_candidate: the exact correspondences of landmarks both views see and, for an
// estimator over frames, each view's features (features_type). Checked: the motion is
// recovered (valid, no failure, some inliers, within the tolerances); no data, two pairs,
// collinear or coincident points give an invalid result with a failure string (never an
// exception); the same input gives the same result, from the estimator and from another one
// built the same way.
//
// Optional setup hooks (setup.hpp):
//   using features_type = F;    what the estimator gets of a frame; default FrameData when it
//                               estimates over FrameData only, else FrameFeatures
//   static F features(const Policy& e, const Frame& view, const FrameFeatures& base);
//                               the view's features from its exact ones (`base`: the
//                               landmarks' points, keypoints, descriptors); default: `base`,
//                               plus for FrameData the frame and, when the estimator has a
//                               `dense.make_cloud(frame)` (DenseEstimator), its cloud
//   static std::vector<Pose> motions();   the motions to recover (default estimator_motions())
//   static constexpr double translation_tolerance_m, rotation_tolerance_deg;   default 1e-6 m
//                               and 1e-4 deg, or 0.01 m and 0.5 deg for estimators over frames
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/pipeline/contracts.hpp>
#include <ifs/registration/dense.hpp>
#include <ifs/registration/rigid.hpp>
#include <ifs/registration/rigid_result.hpp>
#include <ifs/testing/setup.hpp>
#include <ifs/testing/synthetic.hpp>

namespace ifs::testing {

/// Identity, a small and a moderate motion (within ICP's basin from identity).
inline std::vector<Pose> estimator_motions() {
  return {Pose::Identity(), motion({0.02, -0.01, 0.015}, 1.5, {1.0, 2.0, 0.5}),
          motion({0.05, 0.02, -0.04}, 4.0, {0.3, 1.0, 0.2})};
}

namespace detail {
template <class S, class E>
using estimator_features_hook_t = decltype(S::features(std::declval<const E&>(), std::declval<const Frame&>(),
                                                       std::declval<const FrameFeatures&>()));
template <class E> using dense_cloud_t = decltype(std::declval<const E&>().dense.make_cloud(std::declval<const Frame&>()));
template <class S> using motions_hook_t = decltype(S::motions());
}  // namespace detail

/// What the estimator of P gets of a frame.
template <class P, class E = policy_t<P>>
using estimator_features_t =
    features_or_t<P, std::conditional_t<traits::has_frame_estimate_v<E, FrameData> && !traits::has_frame_estimate_v<E, FrameFeatures>,
                                        FrameData, FrameFeatures>>;

/// The features of a view for P's estimator (the setup's `features` hook, or the default).
template <class P, class E = policy_t<P>, class F = estimator_features_t<P>>
F estimator_features(const E& e, const Frame& view, const FrameFeatures& base) {
  if constexpr (!std::is_same_v<traits::detected_t<detail::estimator_features_hook_t, Setup<P>, E>, traits::detail::Nonesuch>) {
    return Setup<P>::features(e, view, base);
  } else {
    F out{};
    static_cast<FrameFeatures&>(out) = base;
    if constexpr (std::is_base_of_v<FrameData, F>) {
      out.frame = std::make_shared<const Frame>(view);
      if constexpr (!std::is_same_v<traits::detected_t<detail::dense_cloud_t, E>, traits::detail::Nonesuch>)
        out.cloud = std::make_shared<const PreparedCloud>(e.dense.make_cloud(view));
    }
    return out;
  }
}

/// e's estimate the way the pipeline asks for it (over the frames when it can).
template <class E, class F>
RigidResult estimate_as_pipeline(const E& e, const Correspondences& c, const F& origin, const F& candidate) {
  RigidResult r;
  if constexpr (traits::has_frame_estimate_v<E, F>)
    r = e.estimate(c, origin, candidate);
  else
    r = e.estimate(c);
  if constexpr (traits::has_complete_v<E, F>) r = e.complete(r, origin, candidate);  // a registration the pipeline keeps
  return r;
}

/// Two views of the synthetic room under a known motion, with their exact correspondences.
template <class F>
struct EstimatorCase {
  Pose T_origin_candidate = Pose::Identity();
  Correspondences correspondences;
  F origin{}, candidate{};
};

template <class P>
EstimatorCase<estimator_features_t<P>> estimator_case(const policy_t<P>& e, const Pose& T_origin_candidate) {
  const SyntheticScene scene;
  const Pose P0 = synthetic_camera(4), P1 = P0 * T_origin_candidate;
  const Frame f0 = scene.render(P0, 4, 4.0 / 30.0), f1 = scene.render(P1, 5, 5.0 / 30.0);
  std::vector<Eigen::Vector3d> both;
  for (const auto& X : scene.landmarks(P0, 300, 77))
    if (scene.sees(P1, X)) both.push_back(X);
  const LabelledFeatures l0 = labelled_features(scene, both, P0, 4), l1 = labelled_features(scene, both, P1, 5);
  EstimatorCase<estimator_features_t<P>> out;
  out.T_origin_candidate = T_origin_candidate;
  const Pose P0_inv = P0.inverse(), P1_inv = P1.inverse();
  for (const auto& X : both) {
    out.correspondences.origin.push_back(P0_inv * X);
    out.correspondences.candidate.push_back(P1_inv * X);
  }
  out.origin = estimator_features<P>(e, f0, l0.features);
  out.candidate = estimator_features<P>(e, f1, l1.features);
  return out;
}

template <class P>
std::vector<Pose> motions_for() {
  if constexpr (!std::is_same_v<traits::detected_t<detail::motions_hook_t, Setup<P>>, traits::detail::Nonesuch>)
    return Setup<P>::motions();
  else
    return estimator_motions();
}

/// Degenerate inputs: (name, correspondences), all without frame data.
inline std::vector<std::pair<std::string, Correspondences>> degenerate_correspondences() {
  const Pose T = motion({0.03, 0.0, 0.01}, 2.0, {0, 1, 0});
  std::vector<std::pair<std::string, Correspondences>> out;
  out.emplace_back("no correspondences", Correspondences{});
  Correspondences two = exact_correspondences(2, T, 3);
  out.emplace_back("two correspondences", two);
  Correspondences line, point;
  for (int i = 0; i < 80; ++i) {
    const Eigen::Vector3d p(-0.4 + 0.01 * i, 0.1 + 0.002 * i, 2.0 + 0.005 * i);
    line.origin.push_back(p);
    line.candidate.push_back(T.inverse() * p);
    point.origin.emplace_back(0.1, 0.2, 1.5);
    point.candidate.push_back(T.inverse() * Eigen::Vector3d(0.1, 0.2, 1.5));
  }
  out.emplace_back("80 collinear correspondences", line);
  out.emplace_back("80 copies of one correspondence", point);
  return out;
}

}  // namespace ifs::testing

template <class P>
class RigidEstimatorConformance : public ::testing::Test {
 public:
  using Policy = ifs::testing::policy_t<P>;
  using Features = ifs::testing::estimator_features_t<P>;
  static_assert(ifs::traits::check_rigid_estimator<Policy, Features>());
  static Policy make() { return ifs::testing::make<P>(); }
  static constexpr bool kOverFrames = ifs::traits::has_frame_estimate_v<Policy, Features>;
  static double translation_tolerance_m() {
    return IFS_TESTING_SETUP_VALUE(P, translation_tolerance_m, kOverFrames ? 0.01 : 1e-6);
  }
  static double rotation_tolerance_deg() { return IFS_TESTING_SETUP_VALUE(P, rotation_tolerance_deg, kOverFrames ? 0.5 : 1e-4); }
};
TYPED_TEST_SUITE_P(RigidEstimatorConformance);

TYPED_TEST_P(RigidEstimatorConformance, RecoversAnExactlyKnownMotion) {
  const auto e = TestFixture::make();
  for (const ifs::Pose& T : ifs::testing::motions_for<TypeParam>()) {
    const auto c = ifs::testing::estimator_case<TypeParam>(e, T);
    ASSERT_GE(c.correspondences.size(), 50u) << "the synthetic views share too few landmarks";
    const ifs::RigidResult r = ifs::testing::estimate_as_pipeline(e, c.correspondences, c.origin, c.candidate);
    const ifs::PoseDifference d = ifs::pose_difference(T, r.T_origin_candidate);
    const std::string what = "motion of " + std::to_string(T.translation().norm()) + " m, " +
                             std::to_string(ifs::rotation_angle_rad(T.linear()) * 57.29577951308232) + " deg";
    ASSERT_TRUE(r.valid) << what << ": invalid (" << (r.failure ? r.failure : "null failure") << ")";
    EXPECT_TRUE(r.failure && std::string(r.failure).empty()) << what << ": valid with failure '" << r.failure << "'";
    EXPECT_GT(r.inliers, 0) << what;
    EXPECT_LE(d.translation_m, TestFixture::translation_tolerance_m()) << what;
    EXPECT_LE(d.rotation_deg, TestFixture::rotation_tolerance_deg()) << what;
  }
}

TYPED_TEST_P(RigidEstimatorConformance, DegenerateInputIsInvalidWithAReason) {
  using F = typename TestFixture::Features;
  const auto e = TestFixture::make();
  const F none{};
  for (const auto& [name, c] : ifs::testing::degenerate_correspondences()) {
    ifs::RigidResult r;
    EXPECT_NO_THROW(r = ifs::testing::estimate_as_pipeline(e, c, none, none)) << name;
    EXPECT_FALSE(r.valid) << name << ": valid";
    EXPECT_TRUE(r.failure && *r.failure) << name << ": invalid without a failure string";
  }
}

TYPED_TEST_P(RigidEstimatorConformance, SameInputSameResult) {
  const auto e = TestFixture::make();
  const auto other = TestFixture::make();
  for (const ifs::Pose& T : ifs::testing::motions_for<TypeParam>()) {
    const auto c = ifs::testing::estimator_case<TypeParam>(e, T);
    const ifs::RigidResult a = ifs::testing::estimate_as_pipeline(e, c.correspondences, c.origin, c.candidate);
    const ifs::RigidResult b = ifs::testing::estimate_as_pipeline(e, c.correspondences, c.origin, c.candidate);
    const ifs::RigidResult o = ifs::testing::estimate_as_pipeline(other, c.correspondences, c.origin, c.candidate);
    for (const ifs::RigidResult* x : {&b, &o}) {
      EXPECT_EQ(x->valid, a.valid);
      EXPECT_EQ(x->inliers, a.inliers);
      EXPECT_EQ(x->inlier_indices, a.inlier_indices);
      EXPECT_EQ(x->T_origin_candidate.matrix(), a.T_origin_candidate.matrix());
      EXPECT_EQ(std::string(x->failure ? x->failure : ""), std::string(a.failure ? a.failure : ""));
    }
  }
}

REGISTER_TYPED_TEST_SUITE_P(RigidEstimatorConformance, RecoversAnExactlyKnownMotion, DegenerateInputIsInvalidWithAReason,
                            SameInputSameResult);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(RigidEstimatorConformance);
