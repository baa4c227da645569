// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Every `ifs run` configuration of examples/plans/table1-orb.json as a statically typed Pipeline<...>,
// from the library's public headers alone; each is run on the same frames as make_pipeline of the
// equivalent PipelineConfig, and the two trajectories must be identical.
//
//   table1_pipelines DATASET_FOLDER [--last N]
//
// Prints one line per configuration (keyframes, ATE when there is ground truth) and exits 1 when
// a static pipeline's trajectory differs from the run-time one (or on bad input, with a message).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <ifs/eval/alignment.hpp>
#include <ifs/odometry/odometry.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/opencv/klt.hpp>
#include <ifs/pipeline/feature_store.hpp>
#include <ifs/pipeline/pipeline.hpp>
#include <ifs/pipeline/selectors.hpp>
#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/registration/dense.hpp>
#include <ifs/registration/icp.hpp>
#include <ifs/registration/ransac.hpp>

namespace {

using namespace ifs;

// Feeds every frame of a fresh source to `pipeline`; returns the keyframe trajectory.
template <class P>
Trajectory run_static(P& pipeline, const std::string& input, const SourceConfig& sc) {
  std::unique_ptr<FrameSource> src = open_input(input, sc);
  Trajectory t;
  auto take = [&](const StepOutput& o) {
    for (const auto& k : o.keyframes) t.push_back(k.frame.timestamp_s, k.T_world_camera);
  };
  while (auto f = src->next()) take(pipeline.push(std::move(*f)));
  take(pipeline.finish());
  return t;
}

// The plan pins `--preset paper`: no guided matching, no dense fallback, OpenCV's ORB detector.
PipelineSettings settings() {
  PipelineSettings ps;
  ps.keep_keyframe_pixels = false;
  ps.guided.enabled = false;
  ps.dense_fallback = false;
  return ps;
}
FeatureExtractor paper_extractor() {
  FeatureSettings fs;
  fs.orb_detector = OrbDetector::kOpenCv;
  return FeatureExtractor(fs);
}

template <class Dense>
Dense dense() {
  Dense d;
  d.settings.cloud.max_points = CloudSettings{}.max_points;
  return d;
}

// The plan's rows. Descriptors: ORB, brute force (the defaults); KLT: chained through the window.
Trajectory klt(const std::string& in, const SourceConfig& sc) {
  Pipeline<PushOnly, WindowFeatureStore<WithFrame<FeatureExtractor>>, KltChainMatcher, ConsecutiveSelector> p(
      {}, WindowFeatureStore<WithFrame<FeatureExtractor>>({paper_extractor()}), KltChainMatcher{}, {}, {}, settings());
  return run_static(p, in, sc);
}
Trajectory descriptors(const std::string& in, const SourceConfig& sc) {
  Pipeline<PushOnly, WindowFeatureStore<FeatureExtractor>, BruteForceMatcher, ConsecutiveSelector> p(
      {}, WindowFeatureStore<FeatureExtractor>(paper_extractor()), BruteForceMatcher{}, {}, {}, settings());
  return run_static(p, in, sc);
}
template <class Dense, class Matcher>
Trajectory with_dense(const std::string& in, const SourceConfig& sc, DenseMode mode, bool keep_frame) {
  using Store = WindowFeatureStore<WithDenseCloud<FeatureExtractor, Dense>>;
  Pipeline<PushOnly, Store, Matcher, ConsecutiveSelector, DenseEstimator<Dense>> p(
      {}, Store({paper_extractor(), dense<Dense>(), keep_frame}), Matcher{}, {},
      DenseEstimator<Dense>(dense<Dense>(), RansacSvdEstimator{}, mode), settings());
  return run_static(p, in, sc);
}

struct Row {
  std::string name;
  std::vector<std::pair<std::string, std::string>> options;  // as the plan's args
  std::function<Trajectory(const std::string&, const SourceConfig&)> run;
};

PipelineConfig config_of(const Row& r, const SourceConfig& sc) {
  PipelineConfig c = apply_preset(PipelineConfig{}, "paper");
  c.selector = "consecutive";
  c.map = false;
  c.source = sc;
  for (const auto& [k, v] : r.options) {
    if (k == "correspondence") c.correspondence = v;
    if (k == "estimator") c.estimator = v;
    if (k == "dense") c.dense = v;
  }
  return c;
}

bool same(const Trajectory& a, const Trajectory& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].timestamp_s != b[i].timestamp_s || a[i].T_world_camera.matrix() != b[i].T_world_camera.matrix()) return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: table1_pipelines DATASET_FOLDER [--last N]\n");
    return 2;
  }
  const std::string input = argv[1];
  SourceConfig sc;
  sc.last = 59;
  for (int i = 2; i + 1 < argc; i += 2)
    if (std::string(argv[i]) == "--last") sc.last = std::size_t(std::strtoul(argv[i + 1], nullptr, 10));
  using ifs::DenseMode;
  const std::vector<Row> rows = {
      {"KLT", {{"correspondence", "klt"}}, klt},
      {"descriptors", {}, descriptors},
      {"GICP", {{"estimator", "gicp"}},
       [](auto& in, auto& s) { return with_dense<GeneralizedIcp, BruteForceMatcher>(in, s, DenseMode::kDenseOnly, false); }},
      {"ICP", {{"estimator", "icp"}},
       [](auto& in, auto& s) { return with_dense<IcpPointToPoint, BruteForceMatcher>(in, s, DenseMode::kDenseOnly, false); }},
      {"KLT + GICP", {{"correspondence", "klt"}, {"estimator", "hybrid"}, {"dense", "gicp"}},
       [](auto& in, auto& s) { return with_dense<GeneralizedIcp, KltChainMatcher>(in, s, DenseMode::kHybrid, true); }},
      {"KLT + ICP", {{"correspondence", "klt"}, {"estimator", "hybrid"}, {"dense", "icp"}},
       [](auto& in, auto& s) { return with_dense<IcpPointToPoint, KltChainMatcher>(in, s, DenseMode::kHybrid, true); }},
      {"descriptors + GICP", {{"estimator", "hybrid"}, {"dense", "gicp"}},
       [](auto& in, auto& s) { return with_dense<GeneralizedIcp, BruteForceMatcher>(in, s, DenseMode::kHybrid, false); }},
      {"descriptors + ICP", {{"estimator", "hybrid"}, {"dense", "icp"}},
       [](auto& in, auto& s) { return with_dense<IcpPointToPoint, BruteForceMatcher>(in, s, DenseMode::kHybrid, false); }},
  };
  int status = 0;
  try {
    for (const Row& r : rows) {
      const Trajectory typed = r.run(input, sc);
      const PipelineConfig c = config_of(r, sc);
      std::unique_ptr<FrameSource> src = open_input(input, c.source);
      const OdometryRun rt = run_odometry(*src, c);
      const bool ok = same(typed, rt.trajectory) && !typed.empty();
      std::string ate = "-";
      if (const Trajectory* gt = src->ground_truth(); gt && !gt->empty()) {
        const AteResult a = absolute_trajectory_error(*gt, typed, 0.02);
        if (a.valid) ate = std::to_string(a.translation.rmse) + " m";
      }
      std::printf("%-20s %3zu keyframes, ATE %s: %s\n", r.name.c_str(), typed.size(), ate.c_str(),
                  ok ? "identical to make_pipeline" : "DIFFERS from make_pipeline");
      if (!ok) status = 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "table1_pipelines: %s\n", e.what());
    return 1;
  }
  return status;
}
