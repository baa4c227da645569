// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The CLI's contract under hostile use (the reliability issue's defects 1, 5, 6, 7, 8 and 10):
// every argument error exits 2 with "ifs: error: " naming the option and a readable reason,
// before any frame is read; negative values of unsigned options are refused, not wrapped;
// absurd values are refused; a frame range that selects nothing and options that do not apply
// are errors. A failed write exits 1 naming the file. A reused output folder keeps no output of
// an earlier run.
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.hpp"
#include "test_data.hpp"

namespace ifs::test {
namespace {

namespace fs = std::filesystem;

/// `ifs ARGS` must fail with exit 2, stderr starting "ifs: error: " and naming `option`, in a
/// message a person can read (no 309-digit bound), and nothing written to `out`.
void expect_usage_error(const std::string& args, const std::string& option, const fs::path& out = {}) {
  const CliResult r = run_ifs(args, 120);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  EXPECT_EQ(r.err.rfind("ifs: error: ", 0), 0u) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(option), std::string::npos) << args << "\n" << r.err;
  EXPECT_LT(r.err.size(), 400u) << args << "\n" << r.err;
  if (!out.empty()) {
    EXPECT_FALSE(fs::exists(out / "trajectory.tum")) << args << ": ran anyway";
  }
}

TEST(ArgumentErrors, ExitTwoWithThePrefixAndAReadableReason) {
  const fs::path out = fs::path(IFS_TEST_BINARY_DIR) / "argument-errors";
  fs::remove_all(out);
  const std::string run = "run " + q(data("7scenes-seq")) + " --no-map --out " + q(out) + " ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--window -1", "--window"},              // wrapped to 2^64 - 1 before
      {"--window 0", "--window"},
      {"--last -1", "--last"},                  // the parser's own exit 114 before
      {"--first -1", "--first"},
      {"--stride -2", "--stride"},
      {"--ransac-threshold 1e400", "--ransac-threshold"},  // a 309-digit bound before
      {"--ransac-threshold nan", "--ransac-threshold"},
      {"--max-features -3", "--max-features"},
      {"--ratio 2", "--ratio"},                 // accepted before
      {"--ratio 0", "--ratio"},
      {"--min-inliers -5", "--min-inliers"},    // accepted before
      {"--voxel 1e-300", "--voxel"},            // a one-point map before
      {"--fps 1e300", "--fps"},                 // every timestamp 0 before
      {"--threads -1", "--threads"},
      {"--window 3.5", "--window"},
      {"--no-such-option", "--no-such-option"},
      {"--keyframes list.txt", "--keyframes"},  // ignored without --selector manual before
      {"--selector-stride 4", "--selector-stride"},
      {"--klt-mode direct", "--klt-mode"},
      {"--dense icp", "--dense"},
  };
  for (const auto& [args, option] : cases) expect_usage_error(run + args, option, out);
  // A missing required argument too.
  expect_usage_error("run " + q(data("7scenes-seq")), "--out");
}

TEST(ArgumentErrors, EvalRefusesANegativeAssociationWindow) {
  // "-1" was the internal "unset": silently the default before.
  const fs::path t = data("tum-trajectories");
  const std::string gt = q(t / "freiburg1_xyz-groundtruth.txt");
  expect_usage_error("eval ape " + gt + " " + gt + " --max-diff -1", "--max-diff");
  expect_usage_error("eval ape " + gt + " " + gt + " --fps 0", "--fps");
  // Duplicated stamps (the TUM list reader refuses them; eval took them): the estimate's doubled
  // the pairs, the ground truth's conflicting ones were silently dropped.
  const fs::path dir = scratch("eval-duplicates");
  std::ofstream(dir / "dup.txt") << "1.0 0 0 0 0 0 0 1\n1.0 0.1 0 0 0 0 0 1\n2.0 0 0 0 0 0 0 1\n";
  expect_usage_error("eval ape " + gt + " " + q(dir / "dup.txt"), "dup.txt: timestamp 1.000000 appears twice");
  expect_usage_error("eval rpe " + q(dir / "dup.txt") + " " + gt, "dup.txt: timestamp 1.000000 appears twice");
}

