// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// custom_selector: every extension point of ifs::Pipeline in one file. The pipeline is a
// template over its policies; any type with the members a contract names plugs in, with no
// base class to derive from, no registration and no change to the library:
//
//   SharpestAwaySelector  a FrameSelector   (which frame of the window becomes the next keyframe)
//   RmseBoundEstimator    a RigidEstimator  (wraps RansacSvdEstimator, rejects loose fits)
//   MotionBoundMatcher    a Matcher         (wraps BruteForceMatcher, drops implausible matches)
//   CountingStore         a FeatureStore    (wraps WindowFeatureStore, records how many frames it held)
//
//   custom_selector DATASET_FOLDER [--first F] [--last L] [--out TRAJECTORY.tum]
//
// DATASET_FOLDER is any folder ifs::open_folder reads (7-Scenes, TUM, pose list); --first and
// --last pick frame positions (0-based, inclusive) through ifs::RangeSource. Prints a summary
// and, when the data set has ground truth, the ATE of the keyframe trajectory against it.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include <ifs/eval/alignment.hpp>
#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/pipeline/decorators.hpp>
#include <ifs/core/error.hpp>
#include <ifs/pipeline/feature_store.hpp>
#include <ifs/pipeline/pipeline.hpp>
#include <ifs/registration/ransac.hpp>
#include <ifs/pipeline/selectors.hpp>
#include <ifs/io/tum_io.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/opencv/folder_sources.hpp>

#include "custom_policies.hpp"

namespace {

[[noreturn]] void usage(const char* argv0, const std::string& why) {
  std::fprintf(stderr, "custom_selector: %s\nusage: %s DATASET_FOLDER [--first F] [--last L] [--out TRAJECTORY.tum]\n",
               why.c_str(), argv0);
  std::exit(2);
}

std::size_t parse_count(const char* argv0, const std::string& flag, const char* s) {
  char* end = nullptr;
  const long long v = std::strtoll(s, &end, 10);
  if (*s == '\0' || *end != '\0' || v < 0) usage(argv0, flag + " needs a non-negative whole number, got '" + s + "'");
  return std::size_t(v);
}

}  // namespace

int main(int argc, char** argv) {
  std::string folder, out;
  ifs::RangeOptions range;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--first" && has_value) range.first = parse_count(argv[0], a, argv[++i]);
    else if (a == "--last" && has_value) range.last = parse_count(argv[0], a, argv[++i]);
    else if (a == "--out" && has_value) out = argv[++i];
    else if (!a.empty() && a[0] != '-' && folder.empty()) folder = a;
    else usage(argv[0], "unexpected argument '" + a + "'");
  }
  if (folder.empty()) usage(argv[0], "no DATASET_FOLDER given");

  try {
    using MyPipeline = ifs::Pipeline<std::unique_ptr<ifs::FrameSource>, CountingStore, MotionBoundMatcher,
                                     SharpestAwaySelector, RmseBoundEstimator>;
    ifs::PipelineSettings settings;
    settings.window_size = 30;
    settings.keep_keyframe_pixels = false;
    MyPipeline p(std::make_unique<ifs::RangeSource>(ifs::open_folder(folder), range),
                 CountingStore{ifs::WindowFeatureStore<ifs::FeatureExtractor>(ifs::FeatureExtractor{}), 0},
                 MotionBoundMatcher{}, SharpestAwaySelector{}, RmseBoundEstimator{}, settings);

    ifs::Trajectory trajectory;
    std::size_t frames = 0;
    p.run([&](const ifs::StepOutput& step) {
      frames += step.frames.size();
      for (const auto& k : step.keyframes) trajectory.push_back(k.frame.timestamp_s, k.T_world_camera);
    });
    if (trajectory.empty()) throw ifs::InputError(folder, "no frame could start a trajectory");
    if (!out.empty()) ifs::write_tum(out, trajectory);

    std::printf("%s: %zu frames, %zu keyframes, %d segment(s), %zu registrations, at most %zu frames' features held\n",
                folder.c_str(), frames, trajectory.size(), p.segments(), p.times().registrations, p.store.peak);
    if (const ifs::Trajectory* gt = p.source->ground_truth(); gt && !gt->empty()) {
      const ifs::AteResult ate = ifs::absolute_trajectory_error(*gt, trajectory);
      if (ate.valid)
        std::printf("ATE RMSE %.4f m (max %.4f m) over %zu keyframes\n", ate.translation.rmse, ate.translation.max,
                    ate.translation.pairs);
      else
        std::printf("ATE: fewer than 3 keyframes match the ground truth in time\n");
    }
    return 0;
  } catch (const ifs::InputError& e) {
    std::fprintf(stderr, "custom_selector: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "custom_selector: %s\n", e.what());
    return 1;
  }
}
