// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs pick`: on a synthetic hallway the half-cycles and picks agree with the gait model's
// roll inflection points and the list runs under --selector manual; on real 7-Scenes frames with
// the synthetic gait blur the picks fall on the blur's sharp phases and the contact sheet renders
// (its thumbnails load) in headless Chromium; bad input is refused.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <ifs/sim/gait_blur.hpp>

#include "cli/cli_runner.hpp"

namespace ifs::test {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

struct Row {
  std::size_t index = 0;
  double timestamp = 0, sharpness = 0, phase = 0;
  std::size_t half_cycle = 0;
  bool picked = false;
};

std::vector<Row> read_frames_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "frame_index,timestamp,sharpness,half_cycle,phase,picked");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ls(line);
    Row r;
    int picked = 0;
    ls >> r.index >> r.timestamp >> r.sharpness >> r.half_cycle >> r.phase >> picked;
    EXPECT_TRUE(ls && (ls >> std::ws).eof()) << line;
    r.picked = picked == 1;
    rows.push_back(r);
  }
  return rows;
}

// The indices in a keyframe list (comment lines skipped), and its comment lines.
std::vector<std::size_t> read_list(const fs::path& p, std::string* comments = nullptr) {
  std::ifstream in(p);
  std::vector<std::size_t> v;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] == '#') {
      if (comments) *comments += line + "\n";
      continue;
    }
    v.push_back(std::stoul(line));
  }
  return v;
}

// Exactly one pick per half-cycle, and that pick is the half-cycle's sharpest frame.
void expect_one_sharpest_pick_per_half_cycle(const std::vector<Row>& rows) {
  std::map<std::size_t, std::vector<const Row*>> by;
  for (const Row& r : rows) by[r.half_cycle].push_back(&r);
  for (const auto& [k, members] : by) {
    int picks = 0;
    const Row* best = members.front();
    for (const Row* r : members) {
      picks += r->picked;
      if (r->sharpness > best->sharpness) best = r;
    }
    // An end part may go without a pick (its sharp point outside the recording); none has two.
    EXPECT_LE(picks, 1) << "half-cycle " << k;
    if (k > 0 && k < by.rbegin()->first) {
      EXPECT_EQ(picks, 1) << "half-cycle " << k;
    }
    if (picks == 1) {
      EXPECT_TRUE(best->picked) << "half-cycle " << k << ": frame " << best->index << " is sharper";
    }
  }
}

double nearest(const std::vector<double>& v, double x) {
  double d = 1e9;
  for (double y : v) d = std::min(d, std::abs(y - x));
  return d;
}

TEST(PickCli, HallwayHalfCyclesMatchTheGaitModelAndTheListRunsUnderTheManualSelector) {
  const fs::path dir = scratch("pick-hallway");
  const fs::path hall = dir / "medium1-2m";
  ASSERT_EQ(run_ifs("synth hallway --trial medium1 --length 2 --seed 4 --quiet --out " + q(hall), 300).exit_code, 0);
  const CliResult r = run_ifs("pick " + q(hall) + " --out " + q(dir / "picks" / "medium1-2m"), 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path out = dir / "picks" / "medium1-2m";
  const std::vector<Row> rows = read_frames_csv(out / "frames.csv");
  const nlohmann::json hj = nlohmann::json::parse(slurp(hall / "hallway.json"));
  const double fps = hj["fps"], t0 = hj["gait"]["first_inflection_s"], dt = hj["gait"]["inflection_interval_s"];
  ASSERT_EQ(rows.size(), std::size_t(hj["frames"]));
  ASSERT_GT(dt, 0.0);
  // The gait model's sharp frames (the roll's inflection points) and most blurred ones (midway), in frames.
  std::vector<double> sharp, blurred;
  for (int k = -1; (t0 + k * dt) * fps < double(rows.size()) + 10; ++k) {
    sharp.push_back((t0 + k * dt) * fps);
    blurred.push_back((t0 + (k + 0.5) * dt) * fps);
  }
  expect_one_sharpest_pick_per_half_cycle(rows);
  // Every half-cycle starts (phase 0) within 1.5 frames of a blur maximum of the model (the
  // blur is flat there: a quarter of the 6.25-frame half-cycle), and every pick lies within a
  // frame of an inflection point (the sharpness peaks steeply); every inflection point inside
  // the recording has its pick.
  std::vector<std::size_t> picks;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i > 0 && rows[i].half_cycle != rows[i - 1].half_cycle) {
      EXPECT_EQ(rows[i].phase, 0.0);
      EXPECT_LE(nearest(blurred, double(i)), 1.5) << "half-cycle starting at frame " << i;
    }
    if (rows[i].picked) {
      picks.push_back(rows[i].index);
      EXPECT_LE(nearest(sharp, double(i)), 1.0) << "pick at frame " << i;
    }
  }
  for (double s : sharp)
    if (s >= 1.0 && s <= double(rows.size()) - 2.0) {
      int near = 0;
      for (std::size_t p : picks) near += std::abs(double(p) - s) <= 1.0;
      EXPECT_EQ(near, 1) << "inflection point at frame " << s;
    }
  // picked.txt: the same picks, saying it is the imitated pick and its rule.
  std::string comments;
  EXPECT_EQ(read_list(out / "picked.txt", &comments), picks);
  EXPECT_NE(comments.find("IMITATED"), std::string::npos) << comments;
  EXPECT_NE(comments.find("sharpest frame"), std::string::npos) << comments;
  EXPECT_TRUE(fs::exists(out / "index.html"));
  EXPECT_TRUE(fs::exists(out / "thumbs" / "000000.jpg"));

  // --selector manual reads it and keeps exactly those keyframes.
  const fs::path run = dir / "run";
  const CliResult m = run_ifs("run " + q(hall) + " --selector manual --keyframes " + q(out / "picked.txt") + " --no-map --quiet --out " +
                                  q(run),
                              120);
  ASSERT_EQ(m.exit_code, 0) << m.err;
  std::vector<std::size_t> kept;
  std::ifstream kf(run / "keyframes.txt");
  for (std::string line; std::getline(kf, line);)
    if (!line.empty() && line[0] != '#') kept.push_back(std::stoul(line));
  std::vector<std::size_t> expected = {0};  // the first frame is the origin
  expected.insert(expected.end(), picks.begin(), picks.end());
  EXPECT_EQ(kept, expected);
}

