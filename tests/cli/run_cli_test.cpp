// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs run`: its outputs on real data, and what it says about input it cannot track.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <ifs/io/tum_io.hpp>

#include "cli/cli_runner.hpp"
#include "opencv/folder_fixtures.hpp"

namespace ifs::test {
namespace {

namespace fs = std::filesystem;

std::size_t count_lines(const fs::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) n += !line.empty();
  return n;
}

TEST(RunCli, WritesEveryOutputOnARealRange) {
  const fs::path out = scratch("run-outputs");
  const CliResult r = run_ifs("run " + q(data("7scenes-seq")) + " --last 59 --out " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("frames 60"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ATE RMSE"), std::string::npos) << r.out;

  const Trajectory t = read_tum((out / "trajectory.tum").string());
  EXPECT_GE(t.size(), 3u);
  EXPECT_LT(t.size(), 60u);
  EXPECT_EQ(count_lines(out / "keyframes.txt"), t.size() + 1);  // + header
  EXPECT_EQ(count_lines(out / "frames.csv"), 61u);
  EXPECT_GE(count_lines(out / "windows.csv"), t.size());

  std::ifstream js(out / "run.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j["counts"]["frames"], 60);
  EXPECT_EQ(j["counts"]["keyframes"], t.size());
  EXPECT_EQ(j["parameters"]["selector"], "ifs");
  EXPECT_EQ(j["parameters"]["window"], 30);
  EXPECT_TRUE(j["ate"]["rmse_m"].is_number());
  EXPECT_LT(double(j["ate"]["rmse_m"]), 0.05);
  for (const char* k : {"decode_s", "features_s", "matching_s", "ransac_s", "selection_s", "total_s"})
    EXPECT_TRUE(j["times"][k].is_number()) << k;

  // The default model: the TSDF mesh.
  std::ifstream ply(out / "mesh.ply", std::ios::binary);
  std::string magic;
  std::getline(ply, magic);
  EXPECT_EQ(magic, "ply");
  EXPECT_GT(j["model"]["vertices"], 1000);
  EXPECT_GT(j["model"]["triangles"], 1000);
  EXPECT_FALSE(fs::exists(out / "map.ply"));
  // The back-end's files.
  for (const char* f : {"odometry.tum", "loops.csv", "graph.g2o"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_TRUE(j["backend"]["optimizer"].is_boolean());
}

TEST(RunCli, TheModelIsSelectableAndTheBackEndCanBeTurnedOff) {
  const fs::path cloud = scratch("run-model-cloud"), none = scratch("run-model-none");
  ASSERT_EQ(run_ifs("run " + q(data("7scenes-seq")) + " --last 29 --quiet --model cloud --out " + q(cloud)).exit_code, 0);
  EXPECT_TRUE(fs::exists(cloud / "map.ply"));
  EXPECT_FALSE(fs::exists(cloud / "mesh.ply"));
  ASSERT_EQ(run_ifs("run " + q(data("7scenes-seq")) + " --last 29 --quiet --model none --no-backend --out " + q(none)).exit_code,
            0);
  for (const char* f : {"map.ply", "mesh.ply", "odometry.tum", "loops.csv", "graph.g2o"})
    EXPECT_FALSE(fs::exists(none / f)) << f;
  std::ifstream js(none / "run.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_FALSE(j.contains("backend"));
  EXPECT_FALSE(j.contains("model"));
  EXPECT_EQ(j["parameters"]["model"], "none");
}

TEST(RunCli, ThePaperPresetHasNoBackEndUnlessLoopsAreAskedFor) {
  const fs::path paper = scratch("run-paper"), loops = scratch("run-paper-loops");
  const std::string args = " --last 29 --quiet --model none --preset paper";
  ASSERT_EQ(run_ifs("run " + q(data("7scenes-seq")) + args + " --out " + q(paper)).exit_code, 0);
  ASSERT_EQ(run_ifs("run " + q(data("7scenes-seq")) + args + " --loops --loop-every 40 --out " + q(loops)).exit_code, 0);
  EXPECT_FALSE(fs::exists(paper / "loops.csv"));
  EXPECT_TRUE(fs::exists(loops / "loops.csv"));
  EXPECT_TRUE(fs::exists(loops / "graph.g2o"));
  std::ifstream js(loops / "run.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  ASSERT_TRUE(j.contains("backend"));
  EXPECT_EQ(j["parameters"]["backend_loops"], true) << j["parameters"].dump();
  EXPECT_EQ(j["parameters"]["backend_optimize"], true);
  EXPECT_EQ(j["parameters"]["backend_local_edges"], 0);  // the preset's, kept
  EXPECT_EQ(j["parameters"]["loop_every"], 40);
}

TEST(RunCli, SameInputSameOutput) {
  const fs::path a = scratch("run-det-a"), b = scratch("run-det-b");
  const std::string args = " --last 39 --no-map --quiet --selector ifs";
  ASSERT_EQ(run_ifs("run " + q(data("7scenes-seq")) + args + " --out " + q(a)).exit_code, 0);
  ASSERT_EQ(run_ifs("run " + q(data("7scenes-seq")) + args + " --out " + q(b)).exit_code, 0);
  EXPECT_EQ(slurp(a / "trajectory.tum"), slurp(b / "trajectory.tum"));
  EXPECT_EQ(slurp(a / "windows.csv"), slurp(b / "windows.csv"));
}

// Runs the first 300 frames of 7-Scenes (they hold the first loops, near frames 240-280) with
// `args` on one thread and on two; expects an accepted loop and the same outputs. Returns the
// one-thread run's folder.
fs::path expect_the_same_output_on_one_and_two_threads(const std::string& name, const std::string& args) {
  const fs::path a = scratch(name + "-threads-1"), b = scratch(name + "-threads-2");
  const std::string common = " --last 299 --model none --quiet " + args;
  EXPECT_EQ(run_ifs("run " + q(data("7scenes-seq")) + common + " --threads 1 --out " + q(a)).exit_code, 0);
  EXPECT_EQ(run_ifs("run " + q(data("7scenes-seq")) + common + " --threads 2 --out " + q(b)).exit_code, 0);
  const std::string loops = slurp(a / "loops.csv");
  EXPECT_NE(loops.find(",1,0,"), std::string::npos) << "no accepted loop: the back-end had nothing to do\n" << loops;
  EXPECT_EQ(loops, slurp(b / "loops.csv"));
  EXPECT_EQ(slurp(a / "trajectory.tum"), slurp(b / "trajectory.tum"));
  EXPECT_EQ(slurp(a / "graph.g2o"), slurp(b / "graph.g2o"));
  EXPECT_EQ(slurp(a / "keyframes.txt"), slurp(b / "keyframes.txt"));
  EXPECT_EQ(slurp(a / "frames.tum"), slurp(b / "frames.tum"));  // a pose for every frame
  EXPECT_EQ(slurp(a / "frames.csv"), slurp(b / "frames.csv"));
  return a;
}

TEST(RunCli, TheBackEndOnItsOwnThreadGivesTheSameOutput) {
  const fs::path a = expect_the_same_output_on_one_and_two_threads("run", "");
  EXPECT_NE(run_ifs("run " + q(data("7scenes-seq")) + " --last 9 --threads -1 --out " + q(a)).exit_code, 0);
}

TEST(RunCli, KltWithTheBackEndOnItsOwnThreadGivesTheSameOutputAndCountsTheKeptImages) {
  // KLT tracks between keyframes in their images: the back-end keeps each keyframe's frame, and
  // run.json's bytes per keyframe says so (640x480 RGB and 16-bit depth: 1,536,000 bytes).
  const fs::path a = expect_the_same_output_on_one_and_two_threads("run-klt", "--correspondence klt");
  const nlohmann::json run = nlohmann::json::parse(slurp(a / "run.json"));
  EXPECT_GT(run["backend"]["bytes_per_keyframe"].get<std::size_t>(), 1536000u);
}

// The concurrent pipeline on a rendered hallway trial (PNG colour and depth, gait roll and
// blur) gives the sequential pipeline's output byte for byte, as on 7-Scenes above: odometry
// alone and with the back-end.
TEST(RunCli, OneThreadAndTwoGiveTheSameOutputOnAHallwayTrial) {
  const fs::path trial = scratch("hallway-threads-trial");
  ASSERT_EQ(run_ifs("synth hallway --trial medium1 --length 6 --quiet --out " + q(trial), 120).exit_code, 0);
  for (const std::string mode : {"--no-backend", ""}) {
    const fs::path a = scratch("hallway-threads-1"), b = scratch("hallway-threads-2");
    const std::string common = " --model none --quiet " + mode;
    ASSERT_EQ(run_ifs("run " + q(trial) + common + " --threads 1 --out " + q(a), 120).exit_code, 0);
    ASSERT_EQ(run_ifs("run " + q(trial) + common + " --threads 2 --out " + q(b), 120).exit_code, 0);
    const std::string keyframes = slurp(a / "keyframes.txt");
    EXPECT_GT(std::count(keyframes.begin(), keyframes.end(), '\n'), 5) << mode;  // a trajectory to compare
    EXPECT_EQ(keyframes, slurp(b / "keyframes.txt")) << mode;
    EXPECT_EQ(slurp(a / "trajectory.tum"), slurp(b / "trajectory.tum")) << mode;
    EXPECT_EQ(slurp(a / "windows.csv"), slurp(b / "windows.csv")) << mode;
    EXPECT_EQ(slurp(a / "frames.csv"), slurp(b / "frames.csv")) << mode;
  }
}

// windows.csv rows as columns (the histogram and checks columns hold no commas).
std::vector<std::vector<std::string>> csv_rows(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cols.push_back(c);
    if (!line.empty() && line.back() == ',') cols.emplace_back();
    rows.push_back(cols);
  }
  return rows;
}

TEST(RunCli, VerificationChecksAreRecordedAndCanBeSwitchedOff) {
  const std::string in = q(data("7scenes-seq")) + " --last 119 --no-map --quiet";
  const fs::path on = scratch("run-verify-on"), strict = scratch("run-verify-strict"), off = scratch("run-verify-off");
  ASSERT_EQ(run_ifs("run " + in + " --out " + q(on)).exit_code, 0);
  ASSERT_EQ(run_ifs("run " + in + " --verify-translation 0 --out " + q(strict)).exit_code, 0);
  ASSERT_EQ(run_ifs("run " + in + " --no-verify --out " + q(off)).exit_code, 0);
  auto params = [](const fs::path& d) {
    std::ifstream js(d / "run.json");
    return nlohmann::json::parse(js);
  };
  EXPECT_EQ(params(on)["parameters"]["verify"], true);
  EXPECT_EQ(params(off)["parameters"]["verify"], false);
  EXPECT_EQ(params(strict)["parameters"]["verify_translation_m"], 0.0);
  // Checks cost registrations; without verification there are none.
  const int reg_on = params(on)["counts"]["registrations"], reg_off = params(off)["counts"]["registrations"];
  EXPECT_GT(reg_on, reg_off);
  std::size_t checks_on = 0, agreed_on = 0;
  for (const auto& r : csv_rows(on / "windows.csv")) {
    ASSERT_EQ(r.size(), 8u);
    if (r[6].empty()) continue;
    ++checks_on;
    agreed_on += r[6].find("agreed") != std::string::npos;
  }
  EXPECT_GT(checks_on, 3u);
  EXPECT_GT(agreed_on, 0u);  // real registrations on 7-Scenes agree through their witnesses
  for (const auto& r : csv_rows(off / "windows.csv")) EXPECT_TRUE(r[6].empty()) << r[0];
  // A zero tolerance confirms nothing: every window checked falls back to its best-supported
  // frame, the one with most inliers in its histogram.
  std::size_t strict_checked = 0;
  for (const auto& r : csv_rows(strict / "windows.csv")) {
    if (r[6].empty()) continue;
    ++strict_checked;
    EXPECT_EQ(r[6].find("agreed"), std::string::npos) << r[6];
    int best = -1;
    std::string best_frame;
    std::stringstream hs(r[5]);
    for (std::string x; std::getline(hs, x, ';');) {
      const int n = std::stoi(x.substr(x.find(':') + 1));
      if (n > best) best = n, best_frame = x.substr(0, x.find(':'));
    }
    EXPECT_EQ(r[2], best_frame) << "origin " << r[0];
  }
  EXPECT_GT(strict_checked, 3u);
}

TEST(RunCli, FullMatrixRegistersEveryFrameToItsPredecessorsInTheWindow) {
  const fs::path out = scratch("run-full-matrix");
  const CliResult r = run_ifs("run " + q(data("7scenes-seq")) + " --last 19 --window 5 --no-map --full-matrix --out " +
                              q(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Frames 0..19, each registered to the (up to) 5 before it: 0+1+2+3+4 + 15*5 = 85 pairs.
  EXPECT_EQ(count_lines(out / "matrix.csv"), 86u);
  // Without the flag there is no matrix: only the pairs the selector needs are registered.
  const fs::path plain = scratch("run-no-matrix");
  ASSERT_EQ(run_ifs("run " + q(data("7scenes-seq")) + " --last 19 --window 5 --no-map --out " + q(plain)).exit_code, 0);
  EXPECT_FALSE(fs::exists(plain / "matrix.csv"));
}

// The same command on every kind of input: an ONI recording, a TUM folder, a pose-list folder.
TEST(RunCli, RunsOnOniTumAndPoseListInputs) {
  const fs::path oni = scratch("run-oni");
  CliResult r = run_ifs("run " + q(data("oni/kinect-v1-12frames.oni")) + " --out " + q(oni));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("frames 12,"), std::string::npos) << r.out;
  EXPECT_GE(read_tum((oni / "trajectory.tum").string()).size(), 2u);

  const fs::path tum = make_tum("run-tum-in");
  const fs::path tum_out = scratch("run-tum");
  r = run_ifs("run " + q(tum) + " --intrinsics fr2 --no-map --out " + q(tum_out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_tum((tum_out / "trajectory.tum").string()).size(), 2u);  // the pair registers

  const fs::path pl_out = scratch("run-pose-list");
  r = run_ifs("run " + q(data("kinect-5-wide")) + " --intrinsics 518,519,325.5,253.5 --no-map --out " + q(pl_out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream js(pl_out / "run.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j["kind"], "pose-list");
  EXPECT_EQ(j["counts"]["frames"], 5);
}

TEST(RunCli, DenseEstimatorsAndDepthFiltersAreSelectable) {
  for (const char* e : {"icp", "plane-icp", "gicp", "hybrid"}) {
    const fs::path out = scratch(std::string("run-est-") + e);
    const CliResult r = run_ifs("run " + q(data("7scenes-seq")) + " --last 39 --no-map --estimator " + e +
                                " --depth-filter median --out " + q(out));
    ASSERT_EQ(r.exit_code, 0) << e << ": " << r.err;
    EXPECT_GE(read_tum((out / "trajectory.tum").string()).size(), 2u) << e;
    const std::string kf = slurp(out / "keyframes.txt");
    // The path column (the reference frame follows it).
    EXPECT_NE(kf.find(std::string(e) == "hybrid" ? " ransac+icp " : " icp "), std::string::npos) << e << "\n" << kf;
  }
  // Shi-Tomasi + KLT correspondences, with RANSAC and with the hybrid.
  for (const char* e : {"ransac", "hybrid"}) {
    const fs::path out = scratch(std::string("run-klt-") + e);
    const CliResult r = run_ifs("run " + q(data("7scenes-seq")) + " --last 19 --no-map --correspondence klt --estimator " +
                                e + " --out " + q(out));
    ASSERT_EQ(r.exit_code, 0) << e << ": " << r.err;
    EXPECT_GE(read_tum((out / "trajectory.tum").string()).size(), 2u) << e;
  }
  const CliResult badc = run_ifs("run " + q(data("7scenes-seq")) + " --correspondence sift-flow --out " +
                                 q(scratch("run-klt-bad")));
  EXPECT_EQ(badc.exit_code, 2);
  EXPECT_NE(badc.err.find("--correspondence 'sift-flow'"), std::string::npos) << badc.err;
  const CliResult bad = run_ifs("run " + q(data("7scenes-seq")) + " --estimator ndt --out " + q(scratch("run-est-bad")));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--estimator 'ndt'"), std::string::npos) << bad.err;
  const CliResult badf = run_ifs("run " + q(data("7scenes-seq")) + " --depth-filter gauss --out " + q(scratch("run-f-bad")));
  EXPECT_EQ(badf.exit_code, 2);
}

TEST(RunCli, AWindowLargerThanTheSequenceStillRuns) {
  const fs::path out = scratch("run-big-window");
  const CliResult r = run_ifs("run " + q(data("7scenes-seq")) + " --last 9 --window 100 --no-map --out " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GE(read_tum((out / "trajectory.tum").string()).size(), 2u);
}

// A 7-Scenes folder of `n` frames whose color is uniform or whose depth is all invalid.
fs::path broken_folder(const std::string& name, bool uniform_color, bool no_depth, int n = 8) {
  const fs::path dir = scratch(name);
  fs::copy_file(data("7scenes-seq/camera-intrinsics.txt"), dir / "camera-intrinsics.txt");
  for (int i = 0; i < n; ++i) {
    char stem[32];
    std::snprintf(stem, sizeof stem, "frame-%06d", i);
    cv::Mat color = cv::imread((data("7scenes-seq") / (std::string(stem) + ".color.jpg")).string(), cv::IMREAD_COLOR);
    cv::Mat depth = cv::imread((data("7scenes-seq") / (std::string(stem) + ".depth.png")).string(), cv::IMREAD_ANYDEPTH);
    if (uniform_color) color.setTo(cv::Scalar(90, 120, 150));
    if (no_depth) depth.setTo(0);
    cv::imwrite((dir / (std::string(stem) + ".color.png")).string(), color);
    cv::imwrite((dir / (std::string(stem) + ".depth.png")).string(), depth);
  }
  return dir;
}

TEST(RunCli, TexturelessFramesAreAnErrorNotATrajectory) {
  const fs::path in = broken_folder("run-textureless", true, false);
  const CliResult r = run_ifs("run " + q(in) + " --no-map --out " + q(scratch("run-textureless-out")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(in.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no frame could start a trajectory"), std::string::npos) << r.err;
}

TEST(RunCli, AllInvalidDepthIsAnErrorNotATrajectory) {
  const fs::path in = broken_folder("run-nodepth", false, true);
  const CliResult r = run_ifs("run " + q(in) + " --no-map --out " + q(scratch("run-nodepth-out")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no frame could start a trajectory"), std::string::npos) << r.err;
}

TEST(RunCli, BadOptionsAreRejectedClearly) {
  const fs::path out = scratch("run-bad-options");
  const std::string in = q(data("7scenes-seq"));
  CliResult r = run_ifs("run " + in + " --selector nonsense --out " + q(out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--selector 'nonsense'"), std::string::npos) << r.err;
#ifndef IFS_TEST_HAVE_OWN_SURF  // (with ifs's own SURF, --features surf runs)
  r = run_ifs("run " + in + " --features surf --out " + q(out));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("SURF"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("IFS_ENABLE_NONFREE"), std::string::npos) << r.err;
#endif
  r = run_ifs("run " + in + " --selector manual --out " + q(out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--keyframes"), std::string::npos) << r.err;
  r = run_ifs("run " + in + " --gait-blur 1,x --out " + q(out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--gait-blur '1,x'"), std::string::npos) << r.err;
  r = run_ifs("run /nonexistent/folder --out " + q(out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/folder: no such file or folder"), std::string::npos) << r.err;
}

TEST(RunCli, ManualKeyframesFromAFile) {
  const fs::path out = scratch("run-manual");
  {
    std::ofstream list(out / "keyframes.list");
    list << "# hand-picked\n0\n8\n16\n24\n";
  }
  const CliResult r = run_ifs("run " + q(data("7scenes-seq")) + " --last 29 --no-map --selector manual --keyframes " +
                              q(out / "keyframes.list") + " --out " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Trajectory t = read_tum((out / "trajectory.tum").string());
  ASSERT_EQ(t.size(), 4u);
  EXPECT_NEAR(t[3].timestamp_s, 24.0 / 30.0, 1e-6);
  std::ofstream bad(out / "bad.list");
  bad << "0\nseven\n";
  bad.close();
  const CliResult e = run_ifs("run " + q(data("7scenes-seq")) + " --selector manual --keyframes " + q(out / "bad.list") +
                              " --out " + q(out));
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("bad.list:2:"), std::string::npos) << e.err;
}

}  // namespace
}  // namespace ifs::test
