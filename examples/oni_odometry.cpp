// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// oni_odometry: IFS visual odometry over an OpenNI (.oni) recording, with every policy of the
// pipeline named explicitly. Writes the keyframe trajectory in TUM format.
//
//   oni_odometry RECORDING.oni TRAJECTORY.tum [WINDOW]
//
// Exit status: 0 on success, 1 when the recording cannot be read or yields no trajectory,
// 2 for bad arguments.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/core/error.hpp>
#include <ifs/pipeline/feature_store.hpp>
#include <ifs/pipeline/pipeline.hpp>
#include <ifs/registration/ransac.hpp>
#include <ifs/pipeline/selectors.hpp>
#include <ifs/io/tum_io.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/openni2/oni.hpp>

// Source -> Store -> Matcher -> Selector -> Estimator, spelled out.
using OniPipeline = ifs::Pipeline<std::unique_ptr<ifs::FrameSource>,                 // frames from ifs::open_oni
                                  ifs::WindowFeatureStore<ifs::FeatureExtractor>,  // ORB, kept while in the window
                                  ifs::BruteForceMatcher,                          // exact Hamming + ratio test
                                  ifs::IfsSelector,                                // the Intelligent Frame Selector
                                  ifs::RansacSvdEstimator>;                        // RANSAC + SVD registration

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: %s RECORDING.oni TRAJECTORY.tum [WINDOW]\n", argv[0]);
    return 2;
  }
  const std::string input = argv[1], output = argv[2];
  ifs::PipelineSettings settings;
  settings.window_size = 30;
  settings.keep_keyframe_pixels = false;  // only the poses are needed here
  if (argc == 4) {
    char* end = nullptr;
    const long n = std::strtol(argv[3], &end, 10);
    if (*argv[3] == '\0' || *end != '\0' || n < 1 || n > 10000) {
      std::fprintf(stderr, "oni_odometry: WINDOW must be a whole number in 1..10000, got '%s'\n", argv[3]);
      return 2;
    }
    settings.window_size = std::size_t(n);
  }

  try {
    ifs::FeatureSettings features;  // ORB, 1000 keypoints with valid depth at most
    features.type = ifs::FeatureType::kOrb;
    features.max_features = 1000;
    OniPipeline p(ifs::open_oni(input), ifs::WindowFeatureStore<ifs::FeatureExtractor>(ifs::FeatureExtractor(features)),
                  ifs::BruteForceMatcher{}, ifs::IfsSelector{}, ifs::RansacSvdEstimator{}, settings);
    p.estimator.settings.inlier_threshold_m = 0.04;  // policies are public members: tune them directly

    ifs::Trajectory trajectory;
    std::size_t frames = 0;
    const auto start = std::chrono::steady_clock::now();
    p.run([&](const ifs::StepOutput& step) {
      frames += step.frames.size();  // each frame leaves the pipeline exactly once
      for (const ifs::KeyframeEvent& k : step.keyframes) trajectory.push_back(k.frame.timestamp_s, k.T_world_camera);
    });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (trajectory.empty()) throw ifs::InputError(input, "no frame could start a trajectory (too few features with depth)");

    ifs::write_tum(output, trajectory);
    std::printf("%s: %zu frames, %zu keyframes, %d segment(s), %zu registrations, %.1f fps; wrote %s\n",
                input.c_str(), frames, trajectory.size(), p.segments(), p.times().registrations,
                seconds > 0.0 ? double(frames) / seconds : 0.0, output.c_str());
    return 0;
  } catch (const ifs::InputError& e) {  // a missing, empty, truncated or unwritable file: names it
    std::fprintf(stderr, "oni_odometry: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "oni_odometry: %s\n", e.what());
    return 1;
  }
}
