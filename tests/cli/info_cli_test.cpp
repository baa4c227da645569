// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs info` on the real image-folder data sets.
#include <string>

#include <gtest/gtest.h>

#include "cli/cli_runner.hpp"
#include "test_data.hpp"

namespace ifs::test {
namespace {


TEST(InfoCli, SevenScenesFolder) {
  const CliResult r = run_ifs("info " + q(data("7scenes-seq")), 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "kind:         7scenes\n")) << r.out;
  EXPECT_TRUE(has(r.out, "frames:       1000\n")) << r.out;
  EXPECT_TRUE(has(r.out, "resolution:   640x480 color, 640x480 depth\n")) << r.out;
  EXPECT_TRUE(has(r.out, "fps:          30.00\n")) << r.out;
  EXPECT_TRUE(has(r.out, "duration:     33.300 s\n")) << r.out;  // 999 / 30
  EXPECT_TRUE(has(r.out, "ground truth: yes (1000 poses, path 7.42 m)\n")) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;  // no decoder noise
}

TEST(InfoCli, KinectFiveWideJson) {
  const CliResult r = run_ifs("info --json --intrinsics 518,519,325.5,253.5 " + q(data("kinect-5-wide")), 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "\"kind\": \"pose-list\"")) << r.out;
  EXPECT_TRUE(has(r.out, "\"frames\": 5")) << r.out;
  EXPECT_TRUE(has(r.out, "\"ground_truth\": true")) << r.out;
  EXPECT_TRUE(has(r.out, "\"ground_truth_poses\": 5")) << r.out;
}

TEST(InfoCli, IclNuimScale5000HasNoHoles) {
  const CliResult r =
      run_ifs("info --depth-scale 5000 --intrinsics 481.2,-480,319.5,239.5 " + q(data("icl-nuim-5")), 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "frames:       5\n")) << r.out;
  EXPECT_TRUE(has(r.out, "100.0% valid")) << r.out;
  EXPECT_TRUE(has(r.out, "ground truth: yes (5 poses")) << r.out;
}

TEST(InfoCli, RangeOfASevenScenesFolder) {
  const CliResult r = run_ifs("info --first 10 --last 19 --stride 2 " + q(data("7scenes-seq")), 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "frames:       5\n")) << r.out;
  EXPECT_TRUE(has(r.out, "duration:     0.267 s\n")) << r.out;  // frames 10..18: 8 / 30 s
}

}  // namespace
}  // namespace ifs::test
