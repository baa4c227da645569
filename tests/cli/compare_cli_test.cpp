// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs compare`: the tables, a failing method that does not stop the others, and the HTML
// report rendered in headless Chromium.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <algorithm>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli/cli_runner.hpp"

namespace ifs::test {
namespace {

namespace fs = std::filesystem;

std::string chromium() {
  for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (fs::exists(c)) return c;
  return "";
}

class CompareCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new fs::path(scratch("compare"));
    const fs::path plan = *out_ / "plan.json";
    std::ofstream(plan) << R"({"methods": [
      {"name": "ifs", "args": ["--selector", "ifs"]},
      {"name": "consecutive", "args": ["--selector", "consecutive"]},
      {"name": "broken", "args": ["--selector", "manual", "--keyframes", "/nonexistent/list.txt"]}]})";
    result_ = new CliResult(run_ifs("compare " + q(data("7scenes-seq")) + " --last 59 --stride 2 --plan " + q(plan) +
                                    " --out " + q(*out_ / "out")));
  }
  static void TearDownTestSuite() {
    delete out_;
    delete result_;
  }
  static fs::path* out_;
  static CliResult* result_;
};
fs::path* CompareCli::out_ = nullptr;
CliResult* CompareCli::result_ = nullptr;

TEST_F(CompareCli, WritesTheTablesAndReportsTheFailingMethod) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  EXPECT_NE(result_->out.find("3 runs (1 failed)"), std::string::npos) << result_->out;
  const fs::path o = *out_ / "out";
  std::ifstream js(o / "results.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[0]["method"], "ifs");
  EXPECT_TRUE(j[0]["ok"]);
  EXPECT_EQ(j[0]["counts"]["frames"], 30);  // identical frames for every method: --last 59 --stride 2
  EXPECT_EQ(j[1]["counts"]["frames"], 30);
  EXPECT_EQ(j[1]["counts"]["keyframes"], 30);  // consecutive registers every frame
  EXPECT_LT(double(j[0]["ate_rmse_m"]), 0.05);
  EXPECT_GT(double(j[0]["peak_rss_mb"]), 10.0);
  EXPECT_GT(double(j[0]["cpu_s"]), 0.0);
  EXPECT_FALSE(j[2]["ok"]);
  EXPECT_NE(std::string(j[2]["error"]).find("/nonexistent/list.txt"), std::string::npos) << j[2]["error"];
  const std::string md = slurp(o / "results.md");
  EXPECT_NE(md.find("| 7scenes-seq | consecutive |"), std::string::npos) << md;
  EXPECT_NE(md.find("failed: "), std::string::npos);
  const std::string csv = slurp(o / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
}

TEST_F(CompareCli, ReportRendersInHeadlessChromium) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const std::string browser = chromium();
  ASSERT_FALSE(browser.empty()) << "headless Chromium is needed (apt-get install chromium)";
  const fs::path report = *out_ / "out" / "report.html";
  ASSERT_TRUE(fs::exists(report));
  // The issue's flags, plus a profile of our own and no /dev/shm (small in containers).
  const std::string flags = " --headless --no-sandbox --disable-gpu --disable-background-networking "
                            "--disable-dev-shm-usage --user-data-dir='" + (*out_ / "chromium-profile").string() + "' ";
  const fs::path dom = *out_ / "dom.html", png = *out_ / "report.png";
  const std::string url = "file://" + fs::absolute(report).string();
  ASSERT_EQ(std::system(("timeout 120 " + browser + flags + "--dump-dom '" + url + "' > '" + dom.string() +
                         "' 2>/dev/null").c_str()),
            0);
  const std::string html = slurp(dom);
  // The rendered page holds the tables and the plots: trajectories, 3D view, error, the IFS
  // histograms and inliers over time, each an SVG with drawn series.
  EXPECT_NE(html.find("id=\"results\""), std::string::npos);
  EXPECT_NE(html.find("id=\"times\""), std::string::npos);
  std::size_t plots = 0;
  for (std::size_t at = html.find("class=\"ifs-plot\""); at != std::string::npos; at = html.find("class=\"ifs-plot\"", at + 1))
    ++plots;
  EXPECT_GE(plots, 5u);
  EXPECT_NE(html.find("class=\"series\""), std::string::npos);
  EXPECT_NE(html.find("class=\"bar\""), std::string::npos);
  ASSERT_EQ(std::system(("timeout 120 " + browser + flags + "--window-size=1100,1600 --screenshot='" + png.string() +
                         "' '" + url + "' >/dev/null 2>&1").c_str()),
            0);
  const cv::Mat shot = cv::imread(png.string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(shot.empty());
  cv::Scalar mean, stddev;
  cv::meanStdDev(shot, mean, stddev);
  EXPECT_GT(stddev[0], 10.0) << "the screenshot is blank";
  EXPECT_LT(cv::countNonZero(shot > 250), shot.total() * 0.97) << "the screenshot is (almost) all white";
}

}  // namespace
}  // namespace ifs::test

namespace ifs::test {
namespace {

TEST(DemoCli, GeneratesAHallwayTrialRunsTheSelectorsAndWritesTheReport) {
  const std::filesystem::path out = scratch("demo");
  const CliResult r = run_ifs("demo --trials medium1 --length 3 --selectors ifs,consecutive --out " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("report: "), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out / "hallway" / "medium1-3m" / "groundtruth.txt"));
  EXPECT_TRUE(std::filesystem::exists(out / "report" / "report.html"));
  std::ifstream js(out / "report" / "results.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_TRUE(j[0]["ok"]) << j[0]["error"];
  EXPECT_TRUE(j[0]["coverage"].is_number());
  ASSERT_TRUE(j[0]["consistent_coverage"].is_number());
  EXPECT_GE(j[0]["consistent_coverage"].get<double>(), 0.0);
  EXPECT_LE(j[0]["consistent_coverage"].get<double>(), j[0]["coverage"].get<double>() + 1e-9);
}

}  // namespace
}  // namespace ifs::test