TEST(ArgumentErrors, ARangeThatSelectsNoFrameIsAnError) {
  // `ifs info --first 100` on fewer frames reported 0 frames and exit 0 before; `ifs run`
  // blamed the features.
  const fs::path out = fs::path(IFS_TEST_BINARY_DIR) / "argument-errors-range";
  fs::remove_all(out);
  expect_usage_error("info " + q(data("7scenes-seq")) + " --first 5000", "--first 5000 is past the last frame");
  expect_usage_error("run " + q(data("7scenes-seq")) + " --no-map --first 5000 --out " + q(out), "--first 5000", out);
}

TEST(ArgumentErrors, HelpAndVersionStillSucceed) {
  for (const char* args : {"--help", "--version", "run --help", "eval ape --help", "compare --help"}) {
    const CliResult r = run_ifs(args, 60);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    EXPECT_FALSE(r.out.empty()) << args;
  }
}

// `ifs ARGS --out OUT` with OUT/FILE a link to /dev/full (a full disk): exit 1 and an error
// naming OUT/FILE, never "wrote" and 0.
void expect_full_disk_error(const std::string& args, const std::string& file) {
  const fs::path out = scratch("write-errors-" + file);
  fs::create_symlink("/dev/full", out / file);
  const CliResult r = run_ifs(args + " --out " + q(out), 300);
  EXPECT_EQ(r.exit_code, 1) << args << ", " << file << "\n" << r.err;
  EXPECT_NE(r.err.find("ifs: error: " + (out / file).string() + ": write failed"), std::string::npos)
      << args << ", " << file << "\n" << r.err;
}

TEST(WriteErrors, EveryOutputOfRunIsCheckedAndNamed) {
  for (const std::string file : {"trajectory.tum", "keyframes.txt", "frames.csv", "frames.tum", "windows.csv", "matrix.csv",
                                 "run.json", "map.ply"})
    expect_full_disk_error("run " + q(data("7scenes-seq")) + " --last 19 --full-matrix" +
                               (file == "map.ply" ? " --model cloud" : " --no-map"),
                           file);
}

TEST(WriteErrors, AFailedWriteToStdoutIsAnError) {
  const std::string cmd = "'" + std::string(IFS_CLI_PATH) + "' info " + q(data("7scenes-seq")) + " --json >/dev/full 2>/dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
}

TEST(WriteErrors, CompareChecksItsTables) {
  for (const char* file : {"results.md", "results.csv", "results.json", "report.html"})
    expect_full_disk_error("compare " + q(data("7scenes-seq")) + " --last 9 --selectors consecutive --models none", file);
}

// A reused --out folder (the reliability issue's defect 6): outputs of ifs's own names that the
// new run does not write are cleared (map.ply after --no-map, matrix.csv without --full-matrix,
// the back-end's after --no-backend), other files stay, and run.json lists what the run wrote.
TEST(StaleOutputs, AReusedFolderKeepsNoOutputOfAnEarlierRun) {
  const fs::path out = scratch("stale-outputs");
  const std::string run = "run " + q(data("7scenes-seq")) + " --last 19 --quiet --out " + q(out);
  ASSERT_EQ(run_ifs(run + " --model cloud --full-matrix").exit_code, 0);
  for (const char* f : {"map.ply", "matrix.csv", "loops.csv", "odometry.tum", "graph.g2o"})
    ASSERT_TRUE(fs::exists(out / f)) << f;
  { std::ofstream(out / "notes.txt") << "mine\n"; }
  fs::create_directories(out / "mine");
  const CliResult r = run_ifs(run + " --no-map --no-backend");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"map.ply", "matrix.csv", "loops.csv", "odometry.tum", "graph.g2o"})
    EXPECT_FALSE(fs::exists(out / f)) << f << " of the earlier run is still there";
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_TRUE(fs::is_directory(out / "mine"));
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "run.json"));
  const std::vector<std::string> files = j["files"];
  EXPECT_EQ(files, (std::vector<std::string>{"trajectory.tum", "keyframes.txt", "frames.csv", "frames.tum", "windows.csv",
                                            "run.json"}));
  for (const auto& f : files) EXPECT_TRUE(fs::exists(out / f)) << f;
  // And the other way: the earlier run's files are written again when asked for.
  ASSERT_EQ(run_ifs(run + " --model mesh").exit_code, 0);
  const nlohmann::json k = nlohmann::json::parse(slurp(out / "run.json"));
  const std::vector<std::string> again = k["files"];
  EXPECT_NE(std::find(again.begin(), again.end(), "mesh.ply"), again.end());
  EXPECT_NE(std::find(again.begin(), again.end(), "graph.g2o"), again.end());
  for (const auto& f : again) EXPECT_TRUE(fs::exists(out / f)) << f;
}

