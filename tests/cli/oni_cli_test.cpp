// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs info`, `ifs convert` and `ifs record` with .oni files, good and bad.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli/cli_runner.hpp"
#include "test_data.hpp"

namespace ifs::test {
namespace {

namespace fs = std::filesystem;


std::string kinect() { return data("oni/kinect-v1-12frames.oni").string(); }

TEST(OniCli, InfoOnTheKinectRecording) {
  const CliResult r = run_ifs("info " + q(kinect()), 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "kind:         oni\n")) << r.out;
  EXPECT_TRUE(has(r.out, "frames:       12\n")) << r.out;
  EXPECT_TRUE(has(r.out, "resolution:   640x480 color, 640x480 depth\n")) << r.out;
  EXPECT_TRUE(has(r.out, "fps:          30.00\n")) << r.out;
  EXPECT_TRUE(has(r.out, "depth:        0.626-4.581 m")) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;  // no OpenNI2 log noise
}

/// `ifs info FILE` fails with exit code 2 and a one-line error naming the file and `reason`.
void expect_bad_oni(const std::string& file, const std::string& reason) {
  const CliResult r = run_ifs("info " + q(file), 60);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(has(r.err, "ifs: error: " + file + ": ")) << r.err;
  EXPECT_TRUE(has(r.err, reason)) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;  // one line
}

TEST(OniCli, InfoOnBadRecordingsExitsTwoNamingTheFile) {
  const fs::path dir = scratch("oni-cli-bad");
  expect_bad_oni((dir / "missing.oni").string(), "no such file");
  expect_bad_oni(data("oni/header-only-0frames.oni").string(), "no frames");

  std::ifstream in(kinect(), std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path cut = dir / "truncated.oni";
  std::ofstream(cut, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() * 4 / 10));
  expect_bad_oni(cut.string(), "truncated");

  const fs::path noise = dir / "noise.oni";
  {
    std::ofstream out(noise, std::ios::binary);
    for (int i = 0; i < 5000; ++i) out.put(char((i * 7919) >> 3));
  }
  expect_bad_oni(noise.string(), "not an OpenNI recording");
}

TEST(OniCli, ConvertSevenScenesToOni) {
  const fs::path out = scratch("oni-cli-convert") / "out.oni";
  const CliResult c = run_ifs("convert " + q(data("7scenes-seq")) + " --last 99 " + q(out), 300);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_TRUE(has(c.out, "wrote 100 frames to " + out.string())) << c.out;
  const CliResult r = run_ifs("info " + q(out), 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "kind:         oni\n")) << r.out;
  EXPECT_TRUE(has(r.out, "frames:       100\n")) << r.out;
  EXPECT_TRUE(has(r.out, "fps:          30.00\n")) << r.out;
  EXPECT_TRUE(has(r.out, "duration:     3.300 s\n")) << r.out;  // 99 / 30
}

TEST(OniCli, ConvertOniToOniUncompressed) {
  const fs::path out = scratch("oni-cli-oni2oni") / "again.oni";
  const CliResult c = run_ifs("convert " + q(kinect()) + " --raw-depth --jpeg-quality 0 " + q(out), 120);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_GT(fs::file_size(out), std::uintmax_t(12) * 640 * 480 * 5);  // stored as it is
  const CliResult r = run_ifs("info " + q(out), 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "frames:       12\n")) << r.out;
  EXPECT_TRUE(has(r.out, "depth:        0.626-4.581 m")) << r.out;
}

TEST(OniCli, RecordWithoutADeviceFailsClearly) {
  const fs::path out = scratch("oni-cli-record") / "live.oni", marks = out.parent_path() / "marks.txt";
  const CliResult r = run_ifs("record " + q(out) + " --frames 5 --marks " + q(marks) + " </dev/null", 60);
  if (r.exit_code == 0) GTEST_SKIP() << "a live OpenNI2 device is connected: " << r.out;
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(has(r.err, "ifs: error: no OpenNI2 device found: connect a Kinect")) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(marks));  // no mark was logged: no marks file
}

}  // namespace
}  // namespace ifs::test
