// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs compare`: the tables, a failing method that does not stop the others, and the HTML
// report rendered in headless Chromium.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli/cli_runner.hpp"

namespace ifs::test {
namespace {

namespace fs = std::filesystem;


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
  // The tables are written, and the failed run makes the exit status 3 (it was 0).
  ASSERT_EQ(result_->exit_code, 3) << result_->err;
  EXPECT_NE(result_->out.find("3 runs (1 failed)"), std::string::npos) << result_->out;
  EXPECT_NE(result_->err.find("ifs: error: 1 of 3 runs failed"), std::string::npos) << result_->err;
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
  ASSERT_EQ(result_->exit_code, 3) << result_->err;  // the "broken" method fails
  const std::string browser = chromium_path();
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

// ---- the report's model views -------------------------------------------------------------

std::vector<unsigned char> unbase64(const std::string& s) {
  std::vector<unsigned char> out;
  unsigned v = 0;
  int bits = 0;
  for (char c : s) {
    const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* at = c ? std::strchr(k, c) : nullptr;
    if (!at) break;
    v = v << 6 | unsigned(at - k), bits += 6;
    if (bits >= 8) bits -= 8, out.push_back(static_cast<unsigned char>(v >> bits & 0xff));
  }
  return out;
}

// The static pictures of the models in report.html, decoded.
std::vector<cv::Mat> model_pictures(const std::string& html) {
  std::vector<cv::Mat> out;
  const std::string tag = "class=\"ifs-model-view\"", src = "src=\"data:image/png;base64,";
  for (std::size_t at = html.find(tag); at != std::string::npos; at = html.find(tag, at + 1)) {
    const std::size_t b = html.find(src, at) + src.size(), e = html.find('"', b);
    out.push_back(cv::imdecode(unbase64(html.substr(b, e - b)), cv::IMREAD_COLOR));
  }
  return out;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Loads `report` in headless Chromium with software WebGL (SwiftShader) and returns the DOM
// after the page's scripts ran.
std::string rendered_dom_with_webgl(const std::string& browser, const fs::path& report, const fs::path& scratch_dir) {
  const std::string flags = " --headless --no-sandbox --use-gl=angle --use-angle=swiftshader --enable-unsafe-swiftshader "
                            "--disable-background-networking --disable-dev-shm-usage --virtual-time-budget=10000 "
                            "--user-data-dir='" + (scratch_dir / "chromium-profile-models").string() + "' ";
  const fs::path dom = scratch_dir / "models-dom.html";
  const std::string cmd = "timeout 120 " + browser + flags + "--dump-dom 'file://" + fs::absolute(report).string() +
                          "' > '" + dom.string() + "' 2>/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return slurp(dom);
}

TEST_F(CompareCli, ModelViewsRenderInHeadlessChromium) {
  ASSERT_EQ(result_->exit_code, 3) << result_->err;  // the "broken" method fails
  const fs::path o = *out_ / "out";
  // --models ifs (the default): the IFS run fused its mesh, the baseline did not.
  ASSERT_TRUE(fs::exists(o / "runs" / "7scenes-seq" / "ifs" / "mesh.ply"));
  EXPECT_FALSE(fs::exists(o / "runs" / "7scenes-seq" / "consecutive" / "mesh.ply"));
  const std::string html = slurp(o / "report.html");
  EXPECT_NE(html.find("<h3>Models</h3>"), std::string::npos);
  EXPECT_NE(html.find("mesh.ply: "), std::string::npos);
  // Three pictures of the one model: not blank, the model drawn (grey-to-coloured shading) and
  // the estimated trajectory over it (its red, 214 39 40).
  const std::vector<cv::Mat> pictures = model_pictures(html);
  ASSERT_EQ(pictures.size(), 3u);
  for (const cv::Mat& p : pictures) {
    ASSERT_FALSE(p.empty());
    EXPECT_EQ(p.cols, 480);
    cv::Mat gray;
    cv::cvtColor(p, gray, cv::COLOR_BGR2GRAY);
    EXPECT_GT(cv::countNonZero(gray < 240), int(p.total() / 20)) << "the model covers under 5 % of the picture";
    cv::Mat red;
    cv::inRange(p, cv::Scalar(20, 20, 190), cv::Scalar(60, 60, 235), red);
    EXPECT_GT(cv::countNonZero(red), 30) << "no trajectory drawn";
  }
  const std::string browser = chromium_path();
  ASSERT_FALSE(browser.empty()) << "headless Chromium is needed (apt-get install chromium)";
  const std::string dom = rendered_dom_with_webgl(browser, o / "report.html", *out_);
  // The browser decoded every picture, and the viewer (three.js, WebGL in SwiftShader) drew the
  // model: its canvas counts the pixels that differ from the background after the first frame.
  EXPECT_EQ(count_of(dom, "data-decoded=\"480x360\""), 3u);
  ASSERT_EQ(html.find("three.min.js not found"), std::string::npos)
      << "the viewer library is missing: run scripts/setup.sh (npm install three)";
  const std::string mark = "data-nonblank-pixels=\"";
  const std::size_t at = dom.find(mark);
  ASSERT_NE(at, std::string::npos) << "the viewer did not render";
  const long nonblank = std::stol(dom.substr(at + mark.size()));
  EXPECT_GT(nonblank, 720L * 480L / 20) << "the viewer's canvas is (almost) blank";
  EXPECT_EQ(dom.find("data-error="), std::string::npos);
}

TEST(CompareModels, WithoutTheViewerLibraryTheReportSaysSoAndKeepsThePictures) {
  const fs::path out = scratch("compare-no-viewer");
  const fs::path plan = out / "plan.json";
  std::ofstream(plan) << R"({"methods": [{"name": "ifs", "args": ["--selector", "ifs"]},
                                          {"name": "ifs-no-model", "args": ["--selector", "ifs", "--model", "none"]}]})";
  const CliResult r = run_ifs("compare " + q(data("7scenes-seq")) + " --last 19 --stride 2 --plan " + q(plan) +
                              " --out " + q(out / "out"), 600, "IFS_VIEWER_JS=/nonexistent/three.min.js");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = slurp(out / "out" / "report.html");
  EXPECT_NE(html.find("interactive viewer unavailable: three.min.js not found; run scripts/setup.sh"),
            std::string::npos);
  EXPECT_EQ(html.find("<canvas"), std::string::npos);
  EXPECT_EQ(html.find("function ifsViewer"), std::string::npos);
  EXPECT_EQ(model_pictures(html).size(), 3u);  // the first run's; the second has none
  EXPECT_NE(html.find("no model (the run wrote neither mesh.ply nor map.ply)"), std::string::npos);
}

