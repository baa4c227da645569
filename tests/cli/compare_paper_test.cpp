// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs compare` reproducing the evaluation paper's measures: Table I's cumulated deviation at the
// marks of a synthetic hallway (the same figure `ifs eval waypoints` gives) and Fig. 8; and
// `--sweep OPTION=FROM:TO:STEP`, the papers' three sweeps (RANSAC inlier distance, the dense point
// budget, the loop-candidate spacing), each from one command, each a method per value with its
// plots in the report, rendered in headless Chromium; bad sweeps are usage errors.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.hpp"

namespace ifs::test {
namespace {

namespace fs = std::filesystem;

struct SweepCase {
  const char* name;
  std::string args;                 // compare options besides INPUT, --sweep and --out
  std::string sweep;
  std::vector<std::string> values;  // as the methods are named: OPTION=VALUE
  std::string parameter;            // run.json's parameter the option sets
};

// One compare per sweep on 7-Scenes' first frames; the checks: a run per value, each with the
// value in its own parameters (the option reached `ifs run`), and the sweep's plots rendered.
void check_sweep(const SweepCase& c) {
  const fs::path out = scratch(std::string("compare-sweep-") + c.name);
  const CliResult r = run_ifs("compare " + q(data("7scenes-seq")) + " " + c.args + " --sweep " + c.sweep +
                              " --models none --out " + q(out / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream js(out / "out" / "results.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  ASSERT_EQ(j.size(), c.values.size());
  const std::string option = c.sweep.substr(0, c.sweep.find('='));
  for (std::size_t i = 0; i < c.values.size(); ++i) {
    SCOPED_TRACE(c.values[i]);
    EXPECT_EQ(j[i]["method"], option + "=" + c.values[i]);
    ASSERT_TRUE(j[i]["ok"]) << j[i]["error"];
    EXPECT_EQ(j[i]["sweep"]["option"], "--" + option);
    EXPECT_EQ(j[i]["sweep"]["value"], c.values[i]);
    // The run's own parameters (run.json) hold the value: the option reached `ifs run`.
    EXPECT_DOUBLE_EQ(j[i]["parameters"][c.parameter].get<double>(), std::stod(c.values[i]));
    // Every registration the run counted was timed on its own (Table I's time per registration).
    EXPECT_GT(j[i]["counts"]["registrations"].get<int>(), 0);
    EXPECT_EQ(j[i]["times"]["registration"]["count"], j[i]["counts"]["registrations"]);
  }
  const std::string dom = rendered_dom(out / "out" / "report.html", out);
  ASSERT_FALSE(dom.empty()) << "headless Chromium is needed (apt-get install chromium)";
  EXPECT_NE(dom.find("Sweep of --" + option), std::string::npos);
  // ATE and time per registration against the value: two plots, each a line with a marker per value.
  EXPECT_GE(occurrences(dom, "against --" + option), 2u);
  EXPECT_NE(dom.find("id=\"table1\""), std::string::npos);
  EXPECT_NE(dom.find("id=\"fig8\""), std::string::npos);
}

TEST(CompareTableOne, CumulatedDeviationAtTheHallwaysMarksIsTheWaypointFigure) {
  const fs::path dir = scratch("compare-table1");
  const fs::path hall = dir / "medium1-12m";
  ASSERT_EQ(run_ifs("synth hallway --trial medium1 --length 12 --mark-spacing 2 --quiet --out " + q(hall)).exit_code, 0);
  std::ofstream(dir / "plan.json") << R"({"methods": [
      {"name": "ifs", "args": ["--selector", "ifs", "--no-backend"]},
      {"name": "consecutive", "args": ["--selector", "consecutive", "--no-backend"]}]})";
  const CliResult r = run_ifs("compare " + q(hall) + " --plan " + q(dir / "plan.json") + " --models none --out " + q(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream js(dir / "out" / "results.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  ASSERT_EQ(j.size(), 2u);
  double mean_per_mark = 0;
  for (const auto& row : j) {
    SCOPED_TRACE(std::string(row["method"]));
    ASSERT_TRUE(row.contains("marks")) << row.dump(2);
    EXPECT_EQ(row["marks"]["source"], (hall / "marks.txt").string());
    ASSERT_EQ(row["marks"]["deviation_m"].size(), 6u);  // marks at 0, 2, ..., 10 m, each with a pose
    // The figure is `ifs eval waypoints` on the run's folder (its frames.tum), mark by mark.
    const CliResult w = run_ifs("eval waypoints " + q(hall / "marks.txt") + " " + q(std::string(row["run_dir"])) + " --json");
    ASSERT_EQ(w.exit_code, 0) << w.err;
    const nlohmann::json e = nlohmann::json::parse(w.out);
    EXPECT_NEAR(row["marks"]["cumulated_m"].get<double>(), e["cumulated_m"].get<double>(), 1e-12);
    for (std::size_t k = 0; k < 6; ++k)
      EXPECT_NEAR(row["marks"]["deviation_m"][k].get<double>(), e["marks"][k]["error_m"].get<double>(), 1e-12);
    // A deviation the size of the run's error, not of the 12 m walked.
    EXPECT_LT(row["marks"]["cumulated_m"].get<double>() / 6, 3 * row["ate_rmse_m"].get<double>() + 0.01);
    mean_per_mark = row["marks"]["cumulated_m"].get<double>() / 6;
  }
  // Table I in results.md: a row per method with its cumulated deviation; Fig. 8 over this input.
  const std::string md = slurp(dir / "out" / "results.md");
  EXPECT_NE(md.find("## Table I"), std::string::npos) << md;
  char cell[64];
  std::snprintf(cell, sizeof cell, "| consecutive | %.3f (1 of 1) |", 6 * mean_per_mark);
  EXPECT_NE(md.find(cell), std::string::npos) << cell << "\n" << md;
  EXPECT_NE(md.find("Fig. 8, average deviation per mark [m] over medium1-12m:"), std::string::npos) << md;
  std::snprintf(cell, sizeof cell, "| consecutive | %.3f |", mean_per_mark);
  EXPECT_NE(md.find(cell), std::string::npos) << cell;
  const std::string dom = rendered_dom(dir / "out" / "report.html", dir);
  ASSERT_FALSE(dom.empty()) << "headless Chromium is needed (apt-get install chromium)";
  const std::size_t fig = dom.find("id=\"fig8\"");
  ASSERT_NE(fig, std::string::npos);
  EXPECT_EQ(occurrences(dom.substr(fig, dom.find("</svg>", fig) - fig), "<rect"), 2u);  // a bar per method
}

TEST(CompareSweep, RansacInlierDistanceOverThePublishedRange) {
  // The papers' 30-65 mm, in 5 mm steps: eight methods from one command.
  check_sweep({"ransac", "--last 29 --selectors consecutive", "ransac-threshold=0.03:0.065:0.005",
               {"0.03", "0.035", "0.04", "0.045", "0.05", "0.055", "0.06", "0.065"}, "ransac_threshold_m"});
}

TEST(CompareSweep, PointBudgetOfPointToPlaneIcp) {
  check_sweep({"points", "--last 14 --selectors consecutive --run-option --estimator --run-option plane-icp",
               "dense-points=1000:5000:2000", {"1000", "3000", "5000"}, "dense_points"});
}

TEST(CompareSweep, LoopCandidateSpacingWithTheBackEnd) {
  check_sweep({"loops", "--last 59 --selectors ifs", "loop-every=20:40:20", {"20", "40"}, "loop_every"});
}

TEST(CompareSweep, BadSweepsAreUsageErrors) {
  const fs::path out = scratch("compare-sweep-bad");
  const struct {
    std::string sweep, says;
  } cases[] = {
      {"ransac-threshold", "OPTION=FROM:TO:STEP"},
      {"ransac-threshold=0.03:0.06", "FROM:TO:STEP"},
      {"ransac-threshold=0.06:0.03:0.01", "TO is below FROM"},
      {"ransac-threshold=0.03:0.06:0", "STEP must be above 0"},
      {"ransac-threshold=0.03:x:0.01", "'x' is not a number"},
      {"ransac-threshold=0:1000:1", "more than 100 values"},
      {"window=10:20:2.5", "whole numbers"},
      {"no-such-option=1:2:1", "no option --no-such-option"},
      {"quiet=1:2:1", "a flag"},
      {"selector=1:2:1", "not a numeric option"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.sweep);
    const CliResult r = run_ifs("compare " + q(data("7scenes-seq")) + " --last 9 --sweep " + c.sweep + " --out " + q(out / "out"));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  }
  // A method that sets the swept option itself would run with two values: refused.
  const CliResult r = run_ifs("compare " + q(data("7scenes-seq")) + " --last 9 --run-option --window --run-option 5 "
                              "--sweep window=10:20:10 --out " + q(out / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("already sets --window"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "out" / "runs"));
}

}  // namespace
}  // namespace ifs::test
