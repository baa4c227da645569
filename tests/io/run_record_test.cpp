// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// RunRecord: the exact bytes of each run file, write -> read -> write identical, the derived
// summary, schema versions, and errors naming the file and line.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <ifs/core/error.hpp>
#include <ifs/io/run_record.hpp>

#include "test_data.hpp"
#include "test_util.hpp"

namespace ifs {
namespace {

using test::slurp;
using test::put;

namespace fs = std::filesystem;



/// Replaces the one occurrence of `from` in the file.
void edit(const fs::path& p, const std::string& from, const std::string& to) {
  std::string s = slurp(p);
  const auto at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  put(p, s.replace(at, from.size(), to));
}

Pose pose(double x, double y, double z, const Eigen::Quaterniond& q) {
  Pose P = Pose::Identity();
  P.linear() = q.toRotationMatrix();
  P.translation() = Eigen::Vector3d(x, y, z);
  return P;
}

/// A frames.csv row's record (the fields the file holds but the pose column).
FrameRecord frame_record(std::size_t index, double t, int inliers, bool valid, bool selected, double sharpness,
                         std::size_t features, int segment) {
  FrameRecord f;
  f.frame_index = index;
  f.timestamp_s = t;
  f.inliers = inliers;
  f.valid = valid;
  f.selected = selected;
  f.sharpness = sharpness;
  f.features = features;
  f.segment = segment;
  return f;
}

/// A record from exactly known values (every number is exact at the precision its file prints).
RunRecord known_record() {
  RunRecord r;
  r.input = "/data/7scenes-seq";
  r.kind = "7scenes";
  r.selector = "ifs";
  r.parameters_json = R"({"selector":"ifs","window":30,"ratio":0.800000011920929,"last":null})";
  const double h = std::sqrt(0.5);
  r.trajectory.push_back(0.0, Pose::Identity());
  r.trajectory.push_back(0.125, pose(0.5, -0.25, 1.0, Eigen::Quaterniond(h, 0, 0, h)));
  r.trajectory.push_back(0.375, pose(1.0, 0.125, 2.0, Eigen::Quaterniond(0, 1, 0, 0)));
  r.keyframes = {{0, 0.0, 0, 0, 0.0, "start", std::nullopt, std::nullopt, std::nullopt},
                 {4, 0.125, 0, 30, 0.0125, "ransac", 0, 0.025, 0},
                 {10, 0.375, 1, 0, 0.0, "start", std::nullopt, std::nullopt, 0}};
  // Out of order: frames.csv is sorted by frame index.
  r.frames = {frame_record(2, 0.0625, 40, true, false, 12.5, 300, 0),
              frame_record(0, 0.0, -1, false, true, 101.25, 500, 0),
              frame_record(1, 0.03125, 50, true, false, 99.0, 420, -1)};
  r.frames[0].placement = FramePlacement::kRegistered;
  r.frames[1].placement = FramePlacement::kKeyframe;
  r.frame_trajectory.emplace();
  r.frame_trajectory->push_back(0.0, Pose::Identity());
  r.frame_trajectory->push_back(0.0625, pose(0.25, 0.0, 0.5, Eigen::Quaterniond(1, 0, 0, 0)));
  WindowRecord w;
  w.origin_frame_index = 0;
  w.frame_indices = {1, 2, 3, 4};
  w.inliers = {50, 40, -1, 30};
  w.valid = {true, true, false, true};
  w.selection.rule = Selection::Rule::kFurthestMaximum;
  w.selection.threshold = 32.5;
  w.selection.chosen = 3;
  w.chosen_frame_index = 4;
  w.selection.local_maxima = {0, 3};
  Selection::Check rejected;
  rejected.candidate = 3;
  rejected.witness = 1;
  rejected.registered = true;
  rejected.translation_m = 0.25;
  rejected.rotation_deg = 1.5;
  rejected.agreed = false;
  Selection::Check unregistered;
  unregistered.candidate = 2;
  w.selection.checks = {rejected, unregistered};
  WindowRecord dead;
  dead.origin_frame_index = 4;
  dead.frame_indices = {5, 6};
  dead.inliers = {20, 10};
  dead.selection.rule = Selection::Rule::kNone;
  dead.backtrack = true;
  r.windows = {w, dead};
  r.breaks = {{4, 1}};
  r.matrix = std::vector<MatrixRow>{{0, 1, 50}, {0, 2, 40}, {1, 2, 45}};
  r.frames_read = 3;
  r.map_points = 1234;
  r.stages.features_s = 0.5;
  r.stages.matching_s = 0.25;
  r.stages.ransac_s = 0.125;
  r.stages.selection_s = 0.0625;
  r.stages.registrations = 42;
  r.stages.backtracks = 1;
  for (double t : {0.0625, 0.1875, 0.0625, 0.1875}) r.stages.registration.add(t);  // 125 +- 62.5 ms
  for (double t : {0.125, 0.125}) r.stages.refinement.add(t);
  r.total_s = 2.0;
  r.decode_s = 0.75;
  r.peak_rss_mb = 123.5;
  r.ate = AteSummary{0.0125, 0.01, 0.0095, 0.03, 3, "se3"};
  r.ground_truth_path_m = 7.42;
  return r;
}

const char* const kRunFiles[] = {"trajectory.tum", "keyframes.txt", "frames.csv", "frames.tum",
                                 "windows.csv",    "matrix.csv",    "run.json"};

TEST(RunRecordIo, WritesTheFilesByteForByte) {
  const fs::path dir = test::scratch("run_record_bytes");
  write_run_record(dir.string(), known_record());
  EXPECT_EQ(slurp(dir / "trajectory.tum"),
            "# ifs run: keyframe poses T_world_camera, selector ifs, 3 keyframes, 2 segment(s)\n"
            "# timestamp tx ty tz qx qy qz qw\n"
            "0.000000 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 1.000000000\n"
            "0.125000 0.500000000 -0.250000000 1.000000000 0.000000000 0.000000000 0.707106781 0.707106781\n"
            "0.375000 1.000000000 0.125000000 2.000000000 1.000000000 0.000000000 0.000000000 0.000000000\n");
  EXPECT_EQ(slurp(dir / "keyframes.txt"),
            "# frame_index timestamp_s segment inliers_to_reference rmse_m path reference_frame sigma_m piece\n"
            "0 0.000000 0 0 0.000000 start - - -\n"
            "4 0.125000 0 30 0.012500 ransac 0 0.0250 0\n"
            "10 0.375000 1 0 0.000000 start - - 0\n");
  EXPECT_EQ(slurp(dir / "frames.csv"),
            "index,timestamp,inliers,valid,selected,sharpness,features,segment,pose\n"
            "0,0.000000,-1,0,1,101.250,500,0,keyframe\n"
            "1,0.031250,50,1,0,99.000,420,-1,none\n"
            "2,0.062500,40,1,0,12.500,300,0,registered\n");
  const std::string frames_tum = slurp(dir / "frames.tum");
  EXPECT_EQ(frames_tum.substr(0, 60), "# ifs run: a pose T_world_camera for every frame placed; fra");
  EXPECT_NE(frames_tum.find("# timestamp tx ty tz qx qy qz qw\n"
                            "0.000000 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 1.000000000\n"
                            "0.062500 0.250000000 0.000000000 0.500000000 0.000000000 0.000000000 0.000000000 1.000000000\n"),
            std::string::npos)
      << frames_tum;
  EXPECT_EQ(slurp(dir / "windows.csv"),
            "origin,threshold,chosen,rule,local_maxima,histogram,checks,backtrack\n"
            "0,32.500,4,furthest-maximum,1;4,1:50;2:40;3:-1;4:30,4@2:0.250:1.50:rejected;3:unregistered,0\n"
            "4,0.000,,break,,5:20;6:10,,1\n");
  EXPECT_EQ(slurp(dir / "matrix.csv"), "from,to,inliers\n0,1,50\n0,2,40\n1,2,45\n");
  EXPECT_EQ(slurp(dir / "run.json"), R"({
  "ate": {
    "alignment": "se3",
    "max_m": 0.03,
    "mean_m": 0.01,
    "median_m": 0.0095,
    "pairs": 3,
    "rmse_m": 0.0125
  },
  "breaks": [
    {
      "after_frame": 4,
      "new_segment": 1
    }
  ],
  "counts": {
    "backtracks": 1,
    "frames": 3,
    "keyframes": 3,
    "map_points": 1234,
    "registrations": 42,
    "segments": 2,
    "tracking_breaks": 1,
    "windows": 2
  },
  "files": [
    "trajectory.tum",
    "keyframes.txt",
    "frames.csv",
    "frames.tum",
    "windows.csv",
    "matrix.csv",
    "run.json"
  ],
  "ground_truth_path_m": 7.42,
  "input": "/data/7scenes-seq",
  "kind": "7scenes",
  "longest_segment_fraction": 1.0,
  "notes": [],
  "parameters": {
    "last": null,
    "ratio": 0.800000011920929,
    "selector": "ifs",
    "window": 30
  },
  "schema_version": 3,
  "segments": [
    {
      "first_frame": 0,
      "frames_spanned": 3,
      "keyframes": 2,
      "last_frame": 4,
      "segment": 0
    },
    {
      "first_frame": 10,
      "frames_spanned": 0,
      "keyframes": 1,
      "last_frame": 10,
      "segment": 1
    }
  ],
  "times": {
    "decode_s": 0.75,
    "features_s": 0.5,
    "fps": 1.5,
    "matching_s": 0.25,
    "peak_rss_mb": 123.5,
    "ransac_s": 0.125,
    "refinement": {
      "count": 2,
      "mean_ms": 125.0,
      "stddev_ms": 0.0,
      "sum_s": 0.25,
      "sum_sq_s2": 0.03125
    },
    "registration": {
      "count": 4,
      "mean_ms": 125.0,
      "stddev_ms": 62.5,
      "sum_s": 0.5,
      "sum_sq_s2": 0.078125
    },
    "selection_s": 0.0625,
    "total_s": 2.0
  }
}
)");
}

TEST(RunRecordIo, WriteReadWriteIsByteIdentical) {
  const fs::path a = test::scratch("run_record_a"), b = test::scratch("run_record_b");
  const RunRecord original = known_record();
  write_run_record(a.string(), original);
  const RunRecord back = read_run_record(a.string());
  write_run_record(b.string(), back);
  for (const char* f : kRunFiles) EXPECT_EQ(slurp(a / f), slurp(b / f)) << f;

  // The fields as written.
  EXPECT_EQ(back.schema_version, kRunSchemaVersion);
  EXPECT_EQ(back.input, original.input);
  EXPECT_EQ(back.kind, original.kind);
  EXPECT_EQ(back.selector, "ifs");
  EXPECT_EQ(back.parameters_json, R"({"last":null,"ratio":0.800000011920929,"selector":"ifs","window":30})");
  ASSERT_EQ(back.trajectory.size(), 3u);
  EXPECT_DOUBLE_EQ(back.trajectory[2].timestamp_s, 0.375);
  EXPECT_TRUE(back.trajectory[1].T_world_camera.isApprox(original.trajectory[1].T_world_camera, 1e-8));
  ASSERT_EQ(back.keyframes.size(), 3u);
  EXPECT_EQ(back.keyframes[1].path, "ransac");
  EXPECT_EQ(back.keyframes[1].inliers, 30);
  EXPECT_EQ(back.keyframes[1].reference_frame_index, std::optional<std::size_t>(0));
  EXPECT_FALSE(back.keyframes[2].reference_frame_index);
  ASSERT_EQ(back.frames.size(), 3u);
  EXPECT_EQ(back.frames[0].frame_index, 0u);  // as the file has them: sorted
  EXPECT_EQ(back.frames[1].segment, -1);
  EXPECT_TRUE(back.frames[0].selected);
  EXPECT_DOUBLE_EQ(back.frames[0].sharpness, 101.25);
  EXPECT_EQ(back.frames[0].placement, FramePlacement::kKeyframe);
  EXPECT_EQ(back.frames[2].placement, FramePlacement::kRegistered);
  ASSERT_TRUE(back.frame_trajectory);
  EXPECT_EQ(back.frame_trajectory->size(), 2u);
  ASSERT_EQ(back.windows.size(), 2u);
  const WindowRecord& w = back.windows[0];
  EXPECT_EQ(w.frame_indices, (std::vector<std::size_t>{1, 2, 3, 4}));
  EXPECT_EQ(w.inliers, (std::vector<int>{50, 40, -1, 30}));
  EXPECT_EQ(w.selection.rule, Selection::Rule::kFurthestMaximum);
  EXPECT_DOUBLE_EQ(w.selection.threshold, 32.5);
  EXPECT_EQ(w.chosen_frame_index, std::optional<std::size_t>(4));
  EXPECT_EQ(w.selection.chosen, std::optional<std::size_t>(3));
  EXPECT_EQ(w.selection.local_maxima, (std::vector<std::size_t>{0, 3}));
  ASSERT_EQ(w.selection.checks.size(), 2u);
  EXPECT_EQ(w.selection.checks[0].candidate, 3u);
  EXPECT_EQ(w.selection.checks[0].witness, 1u);
  EXPECT_TRUE(w.selection.checks[0].registered);
  EXPECT_FALSE(w.selection.checks[0].agreed);
  EXPECT_DOUBLE_EQ(w.selection.checks[0].rotation_deg, 1.5);
  EXPECT_FALSE(w.selection.checks[1].registered);
  EXPECT_TRUE(back.windows[1].backtrack);
  EXPECT_FALSE(back.windows[1].chosen_frame_index);
  ASSERT_EQ(back.breaks.size(), 1u);
  EXPECT_EQ(back.breaks[0].after_frame_index, 4u);
  ASSERT_TRUE(back.matrix);
  EXPECT_EQ(back.matrix->size(), 3u);
  EXPECT_EQ((*back.matrix)[2].inliers, 45);
  EXPECT_EQ(back.summary.counts.registrations, 42u);
  EXPECT_EQ(back.summary.counts.map_points, 1234u);
  ASSERT_EQ(back.summary.segments.size(), 2u);
  EXPECT_EQ(back.summary.segments[0].last_frame, 4u);
  EXPECT_DOUBLE_EQ(back.summary.fps, 1.5);
  ASSERT_TRUE(back.ate);
  EXPECT_DOUBLE_EQ(back.ate->median_m, 0.0095);
  EXPECT_EQ(back.ground_truth_path_m, std::optional<double>(7.42));
  EXPECT_DOUBLE_EQ(back.stages.selection_s, 0.0625);
  // The per-registration times come back as the sums they are kept as.
  EXPECT_EQ(back.stages.registration.count, 4u);
  EXPECT_DOUBLE_EQ(back.stages.registration.mean_s(), 0.125);
  EXPECT_DOUBLE_EQ(back.stages.registration.stddev_s(), 0.0625);
  EXPECT_EQ(back.stages.refinement.count, 2u);
}

TEST(RunRecordIo, OptionalPartsStayAbsent) {
  RunRecord r = known_record();
  r.matrix.reset();
  r.ate.reset();
  r.ground_truth_path_m.reset();
  const fs::path dir = test::scratch("run_record_optional");
  write_run_record(dir.string(), r);
  EXPECT_FALSE(fs::exists(dir / "matrix.csv"));
  const std::string js = slurp(dir / "run.json");
  EXPECT_EQ(js.find("\"ate\""), std::string::npos);
  EXPECT_EQ(js.find("ground_truth_path_m"), std::string::npos);
  const RunRecord back = read_run_record(dir.string());
  EXPECT_FALSE(back.matrix);
  EXPECT_FALSE(back.ate);
  EXPECT_FALSE(back.ground_truth_path_m);
}

TEST(RunRecordIo, TheBackEndsFilesRoundTrip) {
  RunRecord r = known_record();
  r.odometry = r.trajectory;
  r.odometry->push_back(0.5, Pose::Identity());
  r.loops = std::vector<LoopRow>{{10, 0, "proximity", 0.75, 40, 0.5, true, false, false, ""},
                                 {10, 4, "rejoin-last", 0.0, 12, -1.0, false, true, false, "too few inliers"}};
  BackendSummary b;
  b.loop_candidates = 2;
  b.loops_accepted = 1;
  b.joins = 0;
  b.pieces = 2;
  b.local_edges = 5;
  b.optimizations = 1;
  b.optimizer = true;
  b.seconds = 0.25;
  b.bytes_per_keyframe = 123456;
  b.graph_bytes = 789;
  b.odometry_ate = AteSummary{0.02, 0.015, 0.0125, 0.05, 3, "se3"};
  r.backend = b;
  PoseGraph g;
  g.nodes.resize(2);
  g.nodes[1].T_world_camera.translation() << 1, 0, 0;
  g.nodes[1].frame_index = 4;
  PoseGraphEdge e;
  e.from = 0;
  e.to = 1;
  e.T_from_to = g.nodes[1].T_world_camera;
  g.edges.push_back(e);
  r.graph = g;
  const fs::path dir = test::scratch("run_record_backend");
  write_run_record(dir.string(), r);
  for (const char* f : {"odometry.tum", "loops.csv", "graph.g2o"}) EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_EQ(slurp(dir / "loops.csv"),
            "from,to,source,score,inliers,overlap,accepted,join,removed,reason\n"
            "10,0,proximity,0.75,40,0.5,1,0,0,\n"
            "10,4,rejoin-last,0,12,-1,0,1,0,too few inliers\n");
  const RunRecord back = read_run_record(dir.string());
  ASSERT_TRUE(back.odometry);
  EXPECT_EQ(back.odometry->size(), 4u);
  ASSERT_TRUE(back.loops);
  ASSERT_EQ(back.loops->size(), 2u);
  EXPECT_EQ((*back.loops)[1].reason, "too few inliers");
  EXPECT_TRUE((*back.loops)[1].join);
  EXPECT_EQ((*back.loops)[0].inliers, 40);
  ASSERT_TRUE(back.backend);
  EXPECT_EQ(back.backend->pieces, 2u);
  EXPECT_EQ(back.backend->bytes_per_keyframe, 123456u);
  EXPECT_TRUE(back.backend->optimizer);
  ASSERT_TRUE(back.backend->odometry_ate);
  EXPECT_DOUBLE_EQ(back.backend->odometry_ate->rmse_m, 0.02);
  // A record without the back-end writes none of its files.
  const fs::path plain = test::scratch("run_record_no_backend");
  write_run_record(plain.string(), known_record());
  for (const char* f : {"odometry.tum", "loops.csv", "graph.g2o"}) EXPECT_FALSE(fs::exists(plain / f)) << f;
  EXPECT_FALSE(read_run_record(plain.string()).backend);
}

TEST(RunRecordIo, KeyframesOfSchemaOneWithoutThePieceColumnStillRead) {
  const fs::path dir = test::scratch("run_record_schema1_keyframes");
  write_run_record(dir.string(), known_record());
  {
    std::ofstream out(dir / "keyframes.txt");
    out << "# frame_index timestamp_s segment inliers_to_reference rmse_m path reference_frame sigma_m\n"
           "0 0.000000 0 0 0.000000 start - -\n"
           "4 0.125000 0 30 0.012500 ransac 0 0.0250\n";
  }
  const RunRecord back = read_run_record(dir.string());
  ASSERT_EQ(back.keyframes.size(), 2u);
  EXPECT_FALSE(back.keyframes[1].piece);
  EXPECT_EQ(back.keyframes[1].sigma_m, std::optional<double>(0.025));
}

TEST(RunRecordIo, SummaryDerivesSegmentsCountsAndFractions) {
  RunRecord r;
  for (std::size_t f = 0; f <= 12; ++f) r.frames.push_back(frame_record(f, f / 30.0, 10, true, false, 1.0, 100, 0));
  r.keyframes = {{0, 0.0, 0, 0, 0, "start", {}, {}, {}},
                 {4, 0.1, 0, 20, 0, "ransac", 0, {}, {}},
                 {10, 0.3, 1, 0, 0, "start", {}, {}, {}},
                 {12, 0.4, 1, 20, 0, "ransac", 10, {}, {}}};
  r.breaks = {{4, 1}};
  r.windows.resize(5);
  r.frames_read = 13;
  r.map_points = 7;
  r.total_s = 2.0;
  r.stages.registrations = 9;
  r.stages.backtracks = 2;
  const RunSummary s = summarize_run(r);
  ASSERT_EQ(s.segments.size(), 2u);
  EXPECT_EQ(s.segments[0].first_frame, 0u);
  EXPECT_EQ(s.segments[0].last_frame, 4u);
  EXPECT_EQ(s.segments[0].keyframes, 2u);
  EXPECT_EQ(s.segments[0].frames_spanned, 5u);
  EXPECT_EQ(s.segments[1].segment, 1);
  EXPECT_EQ(s.segments[1].frames_spanned, 3u);
  EXPECT_DOUBLE_EQ(s.longest_segment_fraction, 5.0 / 13.0);
  EXPECT_DOUBLE_EQ(s.fps, 6.5);
  EXPECT_EQ(s.counts.frames, 13u);
  EXPECT_EQ(s.counts.keyframes, 4u);
  EXPECT_EQ(s.counts.segments, 2u);
  EXPECT_EQ(s.counts.tracking_breaks, 1u);
  EXPECT_EQ(s.counts.registrations, 9u);
  EXPECT_EQ(s.counts.backtracks, 2u);
  EXPECT_EQ(s.counts.windows, 5u);
  EXPECT_EQ(s.counts.map_points, 7u);
  const RunSummary empty = summarize_run(RunRecord{});
  EXPECT_TRUE(empty.segments.empty());
  EXPECT_DOUBLE_EQ(empty.longest_segment_fraction, 0.0);
  EXPECT_DOUBLE_EQ(empty.fps, 0.0);
}

TEST(RunRecordIo, KeyframeRowOfAnEvent) {
  KeyframeEvent k;
  k.frame.index = 7;
  k.frame.timestamp_s = 0.25;
  k.segment = 2;
  k.segment_start = true;
  k.registration.inliers = 99;
  k.registration.method = "ransac+icp";
  EXPECT_EQ(keyframe_row(k).path, "start");
  EXPECT_EQ(keyframe_row(k).inliers, 0);
  k.segment_start = false;
  k.reference_frame_index = 3;
  k.registration.inlier_rmse_m = 0.01;
  const KeyframeRow r = keyframe_row(k);
  EXPECT_EQ(r.frame_index, 7u);
  EXPECT_EQ(r.segment, 2);
  EXPECT_EQ(r.inliers, 99);
  EXPECT_EQ(r.path, "ransac+icp");
  EXPECT_DOUBLE_EQ(r.rmse_m, 0.01);
  EXPECT_EQ(r.reference_frame_index, std::optional<std::size_t>(3));
  EXPECT_FALSE(r.sigma_m);  // an estimator that gives no information
  k.registration.sigma.translation_m = 0.02;
  EXPECT_EQ(keyframe_row(k).sigma_m, std::optional<double>(0.02));
}

TEST(RunRecordIo, GroundTruthGivesTheAteAndThePath) {
  RunRecord r;
  Trajectory gt;
  for (int k = 0; k < 5; ++k) gt.push_back(k * 0.1, pose(k, k * k, 0.5 * k, Eigen::Quaterniond::Identity()));
  r.trajectory = gt;
  evaluate_against_ground_truth(r, gt);
  ASSERT_TRUE(r.ate);
  EXPECT_NEAR(r.ate->rmse_m, 0.0, 1e-9);
  EXPECT_EQ(r.ate->pairs, 5u);
  EXPECT_EQ(r.ate->alignment, "se3");
  EXPECT_DOUBLE_EQ(*r.ground_truth_path_m, gt.path_length_m());
  RunRecord none;
  none.trajectory = gt;
  evaluate_against_ground_truth(none, Trajectory{});
  EXPECT_FALSE(none.ate);
  EXPECT_FALSE(none.ground_truth_path_m);
  // With the frames read on record: the path of their time span only (frames at 0.1-0.2 s:
  // the ground truth's poses 1 and 2, from (1, 1, 0.5) to (2, 4, 1)).
  RunRecord part;
  part.trajectory = gt;
  for (double t : {0.1, 0.2}) {
    FrameRecord f;
    f.timestamp_s = t;
    part.frames.push_back(f);
  }
  evaluate_against_ground_truth(part, gt);
  ASSERT_TRUE(part.ground_truth_path_m);
  EXPECT_DOUBLE_EQ(*part.ground_truth_path_m, (Eigen::Vector3d(2, 4, 1) - Eigen::Vector3d(1, 1, 0.5)).norm());
}

TEST(RunRecordIo, RunJsonWithoutSchemaVersionReadsAsZero) {
  const fs::path dir = test::scratch("run_record_v0");
  write_run_record(dir.string(), known_record());
  edit(dir / "run.json", "  \"schema_version\": 3,\n", "");
  const RunRecord back = read_run_record(dir.string());
  EXPECT_EQ(back.schema_version, 0);
  EXPECT_EQ(back.summary.counts.keyframes, 3u);
}

TEST(RunRecordIo, AFolderOfSchemaTwoReadsWithoutFramesTum) {
  const fs::path dir = test::scratch("run_record_v2");
  write_run_record(dir.string(), known_record());
  edit(dir / "run.json", "\"schema_version\": 3", "\"schema_version\": 2");
  std::string csv = slurp(dir / "frames.csv");
  for (const char* p : {",pose\n", ",keyframe\n", ",none\n", ",registered\n"}) csv = std::regex_replace(csv, std::regex(p), "\n");
  { std::ofstream(dir / "frames.csv") << csv; }
  fs::remove(dir / "frames.tum");
  const RunRecord back = read_run_record(dir.string());
  EXPECT_EQ(back.schema_version, 2);
  ASSERT_EQ(back.frames.size(), 3u);
  EXPECT_EQ(back.frames[0].placement, FramePlacement::kNone);
  EXPECT_FALSE(back.frame_trajectory);
  // A pose column of another name is named.
  edit(dir / "frames.csv", "2,0.062500,40,1,0,12.500,300,0\n", "2,0.062500,40,1,0,12.500,300,0,guessed\n");
  edit(dir / "frames.csv", "segment\n", "segment,pose\n");
  edit(dir / "frames.csv", "101.250,500,0\n", "101.250,500,0,keyframe\n");
  edit(dir / "frames.csv", "420,-1\n", "420,-1,none\n");
  try {
    read_run_record(dir.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4u);
    EXPECT_NE(e.message().find("column 'pose'"), std::string::npos) << e.what();
  }
}

TEST(RunRecordIo, ANewerSchemaVersionIsRefused) {
  const fs::path dir = test::scratch("run_record_v4");
  write_run_record(dir.string(), known_record());
  edit(dir / "run.json", "\"schema_version\": 3", "\"schema_version\": 4");
  try {
    read_run_record(dir.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), (dir / "run.json").string());
    EXPECT_NE(e.message().find("schema_version 4"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("newer"), std::string::npos) << e.what();
  }
}

/// The InputError that reading `dir` throws after `change` spoiled one file.
InputError read_error(const std::string& name, const std::function<void(const fs::path&)>& change) {
  const fs::path dir = test::scratch("run_record_bad_" + name);
  write_run_record(dir.string(), known_record());
  change(dir);
  try {
    read_run_record(dir.string());
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << name << ": no error";
  return InputError("", "");
}

TEST(RunRecordIo, MalformedFilesNameTheFileAndTheLine) {
  auto e = read_error(
      "frames", [](const fs::path& d) { edit(d / "frames.csv", "1,0.031250,50,1,0", "1,0.031250,5x,1,0"); });
  EXPECT_EQ(fs::path(e.path()).filename().string(), "frames.csv");
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.message(), "column 'inliers': expected a whole number, found '5x'");

  e = read_error("frames_header", [](const fs::path& d) { edit(d / "frames.csv", "index,", "frame,"); });
  EXPECT_EQ(fs::path(e.path()).filename().string(), "frames.csv");
  EXPECT_EQ(e.line(), 1u);

  e = read_error("keyframes",
                 [](const fs::path& d) { edit(d / "keyframes.txt", " ransac 0 0.0250 0\n", " ransac\n"); });
  EXPECT_EQ(fs::path(e.path()).filename().string(), "keyframes.txt");
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.message(), "expected 9 fields, found 6");

