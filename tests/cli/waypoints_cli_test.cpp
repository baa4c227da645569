// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// A pose for every frame (frames.tum) and accuracy at marks: `ifs synth hallway`'s marks.txt,
// `ifs eval waypoints` on an IFS run, frames.tum against trajectory.tum and the ground truth,
// and the mark log of `ifs record --marks`.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <ifs/eval/alignment.hpp>
#include <ifs/io/marks.hpp>
#include <ifs/io/tum_io.hpp>

#include "../src/cli/mark_log.hpp"
#include "cli/cli_json.hpp"
#include "cli/cli_runner.hpp"

namespace ifs::test {
namespace {

namespace fs = std::filesystem;

// frames.csv: index -> (segment, pose column).
std::map<std::size_t, std::pair<int, std::string>> frame_rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "index,timestamp,inliers,valid,selected,sharpness,features,segment,pose");
  std::map<std::size_t, std::pair<int, std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ls(line);
    for (std::string s; std::getline(ls, s, ',');) c.push_back(s);
    EXPECT_EQ(c.size(), 9u) << line;
    if (c.size() == 9) rows[std::stoul(c[0])] = {std::stoi(c[7]), c[8]};
  }
  return rows;
}

// The pose lines of a TUM file (comments dropped), as text.
std::vector<std::string> pose_lines(const fs::path& tum) {
  std::ifstream in(tum);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);)
    if (!l.empty() && l[0] != '#') lines.push_back(l);
  return lines;
}

// The acceptance of issue 15's waypoint bullet: an IFS run at its defaults on a synthetic
// hallway with tape marks; `ifs eval waypoints` finds a pose at every mark (frames.tum) and each
// is within twice the run's ATE RMSE of the mark's exact position.
TEST(Waypoints, AnIfsRunOfAHallwayWithMarksMeetsEveryMark) {
  const fs::path hall = scratch("hall"), run = scratch("run");
  ASSERT_EQ(run_ifs("synth hallway --trial medium1 --length 8 --mark-spacing 2 --seed 3 --quiet --out " + q(hall), 300)
                .exit_code,
            0);
  // marks.txt: x = 0, 2, 4, 6 m (8 m is past the last frame), each at the first frame at or
  // past it, at the exact ground-truth position of that frame.
  const std::vector<Mark> marks = read_marks((hall / "marks.txt").string());
  const Trajectory gt = read_tum((hall / "groundtruth.txt").string());
  ASSERT_EQ(marks.size(), 4u);
  const double speed = 1.60, fps = 30.0;
  for (std::size_t k = 0; k < marks.size(); ++k) {
    const std::size_t i = marks[k].frame_index;
    ASSERT_LT(i, gt.size());
    EXPECT_GE(speed * double(i) / fps, 2.0 * double(k) - 1e-9) << k;
    if (i > 0) {
      EXPECT_LT(speed * double(i - 1) / fps, 2.0 * double(k)) << k;
    }
    EXPECT_NEAR(*marks[k].timestamp_s, gt[i].timestamp_s, 1e-6);
    EXPECT_LT((*marks[k].position - gt[i].T_world_camera.translation()).norm(), 1e-5) << k;
  }

  ASSERT_EQ(run_ifs("run " + q(hall) + " --model none --quiet --out " + q(run), 300).exit_code, 0);
  const nlohmann::json rec = nlohmann::json::parse(slurp(run / "run.json"));
  ASSERT_TRUE(rec.contains("ate")) << rec.dump();
  const double ate = rec["ate"]["rmse_m"];
  const nlohmann::json j = json_of(run_ifs("eval waypoints " + q(hall / "marks.txt") + " " + q(run) + " --json"));
  EXPECT_EQ(j["unmatched"], 0) << j.dump(2);
  ASSERT_EQ(j["marks"].size(), marks.size());
  double sum = 0.0;
  for (const auto& m : j["marks"]) {
    EXPECT_LE(m["error_m"].get<double>(), 2.0 * ate) << m.dump() << " ATE " << ate;
    sum += m["error_m"].get<double>();
  }
  EXPECT_NEAR(j["cumulated_m"].get<double>(), sum, 1e-12);
  EXPECT_EQ(j["matched_by"], "the run's frame times");
  // frames.tum as a TUM file: the same poses, found by the marks' timestamps.
  const nlohmann::json t = json_of(run_ifs("eval waypoints " + q(hall / "marks.txt") + " " + q(run / "frames.tum") + " --json"));
  EXPECT_NEAR(t["cumulated_m"].get<double>(), j["cumulated_m"].get<double>(), 1e-9);
  // The text table names every mark and the cumulated deviation.
  const CliResult text = run_ifs("eval waypoints " + q(hall / "marks.txt") + " " + q(run));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("4 of 4 marks matched"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("cumulated deviation"), std::string::npos) << text.out;

  // A log without positions and the surveyed positions beside it give the same figures; a
  // count that differs is an error naming the positions file.
  std::vector<Mark> log = marks;
  std::ostringstream positions;
  for (Mark& m : log) {
    positions << m.position->x() << ' ' << m.position->y() << ' ' << m.position->z() << '\n';
    m.position.reset();
  }
  write_marks(hall / "log.txt", log, "logged");
  { std::ofstream(hall / "surveyed.txt") << positions.str(); }
  const nlohmann::json s = json_of(run_ifs("eval waypoints " + q(hall / "log.txt") + " " + q(run) + " --positions " +
                                           q(hall / "surveyed.txt") + " --json"));
  EXPECT_NEAR(s["cumulated_m"].get<double>(), j["cumulated_m"].get<double>(), 1e-5);
  { std::ofstream(hall / "short.txt") << "0 0 0\n"; }
  const CliResult bad = run_ifs("eval waypoints " + q(hall / "log.txt") + " " + q(run) + " --positions " + q(hall / "short.txt"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("short.txt: 1 positions for the 4 marks"), std::string::npos) << bad.err;
  const CliResult none = run_ifs("eval waypoints " + q(hall / "log.txt") + " " + q(run));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("mark 1 (frame 0) has no position"), std::string::npos) << none.err;
}

