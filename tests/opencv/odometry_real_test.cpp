// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// End-to-end IFS odometry on the real sequences, against their ground truth.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include <gtest/gtest.h>

#include <ifs/eval/alignment.hpp>
#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/pipeline/decorators.hpp>
#include <ifs/pipeline/feature_store.hpp>
#include <ifs/sim/gait_blur.hpp>
#include <ifs/pipeline/pipeline.hpp>
#include <ifs/pipeline/selectors.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/opencv/folder_sources.hpp>

#include "test_data.hpp"

namespace ifs {
namespace {

template <class Selector>
using VisualPipeline =
    Pipeline<std::unique_ptr<FrameSource>, WindowFeatureStore<FeatureExtractor>, BruteForceMatcher, Selector>;

struct Outcome {
  Trajectory trajectory;
  std::size_t frames = 0;
  std::size_t breaks = 0;
  std::size_t longest_segment_frames = 0;  // frames spanned by the longest segment
  double ate_rmse_m = 0.0;
};

std::unique_ptr<FrameSource> seven_scenes(std::size_t stride, bool gait_blur) {
  std::unique_ptr<FrameSource> src = open_7scenes(test::data("7scenes-seq").string());
  if (stride > 1) src = std::make_unique<RangeSource>(std::move(src), RangeOptions{0, std::size_t(-1), stride});
  if (gait_blur) src = std::make_unique<GaitBlurSource>(std::move(src), GaitBlurSettings{});
  return src;
}

// Runs a selector with the library's default policies, as `ifs run` does.
template <class Selector>
Outcome run(std::unique_ptr<FrameSource> src, Selector sel = {}) {
  const Trajectory gt = *src->ground_truth();
  VisualPipeline<Selector> p;
  p.source = std::move(src);
  p.selector = sel;
  p.settings.keep_keyframe_pixels = false;
  Outcome o;
  std::vector<std::pair<std::size_t, int>> keyframes;  // frame index, segment
  const StepOutput all = p.run();
  for (const auto& k : all.keyframes) {
    o.trajectory.push_back(k.frame.timestamp_s, k.T_world_camera);
    keyframes.emplace_back(k.frame.index, k.segment);
  }
  o.frames = all.frames.size();
  o.breaks = all.breaks.size();
  std::map<int, std::pair<std::size_t, std::size_t>> span;
  for (const auto& [idx, seg] : keyframes) {
    auto [it, fresh] = span.try_emplace(seg, idx, idx);
    if (!fresh) it->second.second = idx;
  }
  for (const auto& [seg, s] : span) {
    std::size_t n = 0;
    for (const auto& f : all.frames) n += f.frame_index >= s.first && f.frame_index <= s.second;
    o.longest_segment_frames = std::max(o.longest_segment_frames, n);
  }
  const AteResult ate = absolute_trajectory_error(gt, o.trajectory);
  EXPECT_TRUE(ate.valid);
  o.ate_rmse_m = ate.translation.rmse;
  return o;
}

TEST(OdometryReal, IfsOnAllOf7ScenesMeetsTheAccuracyTarget) {
  const Outcome o = run<IfsSelector>(seven_scenes(1, false));
  EXPECT_EQ(o.frames, 1000u);
  EXPECT_EQ(o.breaks, 0u);
  EXPECT_GT(o.trajectory.size(), 30u);   // IFS skips frames...
  EXPECT_LT(o.trajectory.size(), 300u);  // ...but not all of them
  RecordProperty("ate_rmse_m", std::to_string(o.ate_rmse_m));
  EXPECT_LE(o.ate_rmse_m, 0.06);
}

TEST(OdometryReal, IfsBeatsConsecutiveAtStride4WithGaitBlur) {
  const Outcome ifs = run<IfsSelector>(seven_scenes(4, true));
  const Outcome cons = run<ConsecutiveSelector>(seven_scenes(4, true));
  ASSERT_EQ(ifs.frames, 250u);
  RecordProperty("ifs_ate_rmse_m", std::to_string(ifs.ate_rmse_m));
  RecordProperty("consecutive_ate_rmse_m", std::to_string(cons.ate_rmse_m));
  // One segment over at least 95% of the frames...
  EXPECT_GE(double(ifs.longest_segment_frames), 0.95 * double(ifs.frames));
  // ...and an ATE at least 30% lower than registering every frame to the previous one.
  EXPECT_LE(ifs.ate_rmse_m, 0.7 * cons.ate_rmse_m) << "ifs " << ifs.ate_rmse_m << " consecutive " << cons.ate_rmse_m;
  // With OpenCV's ORB and no guided matching, consecutive broke 49 times here; with the grid
  // detector and guided matching (the defaults) it keeps track too, and IFS must not break more.
  EXPECT_GE(cons.breaks, ifs.breaks);
  EXPECT_EQ(ifs.breaks, 0u);
}

}  // namespace
}  // namespace ifs
