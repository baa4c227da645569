// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs synth hallway`: a TUM folder with ground truth that `ifs info` reads as it is.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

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

}  // namespace
}  // namespace ifs::test