TEST(PickCli, SevenScenesWithGaitBlurPicksTheSharpPhasesAndTheSheetRendersInChromium) {
  const fs::path out = scratch("pick-7scenes");
  const CliResult r = run_ifs("pick " + q(data("7scenes-seq")) + " --last 99 --gait-blur --out " + q(out), 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<Row> rows = read_frames_csv(out / "frames.csv");
  ASSERT_EQ(rows.size(), 100u);
  expect_one_sharpest_pick_per_half_cycle(rows);
  // The blur (sim/gait_blur.hpp, the --gait-blur default) is sharp where its cosine is zero.
  const GaitBlurSettings blur;
  std::vector<double> sharp;
  for (int k = 0; k < 100; ++k)
    sharp.push_back((kPi / 2.0 + k * kPi - blur.phase_rad) / (2.0 * kPi * blur.frequency_hz) * 30.0);
  std::size_t picks = 0;
  for (const Row& w : rows)
    if (w.picked) {
      ++picks;
      EXPECT_LE(nearest(sharp, w.timestamp * 30.0), 1.0) << "pick at frame " << w.index;
    }
  EXPECT_EQ(picks, 10u);  // 100 frames, a sharp point every 10

  // The sheet in headless Chromium: every thumbnail decoded, a box per frame, the pick ticked.
  const std::string html = rendered_dom(out / "index.html", out);
  ASSERT_FALSE(html.empty()) << "headless Chromium is needed (apt-get install chromium)";
  EXPECT_NE(html.find("data-thumbs-loaded=\"100\""), std::string::npos) << "not every thumbnail loaded";
  const std::size_t boxes = occurrences(html, "class=\"pick\"");
  EXPECT_EQ(boxes, 100u);
  EXPECT_NE(html.find(std::to_string(picks) + " frames ticked"), std::string::npos);
  EXPECT_NE(html.find("class=\"ifs-plot\""), std::string::npos);
}

TEST(PickCli, BadInputAndUnwritableOutputAreErrors) {
  const fs::path dir = scratch("pick-bad");
  const CliResult missing = run_ifs("pick " + q(dir / "nothing-here") + " --out " + q(dir / "o"), 30);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("ifs: error: "), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("nothing-here"), std::string::npos) << missing.err;

  const std::string seq = q(data("7scenes-seq"));
  const CliResult empty = run_ifs("pick " + seq + " --first 5000 --out " + q(dir / "o"), 30);
  EXPECT_NE(empty.exit_code, 0);
  EXPECT_NE(empty.err.find("ifs: error: "), std::string::npos) << empty.err;
  EXPECT_NE(empty.err.find("7scenes-seq"), std::string::npos) << empty.err;

  // --out under a file; and index.html a folder (its write fails after the thumbnails).
  std::ofstream(dir / "a-file") << "x";
  const CliResult under_file = run_ifs("pick " + seq + " --last 9 --out " + q(dir / "a-file" / "o"), 30);
  EXPECT_NE(under_file.exit_code, 0);
  EXPECT_NE(under_file.err.find("ifs: error: "), std::string::npos) << under_file.err;
  EXPECT_NE(under_file.err.find("a-file"), std::string::npos) << under_file.err;
  fs::create_directories(dir / "o2" / "index.html");
  const CliResult blocked = run_ifs("pick " + seq + " --last 9 --out " + q(dir / "o2"), 30);
  EXPECT_NE(blocked.exit_code, 0);
  EXPECT_NE(blocked.err.find("index.html"), std::string::npos) << blocked.err;

  const CliResult order = run_ifs("pick " + seq + " --min-half-cycle 9 --max-half-cycle 4 --out " + q(dir / "o3"), 30);
  EXPECT_EQ(order.exit_code, 2);
  EXPECT_NE(order.err.find("--max-half-cycle"), std::string::npos) << order.err;
  const CliResult tiny = run_ifs("pick " + seq + " --thumb-width 3 --out " + q(dir / "o3"), 30);
  EXPECT_EQ(tiny.exit_code, 2);
}

}  // namespace
}  // namespace ifs::test
