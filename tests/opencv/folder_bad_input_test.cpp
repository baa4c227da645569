// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Bad input to the folder sources: each case throws InputError naming the file (and line)
// with a message that says what is wrong. Fixtures are copies of real frames, broken.
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/opencv/cv_adaptors.hpp>
#include <ifs/opencv/folder_sources.hpp>

#include "opencv/folder_fixtures.hpp"
#include "test_data.hpp"

namespace ifs {
namespace {

namespace fs = std::filesystem;
using test::frame_name;

/// Runs `f`, which must throw InputError with exactly `path`, `line` and a message holding `msg`.
void expect_input_error(const std::function<void()>& f, const fs::path& path, std::size_t line,
                        const std::string& msg) {
  try {
    f();
    ADD_FAILURE() << "no InputError; expected " << path << ": " << msg;
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path.string()) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(e.message().find(msg), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

/// Opens the folder and reads every frame.
std::function<void()> read_all(const fs::path& dir, FolderOptions o = {}) {
  return [dir, o] {
    auto src = open_folder(dir.string(), o);
    while (src->next()) {
    }
  };
}

// ---- folders ------------------------------------------------------------------------------

TEST(FolderBadInput, MissingFolder) {
  const fs::path dir = test::scratch("lib-bad-missing") / "nope";
  expect_input_error(read_all(dir), dir, 0, "no such folder");
  expect_input_error([&] { open_7scenes(dir.string()); }, dir, 0, "no such folder");
  expect_input_error([&] { open_tum(dir.string()); }, dir, 0, "no such folder");
  expect_input_error([&] { open_pose_list(dir.string()); }, dir, 0, "no such folder");
}

TEST(FolderBadInput, NotAFolder) {
  const fs::path file = test::scratch("lib-bad-file") / "x.txt";
  test::write_text(file, "hello\n");
  expect_input_error(read_all(file), file, 0, "not a folder");
}

TEST(FolderBadInput, EmptyFolder) {
  const fs::path dir = test::scratch("lib-bad-empty");
  expect_input_error(read_all(dir), dir, 0, "empty folder");
  expect_input_error([&] { open_7scenes(dir.string()); }, dir, 0, "no 7-Scenes frames");
}

TEST(FolderBadInput, UnknownKind) {
  const fs::path dir = test::scratch("lib-bad-unknown");
  test::write_text(dir / "notes.txt", "hello\n");
  expect_input_error(read_all(dir), dir, 0, "not a known data-set folder");
}

// ---- TUM lists ------------------------------------------------------------------------------

TEST(FolderBadInput, EmptyRgbList) {
  const fs::path dir = test::make_tum("lib-bad-tum-empty");
  test::write_text(dir / "rgb.txt", "# color images\n# nothing here\n");
  expect_input_error(read_all(dir), dir / "rgb.txt", 0, "the list names no images");
}

TEST(FolderBadInput, MissingList) {
  const fs::path dir = test::make_tum("lib-bad-tum-nolist");
  fs::remove(dir / "depth.txt");
  expect_input_error([&] { open_tum(dir.string()); }, dir / "depth.txt", 0, "does not exist");
}

TEST(FolderBadInput, TruncatedListLine) {
  const fs::path dir = test::make_tum("lib-bad-tum-trunc");
  test::write_text(dir / "rgb.txt", "# color images\n1.000000 rgb/1.000000.png\n2.000000\n");
  expect_input_error(read_all(dir), dir / "rgb.txt", 3, "timestamp but no image path");
}

TEST(FolderBadInput, MalformedListLineAfterData) {
  const fs::path dir = test::make_tum("lib-bad-tum-malformed");
  test::write_text(dir / "depth.txt", "1.005000 depth/1.005000.png\nx2.005 depth/2.005000.png\n");
  expect_input_error(read_all(dir), dir / "depth.txt", 2, "not a number");
}

TEST(FolderBadInput, ListNamesMissingImage) {
  const fs::path dir = test::make_tum("lib-bad-tum-missing");
  test::write_text(dir / "rgb.txt", "1.000000 rgb/1.000000.png\n2.000000 rgb/9.png\n");
  expect_input_error(read_all(dir), dir / "rgb.txt", 2, "image 'rgb/9.png' does not exist");
}

TEST(FolderBadInput, NonMonotonicRgbTimestamps) {
  const fs::path dir = test::make_tum("lib-bad-tum-order");
  test::write_text(dir / "rgb.txt", "# color\n2.000000 rgb/2.000000.png\n1.000000 rgb/1.000000.png\n");
  expect_input_error(read_all(dir), dir / "rgb.txt", 3, "not after the previous one");
}

TEST(FolderBadInput, NoRgbDepthPairWithinTolerance) {
  const fs::path dir = test::make_tum("lib-bad-tum-nopair");
  fs::rename(dir / "depth" / "1.005000.png", dir / "depth" / "5.png");
  test::write_text(dir / "depth.txt", "5.0 depth/5.png\n");
  expect_input_error(read_all(dir), dir, 0, "within 0.02 s");
}

TEST(FolderBadInput, MalformedGroundTruthLine) {
  const fs::path dir = test::make_tum("lib-bad-tum-gt");
  test::write_text(dir / "groundtruth.txt",
                   "# timestamp tx ty tz qx qy qz qw\n1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 1\n");
  expect_input_error(read_all(dir), dir / "groundtruth.txt", 3, "expected 8 fields");
}

// ---- images ----------------------------------------------------------------------------------

TEST(FolderBadInput, TruncatedJpegIsDetected) {
  const fs::path dir = test::make_7scenes("lib-bad-jpeg", 3);
  const fs::path bad = dir / frame_name(1, "color.jpg");
  test::truncate_file(bad, 0.6);
  auto src = open_folder(dir.string());
  ASSERT_TRUE(src->next());  // frame 0 is fine
  expect_input_error([&] { src->next(); }, bad, 0, "no end-of-image marker");
  auto f = src->next();  // the source goes on after a bad frame
  ASSERT_TRUE(f);
  EXPECT_EQ(f->index, 2u);
  EXPECT_FALSE(src->next());
  // The checked reader rejects it too, where a plain decode would return a partial image.
  expect_input_error([&] { read_color_mat(bad.string()); }, bad, 0, "truncated or corrupt JPEG");
}

TEST(FolderBadInput, TruncatedPngDepth) {
  const fs::path dir = test::make_7scenes("lib-bad-png", 2);
  const fs::path bad = dir / frame_name(1, "depth.png");
  test::truncate_file(bad, 0.999);
  expect_input_error(read_all(dir), bad, 0, "no IEND chunk");
}

TEST(FolderBadInput, UndecodableImage) {
  const fs::path dir = test::make_7scenes("lib-bad-garbage", 2);
  const fs::path bad = dir / frame_name(0, "color.jpg");
  test::write_text(bad, "this is not an image\n");
  expect_input_error(read_all(dir), bad, 0, "cannot decode image");
  test::write_text(bad, "");
  expect_input_error(read_all(dir), bad, 0, "image file is empty");
}

TEST(FolderBadInput, ColorImageWithoutDepth) {
  const fs::path dir = test::make_7scenes("lib-bad-nodepth", 2);
  fs::remove(dir / frame_name(1, "depth.png"));
  expect_input_error(read_all(dir), dir / frame_name(1, "depth.png"), 0, "depth image does not exist");
}

TEST(FolderBadInput, DepthOfWrongSize) {
  const fs::path dir = test::make_7scenes("lib-bad-depth-size", 2);
  const fs::path bad = dir / frame_name(1, "depth.png");
  cv::Mat d = cv::imread(bad.string(), cv::IMREAD_UNCHANGED), small;
  cv::resize(d, small, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
  ASSERT_TRUE(cv::imwrite(bad.string(), small));
  expect_input_error(read_all(dir), bad, 0,
                     "depth image is 320x240 but its color image (frame-000001.color.jpg) is 640x480");
}

TEST(FolderBadInput, DepthOfWrongType) {
  const fs::path dir = test::make_7scenes("lib-bad-depth-type", 2);
  const fs::path bad = dir / frame_name(1, "depth.png");
  test::copy_into(test::data("kinect-5-wide/color/1.png"), bad);  // 8-bit RGB PNG
  expect_input_error(read_all(dir), bad, 0, "must be 16-bit single-channel, found 8-bit 3-channel");
  cv::imwrite(bad.string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(100)));  // 8-bit gray
  expect_input_error(read_all(dir), bad, 0, "found 8-bit 1-channel");
}

TEST(FolderBadInput, ColorImageThatIsDepth) {
  const fs::path dir = test::make_7scenes("lib-bad-color-type", 1);
  const fs::path bad = dir / "frame-000000.color.png";
  fs::remove(dir / frame_name(0, "color.jpg"));
  test::copy_into(dir / frame_name(0, "depth.png"), bad);
  expect_input_error(read_all(dir), bad, 0, "color image must be 8-bit, found 16-bit 1-channel");
}

TEST(FolderBadInput, FrameOfAnotherSizeThanTheFirst) {
  const fs::path dir = test::make_7scenes("lib-bad-frame-size", 2);
  for (const char* what : {"color.jpg", "depth.png"}) {
    const fs::path p = dir / frame_name(1, what);
    cv::Mat m = cv::imread(p.string(), cv::IMREAD_UNCHANGED), small;
    cv::resize(m, small, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
    ASSERT_TRUE(cv::imwrite(p.string(), small));
  }
  expect_input_error(read_all(dir), dir / frame_name(1, "color.jpg"), 0,
                     "image is 320x240 but the first frame's (frame-000000.color.jpg) is 640x480");
}

TEST(FolderBadInput, IntrinsicsForAnotherImageSize) {
  const fs::path dir = test::make_7scenes("lib-bad-k-size", 1);
  FolderOptions o;
  PinholeIntrinsics k;
  k.fx = k.fy = 300;
  k.cx = 160;
  k.cy = 120;
  k.width = 320;
  k.height = 240;
  o.intrinsics = k;
  expect_input_error(read_all(dir, o), dir / frame_name(0, "depth.png"), 0, "the intrinsics are for 320x240");
}

TEST(FolderBadInput, TruncatedPgm) {
  const fs::path dir = test::make_pose_list("lib-bad-pgm");
  const fs::path bad = dir / "depth" / "3.pgm";
  test::truncate_file(bad, 0.5);
  expect_input_error(read_all(dir), bad, 0, "truncated PNM");
}

TEST(FolderBadInput, PgmDepthOfWrongSize) {
  const fs::path dir = test::make_pose_list("lib-bad-pgm-size");
  const fs::path bad = dir / "depth" / "2.pgm";
  test::write_pgm16(bad, 320, 240, 1000);
  expect_input_error(read_all(dir), bad, 0, "depth image is 320x240");
}

// ---- poses and intrinsics -------------------------------------------------------------------

TEST(FolderBadInput, MalformedPoseLine) {
  const fs::path dir = test::make_pose_list("lib-bad-pose-line");
  std::string text;
  {
    std::ifstream in(dir / "pose.txt");
    std::string line;
    int i = 0;
    while (std::getline(in, line))
      text += (++i == 2 ? std::string("-0.50237 -0.0661803 0.322012 oops 0 0 1") : line) + "\n";
  }
  test::write_text(dir / "pose.txt", text);
  expect_input_error(read_all(dir), dir / "pose.txt", 2, "field 4 is not a number: 'oops'");
  test::write_text(dir / "pose.txt", "0 0 0 0 0 0 1\n0 0 0 0 0 1\n");
  expect_input_error(read_all(dir), dir / "pose.txt", 2, "expected 7 fields");
  test::write_text(dir / "pose.txt", "0 0 0 0 0 0 1\n0 0 0 0 0 0 0\n");
  expect_input_error(read_all(dir), dir / "pose.txt", 2, "zero norm");
}

TEST(FolderBadInput, PoseCountDiffersFromFrameCount) {
  const fs::path dir = test::make_pose_list("lib-bad-pose-count");
  test::write_text(dir / "pose.txt", "0 0 0 0 0 0 1\n0 0 0 0 0 0 1\n");
  expect_input_error(read_all(dir), dir / "pose.txt", 0, "has 2 poses but the folder has 5 frames");
}

TEST(FolderBadInput, PoseListImageWithoutPartner) {
  const fs::path dir = test::make_pose_list("lib-bad-pose-partner");
  fs::remove(dir / "depth" / "4.pgm");
  expect_input_error(read_all(dir), dir / "color" / "4.png", 0, "has no depth image");
}

TEST(FolderBadInput, MalformedPoseMatrixFile) {
  const fs::path dir = test::make_7scenes("lib-bad-pose-matrix", 2);
  const fs::path bad = dir / frame_name(1, "pose.txt");
  test::write_text(bad, "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0\n");
  expect_input_error(read_all(dir), bad, 4, "expected 4 numbers in a pose matrix row, found 3");
  test::write_text(bad, "1 0 0 0\n0 1 0 0\n0 0 1 0\n");
  expect_input_error(read_all(dir), bad, 3, "file ends inside a 4x4 pose matrix (row 4 missing)");
  test::write_text(bad, "1 0 0 0\n0 1 0 0\n0 0 x 0\n0 0 0 1\n");
  expect_input_error(read_all(dir), bad, 3, "not a number: 'x'");
  test::write_text(bad, "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 1 1\n");
  expect_input_error(read_all(dir), bad, 4, "last row of a pose matrix is not 0 0 0 1");
  test::write_text(bad, "2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  expect_input_error(read_all(dir), bad, 4, "not a rotation");
  test::write_text(bad, "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n1\n");
  expect_input_error(read_all(dir), bad, 5, "extra content after the 4x4 matrix");
}

TEST(FolderBadInput, MalformedIntrinsicsFile) {
  const fs::path dir = test::make_7scenes("lib-bad-k-file", 1);
  test::write_text(dir / "camera-intrinsics.txt", "585 0 320\n0 585 240\n");
  expect_input_error(read_all(dir), dir / "camera-intrinsics.txt", 0, "9 numbers");
  const fs::path pl = test::make_pose_list("lib-bad-k-json");
  test::write_text(pl / "intrinsics.json", "{\"focal\": 500}\n");
  expect_input_error(read_all(pl), pl / "intrinsics.json", 0, "no intrinsics found");
}

TEST(FolderBadInput, BadOptionsAreInvalidArguments) {
  const fs::path dir = test::make_7scenes("lib-bad-options", 1);
  FolderOptions o;
  o.fps = 0.0;
  EXPECT_THROW(open_folder(dir.string(), o), InvalidArgument);
  o = {};
  o.depth_scale = -1.0;
  EXPECT_THROW(open_folder(dir.string(), o), InvalidArgument);
  o = {};
  o.intrinsics_name = "fr9";
  EXPECT_THROW(open_folder(dir.string(), o), InvalidArgument);
}

}  // namespace
}  // namespace ifs
