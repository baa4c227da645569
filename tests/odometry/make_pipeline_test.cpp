// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// make_pipeline, the registries and run_odometry on the real 7-Scenes frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <ifs/core/error.hpp>
#include <ifs/odometry/odometry.hpp>
#include <ifs/odometry/registry.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/pipeline/feature_store.hpp>
#include <ifs/pipeline/pipeline.hpp>
#include <ifs/pipeline/selectors.hpp>
#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/registration/dense.hpp>
#include <ifs/registration/icp.hpp>

#include "test_data.hpp"

namespace ifs {
namespace {

std::string error_of(const PipelineConfig& c) {
  try {
    make_pipeline(c);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(MakePipeline, BadNamesAreRejectedWithTheRegistryNames) {
  PipelineConfig c;
  c.selector = "best";
  EXPECT_EQ(error_of(c), "--selector 'best': expected ifs, consecutive, stride, manual or sharpness");
  c = {};
  c.estimator = "ndt";
  EXPECT_EQ(error_of(c), "--estimator 'ndt': expected auto, ransac, icp, plane-icp, gicp or hybrid");
  c = {};
  c.estimator = "hybrid";
  c.dense = "ndt";
  EXPECT_EQ(error_of(c), "--dense 'ndt': expected icp, plane-icp or gicp");
  c = {};
  c.matcher = "kd";
  EXPECT_EQ(error_of(c), "--matcher 'kd': expected bf or flann");
  c = {};
  c.window = 0;
  EXPECT_EQ(error_of(c), "--window must be at least 1");
  c = {};
  c.selector = "manual";
  EXPECT_EQ(error_of(c), "--selector manual needs --keyframes FILE (frame indices)");
  c = {};
  c.max_unobserved_dof = 6;
  EXPECT_EQ(error_of(c), "--max-unobserved-dof 6: expected 0 to 5");
  c.max_unobserved_dof = -1;
  EXPECT_EQ(error_of(c), "--max-unobserved-dof -1: expected 0 to 5");
  c.max_unobserved_dof = 5;
  EXPECT_EQ(error_of(c), "");
  c = {};
  c.dense_override_dof = -2;
  EXPECT_EQ(error_of(c), "--dense-override-dof -2: expected -1 to 6");
}

TEST(MakePipeline, RegistriesNameEveryBuiltIn) {
  EXPECT_EQ(registry_names(selector_registry()), "ifs, consecutive, stride, manual or sharpness");
  EXPECT_EQ(registry_names(estimator_registry()), "auto, ransac, icp, plane-icp, gicp or hybrid");
}

TEST(MakePipeline, TheManualListKeepsItsNoBacktrackingThroughTheRuntimeSeam) {
  const auto list = test::scratch("make_pipeline_manual") / "keyframes.txt";
  std::ofstream(list) << "0\n10\n";
  PipelineConfig c;
  c.selector = "manual";
  c.keyframes_file = list.string();
  EXPECT_FALSE(make_pipeline(c).selector.backtracks);
  c.selector = "ifs";
  EXPECT_TRUE(make_pipeline(c).selector.backtracks);
}

TEST(MakePipeline, ConfigJsonHasEveryOptionByName) {
  PipelineConfig c;
  c.source.last = 99;
  const auto j = nlohmann::json::parse(config_to_json(c));
  EXPECT_EQ(j.at("selector"), "ifs");
  EXPECT_EQ(j.at("window"), 30);
  EXPECT_EQ(j.at("last"), 99);
  EXPECT_TRUE(j.at("gait_blur").is_null());
  EXPECT_EQ(j.at("estimator"), "auto");
  EXPECT_EQ(j.at("verify"), true);
  EXPECT_EQ(j.at("guided"), true);
  EXPECT_EQ(j.at("dense_fallback"), true);
}

// The run-time composition is the typed one: the same keyframes and poses, bit for bit.
TEST(RunOdometry, DefaultsEqualTheTypedPipelineOnRealFrames) {
  PipelineConfig c;
  c.map = false;
  c.source.last = 89;
  const std::string input = test::data("7scenes-seq").string();
  auto src = open_input(input, c.source);
  std::size_t progress_calls = 0;
  OdometryCallbacks cb;
  cb.progress = [&](std::size_t done, std::optional<std::size_t> total) {
    ++progress_calls;
    EXPECT_EQ(done, progress_calls);
    ASSERT_TRUE(total.has_value());
    EXPECT_EQ(*total, 90u);
  };
  const OdometryRun run = run_odometry(*src, c, cb);
  EXPECT_EQ(run.frames_read, 90u);
  EXPECT_EQ(progress_calls, 90u);
  ASSERT_GE(run.trajectory.size(), 3u);

  // The default estimator, `auto`, typed: RANSAC for the selector, point-to-plane ICP (up to
  // max_unobserved_dof unobserved directions allowed) for weak keyframe steps and the dense
  // fallback. The typed store makes every cloud at extraction, make_pipeline's on first use:
  // the same clouds.
  IcpPointToPlane icp;
  icp.settings.max_degenerate_dof = c.max_unobserved_dof;
  icp.settings.min_constraint_eigenvalue = c.degenerate_eigenvalue;
  using Store = WindowFeatureStore<WithDenseCloud<FeatureExtractor, IcpPointToPlane>>;
  DenseEstimator<IcpPointToPlane> estimator(icp, RansacSvdEstimator(c.ransac_settings()), DenseMode::kFeaturesFirst);
  estimator.gate.refine_below_inliers = c.refine_below_inliers;
  Pipeline<PushOnly, Store, BruteForceMatcher, IfsSelector, DenseEstimator<IcpPointToPlane>> typed(
      {}, Store({FeatureExtractor{}, icp, false}), {}, {}, estimator, c.pipeline_settings());
  auto src2 = open_input(input, c.source);
  Trajectory t;
  auto take = [&](const StepOutput& o) {
    for (const auto& k : o.keyframes) t.push_back(k.frame.timestamp_s, k.T_world_camera);
  };
  while (auto f = src2->next()) take(typed.push(std::move(*f)));
  take(typed.finish());
  // The front-end's poses (the back-end's optimised ones are run.trajectory).
  ASSERT_TRUE(run.backend);
  const Trajectory& odometry = run.backend->odometry;
  ASSERT_EQ(t.size(), odometry.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(t[i].timestamp_s, odometry[i].timestamp_s);
    EXPECT_TRUE(t[i].T_world_camera.matrix() == odometry[i].T_world_camera.matrix()) << "keyframe " << i;
  }
  EXPECT_EQ(typed.times().registrations, run.stages.registrations);
}

// `--estimator hybrid` refines only the registrations it keeps (DenseEstimator::defer_refinement):
// the same keyframes and poses, bit for bit, as a typed hybrid that refines every registration
// of every window, on real frames, with fewer refinements made.
TEST(RunOdometry, TheDeferredHybridEqualsTheOneThatRefinesEveryRegistration) {
  PipelineConfig c;
  c.map = false;
  c.estimator = "hybrid";
  c.backend.loops = c.backend.rejoin = c.backend.optimize = false;  // the front-end alone
  c.backend.local_edges = 0;
  c.source.last = 89;
  const std::string input = test::data("7scenes-seq").string();
  auto src = open_input(input, c.source);
  const OdometryRun run = run_odometry(*src, c);
  ASSERT_GE(run.trajectory.size(), 3u);

  GeneralizedIcp gicp;
  gicp.settings.cloud.max_points = c.dense_points;
  using Store = WindowFeatureStore<WithDenseCloud<FeatureExtractor, GeneralizedIcp>>;
  DenseEstimator<GeneralizedIcp> every(gicp, RansacSvdEstimator(c.ransac_settings()), DenseMode::kHybrid);
  ASSERT_FALSE(every.defer_refinement);
  Pipeline<PushOnly, Store, BruteForceMatcher, IfsSelector, DenseEstimator<GeneralizedIcp>> typed(
      {}, Store({FeatureExtractor{}, gicp, false}), {}, {}, every, c.pipeline_settings());
  auto src2 = open_input(input, c.source);
  Trajectory t;
  std::vector<std::string> paths;
  auto take = [&](const StepOutput& o) {
    for (const auto& k : o.keyframes) {
      t.push_back(k.frame.timestamp_s, k.T_world_camera);
      if (!k.segment_start) paths.push_back(k.registration.method);
    }
  };
  while (auto f = src2->next()) take(typed.push(std::move(*f)));
  take(typed.finish());
  ASSERT_EQ(t.size(), run.trajectory.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(t[i].timestamp_s, run.trajectory[i].timestamp_s);
    EXPECT_TRUE(t[i].T_world_camera.matrix() == run.trajectory[i].T_world_camera.matrix()) << "keyframe " << i;
  }
  EXPECT_NE(std::find(paths.begin(), paths.end(), "ransac+icp"), paths.end()) << "no keyframe step was refined";
  EXPECT_EQ(typed.times().registrations, run.stages.registrations);
}

TEST(OpenInput, AMissingInputNamesIt) {
  try {
    open_input("/no/such/folder", {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "/no/such/folder");
  }
}

}  // namespace
}  // namespace ifs