// frames.tum on real frames (7-Scenes, the back-end on): keyframe lines are trajectory.tum's,
// every frame of a segment up to its last keyframe has a line, registered frames agree with the
// ground truth. (One thread or two write the same frames.tum and frames.csv: run_cli_test's
// expect_the_same_output_on_one_and_two_threads compares them.)
TEST(Waypoints, FramesTumOnRealFrames) {
  const fs::path a = scratch("run");
  ASSERT_EQ(run_ifs("run " + q(data("7scenes-seq")) + " --last 149 --model none --quiet --out " + q(a)).exit_code, 0);

  const auto rows = frame_rows(a / "frames.csv");
  ASSERT_EQ(rows.size(), 150u);
  const std::vector<std::string> frames = pose_lines(a / "frames.tum"), keyframes = pose_lines(a / "trajectory.tum");
  std::size_t placed = 0, registered = 0;
  std::map<int, std::size_t> last_keyframe;
  for (const auto& [i, r] : rows) {
    placed += r.second != "none";
    registered += r.second == "registered";
    if (r.second == "keyframe") last_keyframe[r.first] = i;
  }
  EXPECT_EQ(frames.size(), placed);
  EXPECT_GT(registered, 100u);  // most frames are placed by their own registration
  for (const auto& [i, r] : rows)
    if (r.first >= 0 && last_keyframe.count(r.first) && i <= last_keyframe[r.first]) {
      EXPECT_NE(r.second, "none") << "frame " << i << " of segment " << r.first << " has no pose";
    }
  // Keyframe lines are trajectory.tum's, byte for byte.
  const std::set<std::string> all(frames.begin(), frames.end());
  for (const std::string& k : keyframes) EXPECT_TRUE(all.count(k)) << "keyframe line not in frames.tum: " << k;

  // Against the ground truth: each registered frame relative to the keyframe before it (its
  // reference, unless a backtrack chose the one before) is one registration, which on these
  // frames errs by a few centimetres (the KinectFusion ground truth itself jitters by ~1.5 deg,
  // about 1-2 cm at the 1-2 m depths here). Bound: a median below 2 cm and 90% below 5 cm.
  const Trajectory est = read_tum((a / "frames.tum").string());
  Trajectory gt;
  for (std::size_t i = 0; i < 150; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%06zu.pose.txt", i);
    std::ifstream p(data("7scenes-seq") / name);
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) p >> m(r, c);
    Pose T = Pose::Identity();
    T.matrix() = m;
    gt.push_back(double(i) / 30.0, T);
  }
  std::vector<double> errors;
  std::ptrdiff_t keyframe = -1;
  std::size_t k = 0;
  for (const auto& [i, r] : rows) {
    if (r.second == "none") continue;
    const std::size_t at = k++;
    if (r.second == "keyframe") keyframe = std::ptrdiff_t(at);
    if (r.second != "registered" || keyframe < 0) continue;
    const Pose rel_est = est[std::size_t(keyframe)].T_world_camera.inverse() * est[at].T_world_camera;
    const std::ptrdiff_t gi = gt.nearest(est[at].timestamp_s, 1e-3), gk = gt.nearest(est[std::size_t(keyframe)].timestamp_s, 1e-3);
    ASSERT_GE(gi, 0);
    ASSERT_GE(gk, 0);
    const Pose rel_gt = gt[std::size_t(gk)].T_world_camera.inverse() * gt[std::size_t(gi)].T_world_camera;
    errors.push_back((rel_est.translation() - rel_gt.translation()).norm());
  }
  ASSERT_GT(errors.size(), 100u);
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.02);
  EXPECT_LT(errors[errors.size() * 9 / 10], 0.05);
}