// -j 3: the three runs at once, each its own process; the rows, their order and their figures
// are those of one run at a time (bar the times), and the tables say how the runs ran.
TEST(CompareJobs, RunsAtOnceGiveTheSameRowsAndTheTablesSaySo) {
  const fs::path out = scratch("compare-jobs");
  const fs::path plan = out / "plan.json";
  std::ofstream(plan) << R"({"methods": [
      {"name": "ifs", "args": ["--selector", "ifs"]},
      {"name": "consecutive", "args": ["--selector", "consecutive"]},
      {"name": "broken", "args": ["--selector", "manual", "--keyframes", "/nonexistent/list.txt"]}]})";
  nlohmann::json j[2];
  for (int k = 0; k < 2; ++k) {
    const std::string jobs = k == 0 ? "1" : "3";
    const fs::path o = out / ("j" + jobs);
    const CliResult r = run_ifs("compare " + q(data("7scenes-seq")) + " --last 39 --stride 2 --models none --plan " +
                                q(plan) + " -j " + jobs + " --out " + q(o));
    ASSERT_EQ(r.exit_code, 3) << r.err;  // the "broken" method fails
    j[k] = nlohmann::json::parse(slurp(o / "results.json"));
    const std::string md = slurp(o / "results.md");
    EXPECT_EQ(md.find("at a time") != std::string::npos, k == 1) << md;
  }
  ASSERT_EQ(j[0].size(), 3u);
  ASSERT_EQ(j[1].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(j[0][i]["method"], j[1][i]["method"]);
    EXPECT_EQ(j[0][i]["ok"], j[1][i]["ok"]);
    EXPECT_EQ(j[0][i]["error"], j[1][i]["error"]);
    EXPECT_EQ(j[0][i]["ate_rmse_m"], j[1][i]["ate_rmse_m"]);
    EXPECT_EQ(j[0][i]["counts"], j[1][i]["counts"]);
  }
  EXPECT_TRUE(j[1][0]["ok"]);
  EXPECT_FALSE(j[1][2]["ok"]);
  EXPECT_EQ(slurp(out / "j1" / "runs" / "7scenes-seq" / "ifs" / "trajectory.tum"),
            slurp(out / "j3" / "runs" / "7scenes-seq" / "ifs" / "trajectory.tum"));
  EXPECT_NE(run_ifs("compare " + q(data("7scenes-seq")) + " -j 0 --out " + q(out / "j0")).exit_code, 0);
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
  // The IFS run's model, listed and shown in the report.
  const std::filesystem::path mesh = out / "report" / "runs" / "medium1-3m" / "ifs" / "mesh.ply";
  EXPECT_TRUE(std::filesystem::exists(mesh));
  EXPECT_NE(r.out.find("model: " + std::filesystem::absolute(mesh).string()), std::string::npos) << r.out;
  const std::string report = slurp(out / "report" / "report.html");
  EXPECT_NE(report.find("class=\"ifs-model-view\""), std::string::npos);
  std::ifstream js(out / "report" / "results.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  ASSERT_EQ(j.size(), 3u);  // ifs, consecutive and the human-assisted row (ifs pick's imitated list)
  EXPECT_EQ(j[2]["method"], "human-assisted (imitated: sharpest frame per gait half-cycle)");
  EXPECT_TRUE(j[2]["ok"]) << j[2]["error"];
  EXPECT_TRUE(std::filesystem::exists(out / "picks" / "medium1-3m" / "picked.txt"));
  EXPECT_NE(slurp(out / "report" / "results.md").find("human-assisted (imitated: "), std::string::npos);
  EXPECT_TRUE(j[0]["ok"]) << j[0]["error"];
  EXPECT_TRUE(j[0]["coverage"].is_number());
  ASSERT_TRUE(j[0]["consistent_coverage"].is_number());
  EXPECT_GE(j[0]["consistent_coverage"].get<double>(), 0.0);
  EXPECT_LE(j[0]["consistent_coverage"].get<double>(), j[0]["coverage"].get<double>() + 1e-9);
}

}  // namespace
}  // namespace ifs::test
