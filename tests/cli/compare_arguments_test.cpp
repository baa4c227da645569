// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs compare` and its arguments (the reliability issue's defects 2, 3 and 4): every method's
// `ifs run` arguments are checked before any run (a bad --selectors / --features /
// --run-option / plan is exit 2 and no run folder); inputs of the same folder name get run
// folders and labels of their own; SIGTERM stops the runs with compare.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.hpp"

namespace ifs::test {
namespace {

namespace fs = std::filesystem;

TEST(CompareArguments, BadMethodArgumentsAreRejectedBeforeAnyRun) {
  const fs::path out = scratch("compare-bad-args");
  const fs::path plan = out / "plan.json";
  std::ofstream(plan) << R"({"methods": [{"name": "ok", "args": []}, {"name": "typo", "args": ["--windw", "10"]}]})";
  std::ofstream(out / "twice.json") << R"({"methods": [{"name": "a", "args": []}, {"name": "a", "args": ["--window", "10"]}]})";
  const std::string in = q(data("7scenes-seq")) + " --last 9 ";
  const struct {
    std::string args, says;
  } cases[] = {
      {"--selectors ifs,bogus", "bogus"},
      {"--features orb,nonsuch", "nonsuch"},
      {"--run-option --window --run-option -1", "--window"},
      {"--run-option --no-such-flag", "--no-such-flag"},
      {"--run-option --dense --run-option icp", "--dense applies only with --estimator hybrid"},
      {"--plan " + q(plan), "method 'typo'"},
      {"--plan " + q(out / "twice.json"), "method 'a' is named twice"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const fs::path o = out / ("out" + std::to_string(k++));
    const CliResult r = run_ifs("compare " + in + c.args + " --out " + q(o), 120);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("ifs: error: ", 0), 0u) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(o / "runs")) << c.args << ": runs were started";
  }
}

TEST(CompareArguments, InputsOfTheSameFolderNameKeepTheirOwnRunsAndLabels) {
  // Two inputs named seq-01 (as 7-Scenes' chess/seq-01 and fire/seq-01): links to the same frames.
  const fs::path out = scratch("compare-same-names");
  for (const char* scene : {"chess", "fire"}) {
    fs::create_directories(out / scene);
    fs::create_symlink(fs::absolute(data("7scenes-seq")), out / scene / "seq-01");
  }
  const CliResult r = run_ifs("compare " + q(out / "chess" / "seq-01") + " " + q(out / "fire" / "seq-01") +
                                  " --last 19 --stride 2 --selectors consecutive --models none --out " + q(out / "o"),
                              300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "o" / "results.json"));
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["input_name"], "chess/seq-01");
  EXPECT_EQ(j[1]["input_name"], "fire/seq-01");
  for (const char* d : {"chess_seq-01", "fire_seq-01"})
    EXPECT_TRUE(fs::exists(out / "o" / "runs" / d / "consecutive" / "trajectory.tum")) << d;
  const std::string md = slurp(out / "o" / "results.md");
  EXPECT_NE(md.find("| chess/seq-01 | consecutive |"), std::string::npos) << md;
  EXPECT_NE(md.find("| fire/seq-01 | consecutive |"), std::string::npos) << md;
}

// Processes whose command line mentions `needle` (other than this one).
int processes_mentioning(const std::string& needle) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos || std::stoi(name) == ::getpid()) continue;
    std::string cmd = slurp(e.path() / "cmdline");
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    n += cmd.find(needle) != std::string::npos;
  }
  return n;
}

// SIGTERM to `ifs compare` reaches its running `ifs run` (which kept writing into the output
// folder, orphaned, before): the parent stops it, says what was interrupted, exits 128 + 15.
// (The reliability issue's defect 4.)
TEST(CompareSignals, SigtermStopsTheRunsAndSaysWhatWasInterrupted) {
  const std::filesystem::path out = scratch("compare-sigterm");
  const std::filesystem::path o = out / "o", err = out / "compare.err";
  const std::string outs = o.string();
  const pid_t pid = spawn_ifs({"compare", data("7scenes-seq").string(), "--selectors", "ifs,consecutive", "--models", "none",
                               "--out", outs},
                              err);
  ASSERT_GT(pid, 0);
  const auto started = std::filesystem::path(o / "runs" / "7scenes-seq" / "ifs" / "run.err");
  for (int i = 0; i < 600 && !std::filesystem::exists(started); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(std::filesystem::exists(started)) << "the first run never started";
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_GE(processes_mentioning(outs), 2) << "compare and its run";
  ::kill(pid, SIGTERM);
  EXPECT_EQ(wait_for_exit(pid, 30), 128 + SIGTERM) << "compare did not end as interrupted within 30 s of SIGTERM";
  const std::string e = slurp(err);
  EXPECT_NE(e.find("ifs: error: interrupted by SIGTERM: 1 run(s) stopped (7scenes-seq / ifs), 1 not started"),
            std::string::npos)
      << e;
  EXPECT_EQ(processes_mentioning(outs), 0) << "a run outlived compare";
  EXPECT_FALSE(std::filesystem::exists(o / "results.md"));
}

}  // namespace
}  // namespace ifs::test
