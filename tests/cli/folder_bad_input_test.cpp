// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs info BAD-FOLDER`: exit code 2 and one line on stderr naming the file and the reason.
#include <string>

#include <gtest/gtest.h>

#include "cli/cli_runner.hpp"
#include "opencv/folder_fixtures.hpp"
#include "test_data.hpp"

namespace ifs::test {
namespace {

/// `ifs info DIR` must fail with exit code 2 and exactly one stderr line
/// "ifs: error: FILE[:LINE]: ...REASON...".
void expect_info_error(const fs::path& dir, const std::string& file_and_line, const std::string& reason,
                       const std::string& extra_args = "") {
  const CliResult r = run_ifs("info " + extra_args + q(dir), 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const std::string prefix = "ifs: error: " + file_and_line + ": ";
  EXPECT_EQ(r.err.compare(0, prefix.size(), prefix), 0)
      << "stderr: " << r.err << "expected prefix: " << prefix;
  EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line (decoder noise?): " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(FolderBadInputCli, MissingFolder) {
  const fs::path dir = scratch("cli-bad-missing") / "nope";
  expect_info_error(dir, dir.string(), "no such file or folder");
}

TEST(FolderBadInputCli, EmptyFolder) {
  const fs::path dir = scratch("cli-bad-empty");
  expect_info_error(dir, dir.string(), "empty folder");
}

TEST(FolderBadInputCli, UnknownKind) {
  const fs::path dir = scratch("cli-bad-unknown");
  write_text(dir / "readme.md", "not a data set\n");
  expect_info_error(dir, dir.string(), "not a known data-set folder");
}

TEST(FolderBadInputCli, EmptyRgbList) {
  const fs::path dir = make_tum("cli-bad-tum-empty");
  write_text(dir / "rgb.txt", "# color images\n");
  expect_info_error(dir, (dir / "rgb.txt").string(), "the list names no images");
}

TEST(FolderBadInputCli, TruncatedListLine) {
  const fs::path dir = make_tum("cli-bad-tum-trunc");
  write_text(dir / "depth.txt", "1.005000 depth/1.005000.png\n2.005000\n");
  expect_info_error(dir, (dir / "depth.txt").string() + ":2", "timestamp but no image path");
}

TEST(FolderBadInputCli, ListNamesMissingImage) {
  const fs::path dir = make_tum("cli-bad-tum-missing");
  fs::remove(dir / "rgb" / "2.000000.png");
  // rgb.txt from make_tum: three header lines, then the two images.
  expect_info_error(dir, (dir / "rgb.txt").string() + ":5", "image 'rgb/2.000000.png' does not exist");
}

TEST(FolderBadInputCli, NonMonotonicTimestamps) {
  const fs::path dir = make_tum("cli-bad-tum-order");
  write_text(dir / "rgb.txt", "2.000000 rgb/2.000000.png\n1.000000 rgb/1.000000.png\n");
  expect_info_error(dir, (dir / "rgb.txt").string() + ":2", "is not after the previous one");
}

TEST(FolderBadInputCli, MalformedGroundTruth) {
  const fs::path dir = make_tum("cli-bad-tum-gt");
  write_text(dir / "groundtruth.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 0 zero 0 0 0 1\n");
  expect_info_error(dir, (dir / "groundtruth.txt").string() + ":2", "field 4 is not a number");
}

TEST(FolderBadInputCli, TruncatedJpeg) {
  const fs::path dir = make_7scenes("cli-bad-jpeg", 2);
  const fs::path bad = dir / frame_name(1, "color.jpg");
  truncate_file(bad, 0.5);
  expect_info_error(dir, bad.string(), "truncated or corrupt JPEG: no end-of-image marker");
}

TEST(FolderBadInputCli, DepthOfWrongType) {
  const fs::path dir = make_7scenes("cli-bad-depth-type", 2);
  const fs::path bad = dir / frame_name(0, "depth.png");
  copy_into(data("icl-nuim-5/color/1.png"), bad);  // an 8-bit RGB PNG
  expect_info_error(dir, bad.string(), "depth image must be 16-bit single-channel, found 8-bit 3-channel");
}

TEST(FolderBadInputCli, DepthOfWrongSize) {
  const fs::path dir = make_pose_list("cli-bad-depth-size");
  const fs::path bad = dir / "depth" / "3.pgm";
  write_pgm16(bad, 320, 240, 1500);
  expect_info_error(dir, bad.string(), "depth image is 320x240 but its color image (3.png) is 640x480");
}

TEST(FolderBadInputCli, MalformedPoseLine) {
  const fs::path dir = make_pose_list("cli-bad-pose-line", "icl-nuim-5");
  write_text(dir / "pose.txt", "0 0 0 0 0 0 1\n0 0 0 0 0 0 1\n0 0 0 0 0 1\n0 0 0 0 0 0 1\n0 0 0 0 0 0 1\n");
  expect_info_error(dir, (dir / "pose.txt").string() + ":3", "expected 7 fields", "--depth-scale 5000 ");
}

TEST(FolderBadInputCli, MalformedPoseMatrix) {
  const fs::path dir = make_7scenes("cli-bad-pose-matrix", 2);
  const fs::path bad = dir / frame_name(1, "pose.txt");
  write_text(bad, "1 0 0 0\n0 1 0 0\n0 0 1 0\n");
  expect_info_error(dir, bad.string() + ":3", "file ends inside a 4x4 pose matrix (row 4 missing)");
}

}  // namespace
}  // namespace ifs::test