// Inputs that are not what they claim (defects 10 and 11): a device or a FIFO where a file is
// expected is refused at once (it blocked, or read until memory ran out, before); a folder or a
// symlink loop where an image should be says so (it was "does not exist"); a huge field is not
// echoed whole; an option's error names that option.
TEST(HostileInputs, DevicesFifosFoldersAndLoopsAreNamedForWhatTheyAre) {
  const fs::path dir = scratch("hostile-inputs");
  const std::string seq = q(data("7scenes-seq"));
  expect_usage_error("run " + seq + " --no-map --selector manual --keyframes /dev/zero --out " + q(dir / "o"),
                     "/dev/zero: not a regular file");
  ASSERT_EQ(::mkfifo((dir / "x.oni").c_str(), 0644), 0);
  expect_usage_error("info " + q(dir / "x.oni"), "x.oni: not a regular file");
  expect_usage_error("run " + seq + " --no-map --color-intrinsics 1,2,3 --out " + q(dir / "o"), "--color-intrinsics '1,2,3'");

  // A TUM folder whose lists name a folder, a symlink loop and carry a 1 MB timestamp.
  auto tum = [&](const std::string& name, const std::string& rgb_line) {
    const fs::path t = dir / name;
    fs::create_directories(t / "rgb");
    std::ofstream(t / "rgb.txt") << rgb_line << "\n";
    std::ofstream(t / "depth.txt") << "1.0 rgb/a.png\n";
    std::ofstream(t / "rgb" / "a.png") << "x";
    return t;
  };
  const fs::path folder = tum("folder", "1.0 rgb/sub");
  fs::create_directories(folder / "rgb" / "sub");
  expect_usage_error("info " + q(folder), "image 'rgb/sub' is a folder, not a file");
  const fs::path loop = tum("loop", "1.0 rgb/loop.png");
  fs::create_symlink("loop.png", loop / "rgb" / "loop.png");
  expect_usage_error("info " + q(loop), "image 'rgb/loop.png' cannot be accessed");
  const fs::path huge = tum("huge", "1.0 rgb/a.png\n" + std::string(1 << 20, '9') + "x rgb/a.png");
  expect_usage_error("info " + q(huge), "timestamp is not a number");  // and under 400 characters
}

