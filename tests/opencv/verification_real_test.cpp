// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// IFS verification on real registrations: a registration corrupted by a known offset (what a
// match one texture period off produces) is caught by the witness frames' own registrations.
#include <cstddef>
#include <memory>
#include <optional>

#include <gtest/gtest.h>

#include <ifs/eval/alignment.hpp>
#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/pipeline/decorators.hpp>
#include <ifs/pipeline/feature_store.hpp>
#include <ifs/pipeline/pipeline.hpp>
#include <ifs/pipeline/selectors.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/opencv/folder_sources.hpp>

#include "test_data.hpp"

namespace ifs {
namespace {

// RANSAC/SVD, except that one origin -> candidate registration (by frame index) is moved by a
// known offset after the fact; every other registration, those between window frames
// included, is the real one.
struct CorruptingEstimator {
  RansacSvdEstimator inner;
  std::size_t origin = std::size_t(-1), candidate = std::size_t(-1);
  Eigen::Vector3d offset_m = Eigen::Vector3d(0.3, 0.0, 0.0);
  RigidResult estimate(const Correspondences& c) const { return inner.estimate(c); }
  RigidResult estimate(const Correspondences& c, const FrameFeatures& o, const FrameFeatures& k) const {
    RigidResult r = inner.estimate(c);
    if (o.frame_index == origin && k.frame_index == candidate) r.T_origin_candidate.translation() += offset_m;
    return r;
  }
};

using Visual = Pipeline<std::unique_ptr<FrameSource>, WindowFeatureStore<FeatureExtractor>, BruteForceMatcher,
                        IfsSelector, CorruptingEstimator>;

StepOutput run(CorruptingEstimator est, bool verify) {
  Visual p;
  p.source = std::make_unique<RangeSource>(open_7scenes(test::data("7scenes-seq").string()), RangeOptions{0, 299, 1});
  p.estimator = est;
  p.selector.verify.enabled = verify;
  p.settings.keep_keyframe_pixels = false;
  return p.run();
}

// The step into keyframe `to`, as estimated and as the ground truth has it.
double step_error_m(const StepOutput& o, const Trajectory& gt, std::size_t from, std::size_t to) {
  std::optional<Pose> a, b, ga, gb;
  for (const auto& k : o.keyframes) {
    const std::ptrdiff_t g = gt.nearest(k.frame.timestamp_s, 1e-3);
    if (g < 0) continue;
    if (k.frame.index == from) a = k.T_world_camera, ga = gt[std::size_t(g)].T_world_camera;
    if (k.frame.index == to) b = k.T_world_camera, gb = gt[std::size_t(g)].T_world_camera;
  }
  EXPECT_TRUE(a && b) << "keyframes " << from << ", " << to << " with ground truth";
  if (!a || !b) return 1e9;
  const Pose est = a->inverse() * *b, truth = ga->inverse() * *gb;
  return (truth.inverse() * est).translation().norm();
}

TEST(IfsVerificationReal, ARegistrationMovedByOneTexturePeriodIsCaught) {
  const Trajectory gt = *open_7scenes(test::data("7scenes-seq").string())->ground_truth();
  const StepOutput clean = run({}, true);
  // A window whose choice was confirmed by a witness: corrupt that very registration.
  const WindowRecord* target = nullptr;
  for (const auto& w : clean.windows)
    if (w.chosen_frame_index && !w.selection.checks.empty() && w.selection.checks.back().agreed &&
        w.frame_indices[w.selection.checks.back().candidate] == *w.chosen_frame_index) {
      target = &w;
      break;
    }
  ASSERT_NE(target, nullptr) << "no verified choice in the first 300 frames";
  const std::size_t origin = target->origin_frame_index, chosen = *target->chosen_frame_index;
  EXPECT_LT(step_error_m(clean, gt, origin, chosen), 0.05);

  CorruptingEstimator bad;
  bad.origin = origin;
  bad.candidate = chosen;
  // The paper's rule alone takes the corrupted registration: the step is 0.3 m off.
  const StepOutput plain = run(bad, false);
  EXPECT_GT(step_error_m(plain, gt, origin, chosen), 0.25);

  // Verified: the corrupted candidate is rejected and the frame after the origin is another,
  // correctly registered one.
  const StepOutput checked = run(bad, true);
  const WindowRecord* w = nullptr;
  for (const auto& r : checked.windows)
    if (r.origin_frame_index == origin) w = &r;
  ASSERT_NE(w, nullptr);
  ASSERT_FALSE(w->selection.checks.empty());
  EXPECT_EQ(w->frame_indices[w->selection.checks.front().candidate], chosen);
  EXPECT_FALSE(w->selection.checks.front().agreed);
  EXPECT_NEAR(w->selection.checks.front().translation_m, 0.3, 0.05);
  ASSERT_TRUE(w->chosen_frame_index);
  EXPECT_NE(*w->chosen_frame_index, chosen);
  EXPECT_LT(step_error_m(checked, gt, origin, *w->chosen_frame_index), 0.05);
  Trajectory t;
  for (const auto& k : checked.keyframes) t.push_back(k.frame.timestamp_s, k.T_world_camera);
  const AteResult ate = absolute_trajectory_error(gt, t);
  ASSERT_TRUE(ate.valid);
  RecordProperty("ate_verified_corrupted_m", std::to_string(ate.translation.rmse));
  EXPECT_LT(ate.translation.rmse, 0.06);
}

}  // namespace
}  // namespace ifs
