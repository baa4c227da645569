// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <nlohmann/json.hpp>

#include <ifs/io/redwood_log.hpp>
#include <ifs/io/tum_io.hpp>

#include "cli/cli_json.hpp"
#include "cli/cli_runner.hpp"

namespace {

using ifs::test::data;
using ifs::test::json_of;
using ifs::test::q;
using ifs::test::run_ifs;
using ifs::test::scratch;

const std::string kGt = q(data("tum-trajectories/freiburg1_xyz-groundtruth.txt"));
const std::string kEst = q(data("tum-trajectories/freiburg1_xyz-rgbdslam.txt"));

void write(const std::filesystem::path& p, const std::string& s) { std::ofstream(p) << s; }

TEST(EvalCli, HelpListsSubcommandsAndOptions) {
  const auto r = run_ifs("eval --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"ape", "rpe", "waypoints"}) EXPECT_NE(r.out.find(s), std::string::npos) << s;
  const auto a = run_ifs("eval ape --help");
  EXPECT_EQ(a.exit_code, 0);
  for (const char* s : {"--assoc", "--max-diff", "--offset", "--scale", "--no-align", "--align-origin", "--json",
                        "--save-aligned", "--plot", "--fps"})
    EXPECT_NE(a.out.find(s), std::string::npos) << s;
  const auto p = run_ifs("eval rpe --help");
  EXPECT_NE(p.out.find("--delta"), std::string::npos);
  EXPECT_NE(p.out.find("--unit"), std::string::npos);
}

TEST(EvalCli, ApeFr1XyzMatchesTumEvaluateAte) {
  // TUM evaluate_ate.py's figure for this pair, recomputed (numpy, outside the repo): 0.013473 m.
  const auto text = run_ifs("eval ape " + kGt + " " + kEst);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("rmse   0.013473"), std::string::npos) << text.out;
  const auto j = json_of(run_ifs("eval ape " + kGt + " " + kEst + " --json"));
  EXPECT_NEAR(j["rmse"].get<double>(), 0.013473, 0.5e-6);
  EXPECT_EQ(j["pairs"].get<int>(), 786);
  for (const char* k : {"mean", "median", "std", "min", "max", "sse"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["sse"].get<double>(), 786 * std::pow(j["rmse"].get<double>(), 2), 1e-9);
  EXPECT_GT(j["rotation_deg"]["rmse"].get<double>(), 0.0);
  // evo's nearest association (max_diff 0.01): 0.013470 m on 785 pairs (numpy reference).
  const auto n = json_of(run_ifs("eval ape " + kGt + " " + kEst + " --assoc nearest --json"));
  EXPECT_NEAR(n["rmse"].get<double>(), 0.013470, 0.5e-6);
  EXPECT_EQ(n["pairs"].get<int>(), 785);
}

TEST(EvalCli, AlignmentModesAndMaxDiff) {
  const auto se3 = json_of(run_ifs("eval ape " + kGt + " " + kEst + " --json"));
  const auto none = json_of(run_ifs("eval ape " + kGt + " " + kEst + " --no-align --json"));
  const auto sim3 = json_of(run_ifs("eval ape " + kGt + " " + kEst + " --scale --json"));
  const auto origin = json_of(run_ifs("eval ape " + kGt + " " + kEst + " --align-origin --json"));
  EXPECT_GT(none["rmse"].get<double>(), se3["rmse"].get<double>());
  EXPECT_GT(origin["rmse"].get<double>(), se3["rmse"].get<double>());
  EXPECT_LE(sim3["rmse"].get<double>(), se3["rmse"].get<double>());
  EXPECT_NE(sim3["alignment"]["scale"].get<double>(), 1.0);
  const auto tight = json_of(run_ifs("eval ape " + kGt + " " + kEst + " --max-diff 0.002 --json"));
  EXPECT_LT(tight["pairs"].get<int>(), 786);
  EXPECT_EQ(run_ifs("eval ape " + kGt + " " + kEst + " --scale --no-align").exit_code, 2);
}

TEST(EvalCli, RpeDriftPerSecond) {
  const auto j = json_of(run_ifs("eval rpe " + kGt + " " + kEst + " --delta 1 --unit s --json"));
  // TUM evaluate_rpe --fixed_delta --delta 1 --delta_unit s, recomputed with numpy outside the
  // repo: 753 pairs, 0.021554 m/s.
  EXPECT_EQ(j["pairs"].get<int>(), 753);
  EXPECT_NEAR(j["rmse"].get<double>(), 0.021554, 0.5e-6);
  EXPECT_TRUE(j["rotation_deg"].contains("median"));
  const auto f = json_of(run_ifs("eval rpe " + kGt + " " + kEst + " --json"));
  EXPECT_EQ(f["pairs"].get<int>(), 785);  // delta 1 frame over 786 associated poses
  EXPECT_LT(f["rmse"].get<double>(), j["rmse"].get<double>());
  EXPECT_EQ(run_ifs("eval rpe " + kGt + " " + kEst + " --unit m --delta 0.1").exit_code, 0);
  EXPECT_EQ(run_ifs("eval rpe " + kGt + " " + kEst + " --unit deg --delta 2").exit_code, 0);
  EXPECT_EQ(run_ifs("eval rpe " + kGt + " " + kEst + " --unit parsec").exit_code, 2);
}

TEST(EvalCli, SevenScenesFolderAndRedwoodLogAsGroundTruth) {
  const auto dir = scratch("eval_7scenes");
  // The 7-Scenes poses as a TUM estimate at index / 30: APE 0 against the folder itself.
  const auto folder = data("7scenes-seq");
  ifs::Trajectory t;
  for (int k = 0; k < 1000; k += 10) {
    char name[64];
    std::snprintf(name, sizeof name, "frame-%06d.pose.txt", k);
    t.push_back(k / 30.0, ifs::read_pose_matrix((folder / name).string()));
  }
  ifs::write_tum((dir / "est.txt").string(), t);
  const auto j = json_of(run_ifs("eval ape " + q(folder) + " " + q(dir / "est.txt") + " --json"));
  EXPECT_EQ(j["pairs"].get<int>(), 100);
  EXPECT_LT(j["rmse"].get<double>(), 1e-6);
  // With --fps 15 the folder's stamps double: only every other estimate pose (k/30 = m/15) pairs.
  const auto h = json_of(run_ifs("eval ape " + q(folder) + " " + q(dir / "est.txt") + " --fps 15 --json"));
  EXPECT_EQ(h["pairs"].get<int>(), 100);
  EXPECT_GT(h["rmse"].get<double>(), 0.01);

  const auto log = data("open3d-testdata/RGBD/trajectory.log");
  ifs::write_tum((dir / "log.txt").string(), ifs::read_redwood_log(log.string()));
  const auto l = json_of(run_ifs("eval ape " + q(log) + " " + q(dir / "log.txt") + " --json"));
  EXPECT_EQ(l["pairs"].get<int>(), 5);
  EXPECT_LT(l["rmse"].get<double>(), 1e-6);
}

TEST(EvalCli, SaveAlignedAndPlot) {
  const auto dir = scratch("eval_outputs");
  const auto r = run_ifs("eval ape " + kGt + " " + kEst + " --save-aligned " + q(dir / "aligned.txt") + " --plot " +
                         q(dir / "ape.svg"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The saved estimate is aligned: against GT without alignment it gives the aligned figure.
  const auto j = json_of(run_ifs("eval ape " + kGt + " " + q(dir / "aligned.txt") + " --no-align --json"));
  EXPECT_NEAR(j["rmse"].get<double>(), 0.013473, 2e-6);
  const std::string svg = ifs::test::slurp(dir / "ape.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  std::size_t polylines = 0;
  for (auto p = svg.find("<polyline"); p != std::string::npos; p = svg.find("<polyline", p + 1)) ++polylines;
  EXPECT_EQ(polylines, 3u);  // ground truth, estimate, error strip

  // The same figure as a PNG: 600 x 760, the ground truth in black, the estimate in red, the
  // error strip in blue, on white.
  const auto png = run_ifs("eval ape " + kGt + " " + kEst + " --plot " + q(dir / "ape.png"));
  ASSERT_EQ(png.exit_code, 0) << png.err;
  const cv::Mat img = cv::imread((dir / "ape.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 600);
  EXPECT_EQ(img.rows, 760);
  int white = 0, black = 0, red = 0, blue = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      white += p[0] == 255 && p[1] == 255 && p[2] == 255;
      black += p[0] < 40 && p[1] < 40 && p[2] < 40;
      red += p[2] > 180 && p[1] < 60 && p[0] < 60;
      blue += p[0] > 180 && p[1] < 60 && p[2] < 60;
    }
  EXPECT_GT(white, img.rows * img.cols * 8 / 10);
  EXPECT_GT(black, 500);
  EXPECT_GT(red, 500);
  EXPECT_GT(blue, 200);
  const auto bad = run_ifs("eval ape " + kGt + " " + kEst + " --plot " + q(dir / "ape.gif"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("expected a .svg or .png file name"), std::string::npos) << bad.err;
}

TEST(EvalCli, Waypoints) {
  const auto dir = scratch("eval_waypoints");
  // Estimate: frames 0..99 at 30 Hz along x; waypoints the same positions moved 1 m in y.
  ifs::Trajectory est;
  for (int k = 0; k < 100; ++k) {
    ifs::Pose T = ifs::Pose::Identity();
    T.translation() = Eigen::Vector3d(0.01 * k, 0.002 * k * k * 0.01, 0.0);
    est.push_back(k / 30.0, T);
  }
  ifs::write_tum((dir / "est.txt").string(), est);
  write(dir / "wp.txt",
        "# frame x y z\n0 0 1 0\n30 0.3 1.018 0\n60 0.6 1.072 0.05\n99 0.99 1.19602 0\n500 9 9 9\n");
  const auto j = json_of(run_ifs("eval waypoints " + q(dir / "wp.txt") + " " + q(dir / "est.txt") + " --json"));
  EXPECT_EQ(j["pairs"].get<int>(), 4);
  EXPECT_EQ(j["unmatched"].get<int>(), 1);
  EXPECT_GT(j["max"].get<double>(), 0.01);
  EXPECT_LT(j["max"].get<double>(), 0.05);
  const auto none =
      json_of(run_ifs("eval waypoints " + q(dir / "wp.txt") + " " + q(dir / "est.txt") + " --no-align --json"));
  EXPECT_NEAR(none["min"].get<double>(), 1.0, 1e-5);
  write(dir / "bad.txt", "0 0 0 0\n10 1 2\n");
  const auto b = run_ifs("eval waypoints " + q(dir / "bad.txt") + " " + q(dir / "est.txt"));
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("bad.txt:2:"), std::string::npos) << b.err;
}

TEST(EvalCli, BadInputExitsTwoNamingTheFile) {
  const auto dir = scratch("eval_bad");
  const auto missing = run_ifs("eval ape " + q(dir / "nope.txt") + " " + kEst);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.txt"), std::string::npos) << missing.err;

  write(dir / "malformed.txt", "# t x y z qx qy qz qw\n1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 1\n");
  const auto bad = run_ifs("eval ape " + kGt + " " + q(dir / "malformed.txt"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("malformed.txt:3:"), std::string::npos) << bad.err;

  write(dir / "far.txt", "1.0 0 0 0 0 0 0 1\n2.0 1 0 0 0 0 0 1\n3.0 0 1 0 0 0 0 1\n");
  const auto far = run_ifs("eval ape " + kGt + " " + q(dir / "far.txt"));
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_NE(far.err.find("far.txt"), std::string::npos);
  EXPECT_NE(far.err.find("no pose associates"), std::string::npos) << far.err;

  // Two poses within the GT's time span: associated, but too few for an alignment.
  write(dir / "two.txt", "1305031102.175304 0 0 0 0 0 0 1\n1305031102.211214 1 0 0 0 0 0 1\n");
  const auto two = run_ifs("eval ape " + kGt + " " + q(dir / "two.txt"));
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_NE(two.err.find("two.txt"), std::string::npos);
  EXPECT_NE(two.err.find("at least 3"), std::string::npos) << two.err;
  EXPECT_EQ(run_ifs("eval ape " + kGt + " " + q(dir / "two.txt") + " --no-align").exit_code, 0);

  write(dir / "bad.log", "0 0 1\n1 0 0 0\n0 1 0 0\n");
  const auto log = run_ifs("eval ape " + q(dir / "bad.log") + " " + kEst);
  EXPECT_EQ(log.exit_code, 2);
  EXPECT_NE(log.err.find("bad.log"), std::string::npos) << log.err;

  const auto empty_dir = scratch("eval_bad_empty_folder");
  const auto folder = run_ifs("eval ape " + q(empty_dir) + " " + kEst);
  EXPECT_EQ(folder.exit_code, 2);
  EXPECT_NE(folder.err.find("pose files"), std::string::npos) << folder.err;
}

}  // namespace