// `ifs record --marks`: each line typed (Enter) logs the frame current then; a partial line
// waits for its Enter; the end of the input stops the reading.
TEST(Waypoints, TheRecordMarkLogTakesEachLineTypedWithoutWaiting) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  cli::MarkLog log(fds[0]);
  EXPECT_EQ(log.poll(0, 0.0), 0u);  // nothing typed: returns at once
  ASSERT_EQ(::write(fds[1], "\n", 1), 1);
  EXPECT_EQ(log.poll(3, 0.1), 1u);
  ASSERT_EQ(::write(fds[1], "two\n\nthree", 10), 10);
  EXPECT_EQ(log.poll(8, 0.25), 2u);
  EXPECT_EQ(log.poll(9, 0.3), 0u);
  ASSERT_EQ(::write(fds[1], "\n", 1), 1);
  ::close(fds[1]);
  EXPECT_EQ(log.poll(12, 0.4), 1u);
  EXPECT_FALSE(log.open());
  EXPECT_EQ(log.poll(13, 0.5), 0u);
  ::close(fds[0]);
  std::vector<std::size_t> frames;
  for (const Mark& m : log.marks()) {
    frames.push_back(m.frame_index);
    EXPECT_FALSE(m.position);
  }
  EXPECT_EQ(frames, (std::vector<std::size_t>{3, 8, 8, 12}));
  // Written as `ifs record --marks` writes it, read back as a log to survey.
  const fs::path f = scratch("log") / "marks.txt";
  write_marks(f, log.marks(), "logged");
  const std::vector<Mark> back = read_marks(f.string());
  ASSERT_EQ(back.size(), 4u);
  EXPECT_DOUBLE_EQ(*back[1].timestamp_s, 0.25);
  EXPECT_FALSE(back[1].position);
}

}  // namespace
}  // namespace ifs::test