  e = read_error("windows", [](const fs::path& d) { edit(d / "windows.csv", "4@2:", "9@2:"); });
  EXPECT_EQ(fs::path(e.path()).filename().string(), "windows.csv");
  EXPECT_EQ(e.line(), 2u);
  EXPECT_EQ(e.message(), "column 'checks': expected a frame of the histogram, found '9'");

  e = read_error("rule", [](const fs::path& d) { edit(d / "windows.csv", ",break,", ",broke,"); });
  EXPECT_EQ(e.line(), 3u);

  e = read_error("matrix", [](const fs::path& d) { edit(d / "matrix.csv", "1,2,45", "1,2"); });
  EXPECT_EQ(fs::path(e.path()).filename().string(), "matrix.csv");
  EXPECT_EQ(e.line(), 4u);

  e = read_error("trajectory",
                 [](const fs::path& d) { edit(d / "trajectory.tum", "0.375000 1.000000000", "0.375000 x"); });
  EXPECT_EQ(fs::path(e.path()).filename().string(), "trajectory.tum");
  EXPECT_EQ(e.line(), 5u);

  e = read_error("trajectory_header",
                 [](const fs::path& d) { edit(d / "trajectory.tum", "# ifs run:", "# run:"); });
  EXPECT_EQ(e.line(), 1u);