// Defect 9: the ground-truth path is that of the frames used (the whole sequence's 7.42 m was
// reported for --last 299 before), the intrinsics assumed are recorded, and an ATE that cannot
// be computed is said, not left out.
TEST(RunContext, TheGroundTruthPathIsThatOfTheFramesUsedAndAMissingAteIsSaid) {
  const fs::path out = scratch("run-context");
  const CliResult part = run_ifs("run " + q(data("7scenes-seq")) + " --last 299 --no-map --no-backend --out " + q(out / "p"), 300);
  ASSERT_EQ(part.exit_code, 0) << part.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "p" / "run.json"));
  const double path = j["ground_truth_path_m"];
  EXPECT_GT(path, 0.5);
  EXPECT_LT(path, 4.0) << "the path of frames 0-299, not the sequence's 7.42 m";
  // The cameras the run assumed (7-Scenes' defaults here: none were given) are on record.
  EXPECT_EQ(j["intrinsics"]["depth"]["fx"], 585.0);
  EXPECT_EQ(j["intrinsics"]["depth"]["width"], 640);
  EXPECT_EQ(j["intrinsics"]["color"]["fx"], 525.0);
  EXPECT_TRUE(j["notes"].empty()) << j["notes"];  // 7scenes-seq has its camera-intrinsics.txt
  // A 7-Scenes folder without it, and with a gap in its numbering: both said, and on record.
  const fs::path bare = out / "bare";
  fs::create_directories(bare);
  for (const char* n : {"000000", "000001", "000002", "000100", "000101"})
    for (const char* kind : {".color.jpg", ".depth.png", ".pose.txt"})
      fs::create_symlink(fs::absolute(data("7scenes-seq")) / (std::string("frame-") + n + kind),
                         bare / (std::string("frame-") + n + kind));
  const CliResult b = run_ifs("run " + q(bare) + " --no-map --no-backend --out " + q(out / "b"), 300);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(b.err.find("ifs: note: no intrinsics given or found (camera-intrinsics.txt): the 7-Scenes depth camera's "
                       "fx 585"),
            std::string::npos)
      << b.err;
  EXPECT_NE(b.err.find("ifs: note: frame numbers jump from 2 to 100 (97 frames missing)"), std::string::npos) << b.err;
  const nlohmann::json bj = nlohmann::json::parse(slurp(out / "b" / "run.json"));
  EXPECT_EQ(bj["notes"].size(), 2u) << bj["notes"];
  // Two frames: one keyframe pair at most, no ATE; the run says why.
  const CliResult two = run_ifs("run " + q(data("7scenes-seq")) + " --last 1 --no-map --no-backend --out " + q(out / "t"), 300);
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(two.out.find("ATE not computed: fewer than 3 keyframes"), std::string::npos) << two.out;
}

// Files under `dir` whose name ends in ".partial".
int partial_files(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    n += e.path().string().size() > 8 && e.path().string().rfind(".partial") == e.path().string().size() - 8;
  return n;
}

// Interrupt safety: SIGINT or SIGTERM during `ifs run` stops it at the next frame, writes
// nothing, and leaves no run.json (an earlier run's is removed when the run starts: run.json
// marks a finished run), no .partial file, and exits 128 + the signal naming it.
TEST(Interrupts, RunStopsWritesNothingAndLeavesNoMarkOfAFinishedRun) {
  const fs::path out = scratch("interrupt-run");
  ASSERT_EQ(run_ifs("run " + q(data("7scenes-seq")) + " --last 19 --no-map --quiet --out " + q(out / "o")).exit_code, 0);
  ASSERT_TRUE(fs::exists(out / "o" / "run.json"));
  for (int sig : {SIGINT, SIGTERM}) {
    const pid_t pid = spawn_ifs({"run", data("7scenes-seq").string(), "--no-map", "--out", (out / "o").string()}, out / "err");
    ASSERT_GT(pid, 0);
    ::usleep(1500000);  // well into the 1000 frames (about 6 s), before the outputs
    ::kill(pid, sig);
    EXPECT_EQ(wait_for_exit(pid, 30), 128 + sig);
    const std::string e = slurp(out / "err");
    EXPECT_NE(e.find(std::string("ifs: error: interrupted by ") + (sig == SIGINT ? "SIGINT" : "SIGTERM") + " after "),
              std::string::npos)
        << e;
    EXPECT_FALSE(fs::exists(out / "o" / "run.json")) << "an interrupted run looks finished";
    EXPECT_EQ(partial_files(out), 0);
  }
}

TEST(Interrupts, ConvertLeavesNeitherTheTargetNorItsPartialFile) {
  const fs::path out = scratch("interrupt-convert");
  const pid_t pid = spawn_ifs({"convert", data("7scenes-seq").string(), (out / "x.oni").string()}, out / "err");
  ASSERT_GT(pid, 0);
  ::usleep(1500000);
  ::kill(pid, SIGTERM);
  const int code = wait_for_exit(pid, 30);
  if (code == 0) GTEST_SKIP() << "the conversion finished within 1.5 s";
  EXPECT_EQ(code, 128 + SIGTERM) << slurp(out / "err");
  EXPECT_NE(slurp(out / "err").find("interrupted by SIGTERM after"), std::string::npos) << slurp(out / "err");
  EXPECT_FALSE(fs::exists(out / "x.oni"));
  EXPECT_EQ(partial_files(out), 0);
}

}  // namespace
}  // namespace ifs::test
