// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs synth hallway`: a TUM folder with ground truth that `ifs info` reads as it is.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.hpp"
#include "test_data.hpp"

namespace ifs::test {
namespace {

namespace fs = std::filesystem;

TEST(SynthCli, ShortMediumHallwayIsATumFolderWithGroundTruth) {
  const fs::path dir = scratch("synth-medium1");
  const CliResult r = run_ifs("synth hallway --length 6 --trial medium1 --seed 5 --out " + q(dir), 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const long frames = std::lround(6.0 / 1.60 * 30.0);  // 113
  for (const char* f : {"rgb.txt", "depth.txt", "groundtruth.txt", "intrinsics.json", "hallway.json"})
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  EXPECT_TRUE(fs::is_regular_file(dir / "rgb" / "000000.png"));
  EXPECT_TRUE(fs::is_regular_file(dir / "depth" / "000112.png"));

  const nlohmann::json hj = nlohmann::json::parse(slurp(dir / "hallway.json"));
  EXPECT_EQ(hj["trial"], "medium1");
  EXPECT_DOUBLE_EQ(double(hj["speed_mps"]), 1.60);
  EXPECT_EQ(long(hj["frames"]), frames);
  EXPECT_EQ(int(hj["seed"]), 5);
  EXPECT_DOUBLE_EQ(double(hj["hallway"]["length_m"]), 6.0);
  EXPECT_LT(double(hj["hallway"]["featureless_start_m"]), double(hj["hallway"]["featureless_end_m"]));
  EXPECT_NEAR(double(hj["gait"]["stride_hz"]), 1.6 + 0.5 * 1.6, 1e-9);

  const CliResult info = run_ifs("info --json " + q(dir), 120);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["kind"], "tum");
  EXPECT_EQ(long(j["frames"]), frames);
  EXPECT_EQ(j["color_size"], nlohmann::json::array({640, 480}));
  EXPECT_NEAR(double(j["fps"]), 30.0, 0.01);
  EXPECT_TRUE(bool(j["ground_truth"]));
  EXPECT_EQ(long(j["ground_truth_poses"]), frames);
  EXPECT_NEAR(double(j["ground_truth_path_m"]), 6.0 * (frames - 1) / frames, 0.5);  // plus the gait's wiggle
  EXPECT_GE(double(j["depth_min_m"]), 0.5);
  EXPECT_LE(double(j["depth_max_m"]), 4.5);
  EXPECT_GT(double(j["depth_valid_fraction"]), 0.3);
  EXPECT_TRUE(info.err.empty()) << info.err;

  // intrinsics.json is what `ifs info` used (no --intrinsics): 57 x 43 degrees.
  const nlohmann::json kj = nlohmann::json::parse(slurp(dir / "intrinsics.json"));
  EXPECT_NEAR(double(kj["fx"]), 320.0 / std::tan(28.5 * M_PI / 180.0), 1e-6);
  EXPECT_EQ(int(kj["width"]), 640);
}

TEST(SynthCli, SameSeedSameBytes) {
  const fs::path a = scratch("synth-det-a"), b = scratch("synth-det-b");
  const std::string args = "synth hallway --length 1 --trial fast1 --seed 9 --quiet --out ";
  ASSERT_EQ(run_ifs(args + q(a), 60).exit_code, 0);
  ASSERT_EQ(run_ifs(args + q(b) + " --threads 1", 60).exit_code, 0);
  for (const char* f : {"rgb.txt", "depth.txt", "groundtruth.txt", "hallway.json", "rgb/000005.png", "depth/000012.png"})
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f;
}

TEST(SynthCli, BadArguments) {
  const fs::path d = scratch("synth-bad");
  EXPECT_NE(run_ifs("synth hallway --trial walk --out " + q(d), 30).exit_code, 0);
  EXPECT_NE(run_ifs("synth hallway --length -3 --out " + q(d), 30).exit_code, 0);
  EXPECT_NE(run_ifs("synth hallway --length 2", 30).exit_code, 0);  // --out is required
  const CliResult custom = run_ifs("synth hallway --speed 3 --length 0.5 --quiet --out " + q(d), 60);
  ASSERT_EQ(custom.exit_code, 0) << custom.err;
  EXPECT_TRUE(custom.out.empty());
  const nlohmann::json hj = nlohmann::json::parse(slurp(d / "hallway.json"));
  EXPECT_EQ(hj["trial"], "custom");
  EXPECT_EQ(long(hj["frames"]), 5);
}

// The plain stretch's walls are low in contrast: OpenCV's ORB at its FAST threshold (20 gray
// levels) finds a few dozen keypoints per frame there, at 7 about ten times more (measured, this
// trial, seed 3: median 58 against 772). The default grid detector, which retries FAST at 7 only
// in the cells where 20 finds nothing, needs no option for it.
TEST(SynthCli, PlainWallsNeedALowerFastThresholdOrTheGridDetector) {
  const fs::path data = scratch("synth-plain");
  ASSERT_EQ(run_ifs("synth hallway --trial medium1 --length 4 --featureless-start 0 --featureless-length 10 --seed 3 "
                    "--quiet --out " + q(data), 180).exit_code, 0);
  std::vector<int> median;
  const std::pair<const char*, int> runs[] = {{"opencv", 20}, {"opencv", 7}, {"grid", 20}};
  for (const auto& [detector, threshold] : runs) {
    const fs::path out = scratch(std::string("synth-plain-run-") + detector + std::to_string(threshold));
    const CliResult r = run_ifs("run " + q(data) + " --no-map --quiet --orb-detector " + detector +
                                " --orb-fast-min-threshold 7 --orb-fast-threshold " + std::to_string(threshold) +
                                " --out " + q(out), 180);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto params = nlohmann::json::parse(slurp(out / "run.json"))["parameters"];
    EXPECT_EQ(int(params["orb_fast_threshold"]), threshold);
    EXPECT_EQ(params["orb_detector"], detector);
    std::ifstream csv(out / "frames.csv");
    std::string line;
    std::getline(csv, line);
    ASSERT_EQ(line.rfind("index,timestamp,inliers,valid,selected,sharpness,features,", 0), 0u) << line;
    std::vector<int> features;
    while (std::getline(csv, line)) {
      std::stringstream row(line);
      std::string cell;
      for (int c = 0; c <= 6; ++c) std::getline(row, cell, ',');
      features.push_back(std::stoi(cell));
    }
    ASSERT_EQ(features.size(), 75u);
    std::nth_element(features.begin(), features.begin() + 37, features.end());
    median.push_back(features[37]);
  }
  EXPECT_LT(median[0], 150);
  EXPECT_GT(median[1], 5 * median[0]);
  EXPECT_GT(median[2], 5 * median[0]);  // the default detector at its default thresholds
}

}  // namespace
}  // namespace ifs::test