  e = read_error("json", [](const fs::path& d) {
    edit(d / "run.json", "\"alignment\": \"se3\",", "\"alignment\": se3,");
  });
  EXPECT_EQ(fs::path(e.path()).filename().string(), "run.json");
  EXPECT_EQ(e.line(), 3u);

  e = read_error("json_key",
                 [](const fs::path& d) { edit(d / "run.json", "\"windows\": 2", "\"windowz\": 2"); });
  EXPECT_EQ(e.message(), "\"counts.windows\": missing");

  e = read_error("missing", [](const fs::path& d) { fs::remove(d / "windows.csv"); });
  EXPECT_EQ(fs::path(e.path()).filename().string(), "windows.csv");
  EXPECT_EQ(e.message(), "cannot open run file");
}

TEST(RunRecordIo, AFailedWriteNamesTheFolderOrTheFile) {
  const fs::path dir = test::scratch("run_record_unwritable");
  put(dir / "plain", "a file, not a folder\n");
  try {
    write_run_record((dir / "plain" / "run").string(), known_record());
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), (dir / "plain" / "run").string());
  }
  fs::create_directories(dir / "out" / "frames.csv");  // a folder where the file should go
  try {
    write_run_record((dir / "out").string(), known_record());
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), (dir / "out" / "frames.csv").string());
    EXPECT_EQ(e.message(), "is a folder, not a file");
  }
  RunRecord bad = known_record();
  bad.parameters_json = "[1, 2]";
  EXPECT_THROW(write_run_record((dir / "bad").string(), bad), InvalidArgument);
  EXPECT_FALSE(fs::exists(dir / "bad"));  // nothing written
}

}  // namespace
}  // namespace ifs
