// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The folder sources on the real data sets: counts, sizes, depth statistics, ground truth.
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <ifs/io/tum_io.hpp>
#include <ifs/opencv/cv_adaptors.hpp>
#include <ifs/opencv/folder_sources.hpp>

#include "opencv/folder_fixtures.hpp"
#include "test_data.hpp"
#include "test_util.hpp"

namespace ifs {
namespace {

using test::median;

namespace fs = std::filesystem;

struct DepthStats {
  double zero_fraction = 0.0;
  double median_m = 0.0;
  double min_m = 0.0, max_m = 0.0;
};

DepthStats depth_stats(const Frame& f) {
  std::vector<float> valid;
  valid.reserve(f.depth.raw.pixel_count());
  std::size_t zeros = 0;
  for (int v = 0; v < f.depth.height(); ++v)
    for (int u = 0; u < f.depth.width(); ++u) {
      const float d = f.depth.at_m(u, v);
      if (d > 0.0f)
        valid.push_back(d);
      else
        ++zeros;
    }
  DepthStats s;
  s.zero_fraction = double(zeros) / double(f.depth.raw.pixel_count());
  if (!valid.empty()) {
    std::nth_element(valid.begin(), valid.begin() + std::ptrdiff_t(valid.size() / 2), valid.end());
    s.median_m = valid[valid.size() / 2];
    s.min_m = *std::min_element(valid.begin(), valid.end());
    s.max_m = *std::max_element(valid.begin(), valid.end());
  }
  return s;
}


TEST(SevenScenes, ReadsAllThousandFramesWithPlausibleDepthAndGroundTruth) {
  const std::string folder = test::data("7scenes-seq").string();
  auto src = open_folder(folder);
  EXPECT_EQ(src->kind(), "7scenes");
  ASSERT_TRUE(src->size().has_value());
  EXPECT_EQ(*src->size(), 1000u);
  EXPECT_DOUBLE_EQ(src->fps(), 30.0);

  const Trajectory* gt = src->ground_truth();
  ASSERT_NE(gt, nullptr);
  EXPECT_EQ(gt->size(), 1000u);
  EXPECT_NEAR(gt->path_length_m(), 7.42, 0.05);

  std::size_t n = 0, zeros = 0, pixels = 0;
  std::vector<double> medians;
  while (auto f = src->next()) {
    ASSERT_EQ(f->index, n);
    EXPECT_DOUBLE_EQ(f->timestamp_s, double(n) / 30.0);
    ASSERT_TRUE(f->owning());
    ASSERT_EQ(f->color_order, ColorOrder::kBGR);
    ASSERT_EQ(f->color.width, 640);
    ASSERT_EQ(f->color.height, 480);
    ASSERT_EQ(f->color.channels, 3);
    ASSERT_TRUE(f->depth.is_raw());
    ASSERT_EQ(f->depth.width(), 640);
    ASSERT_EQ(f->depth.height(), 480);
    ASSERT_DOUBLE_EQ(f->depth.metres_per_unit, 0.001);
    const DepthStats s = depth_stats(*f);
    // Per frame: some holes but not many, a room-sized median, no 65535 marker left.
    EXPECT_GT(s.zero_fraction, 0.02) << "frame " << n;
    EXPECT_LT(s.zero_fraction, 0.30) << "frame " << n;
    EXPECT_GT(s.median_m, 0.8) << "frame " << n;
    EXPECT_LT(s.median_m, 3.0) << "frame " << n;
    EXPECT_GT(s.min_m, 0.3) << "frame " << n;
    EXPECT_LT(s.max_m, 10.0) << "frame " << n;
    zeros += std::size_t(s.zero_fraction * double(f->depth.raw.pixel_count()) + 0.5);
    pixels += f->depth.raw.pixel_count();
    medians.push_back(s.median_m);
    // Frame time matches the ground-truth pose of the same frame.
    EXPECT_EQ(gt->nearest(f->timestamp_s, 1e-9), std::ptrdiff_t(n));
    ++n;
  }
  EXPECT_EQ(n, 1000u);
  EXPECT_FALSE(src->next().has_value());
  // SOURCE.txt: about 7-11% zeros, medians near 1.9-2.3 m.
  const double zero_fraction = double(zeros) / double(pixels);
  EXPECT_GT(zero_fraction, 0.07);
  EXPECT_LT(zero_fraction, 0.13);
  const double typical = median(medians);
  EXPECT_GT(typical, 1.7);
  EXPECT_LT(typical, 2.4);
}

TEST(SevenScenes, IntrinsicsPoseAndPixelsMatchTheFiles) {
  const fs::path dir = test::data("7scenes-seq");
  auto src = open_7scenes(dir.string());
  auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_DOUBLE_EQ(f->intrinsics.fx, 585.0);
  EXPECT_DOUBLE_EQ(f->intrinsics.fy, 585.0);
  EXPECT_DOUBLE_EQ(f->intrinsics.cx, 320.0);
  EXPECT_DOUBLE_EQ(f->intrinsics.cy, 240.0);
  EXPECT_EQ(f->intrinsics.width, 640);  // from the image
  EXPECT_EQ(f->intrinsics.height, 480);

  // The first pose file, read independently.
  std::ifstream in(dir / "frame-000000.pose.txt");
  double m[16];
  for (double& x : m) in >> x;
  ASSERT_TRUE(in);
  const Pose& T = src->ground_truth()->front().T_world_camera;
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(T.translation()[r], m[r * 4 + 3], 1e-12);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(T.linear()(r, c), m[r * 4 + c], 1e-3);
  }
  EXPECT_NEAR((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);

  // Pixels are OpenCV's decode, BGR, not copied into another layout.
  const cv::Mat bgr = cv::imread((dir / "frame-000000.color.jpg").string(), cv::IMREAD_COLOR);
  const cv::Mat depth = cv::imread((dir / "frame-000000.depth.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::norm(bgr, color_mat(*f), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(depth, depth_mat(*f), cv::NORM_INF), 0.0);
}

TEST(SevenScenes, MarkerValue65535BecomesInvalid) {
  // Frame 33 holds 65535 pixels (7-Scenes' invalid marker, although SOURCE.txt says none).
  const fs::path dir = test::data("7scenes-seq");
  const cv::Mat raw = cv::imread((dir / "frame-000033.depth.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  const int markers = cv::countNonZero(raw == 65535);
  ASSERT_GT(markers, 0);
  auto src = open_7scenes(dir.string());
  for (int i = 0; i < 33; ++i) ASSERT_TRUE(src->next());
  auto f = src->next();
  ASSERT_TRUE(f);
  ASSERT_EQ(f->index, 33u);
  const cv::Mat d = depth_mat(*f);
  EXPECT_EQ(cv::countNonZero(d == 65535), 0);
  EXPECT_EQ(cv::countNonZero(d == 0), cv::countNonZero(raw == 0) + markers);
}

TEST(SevenScenes, GapsInTheNumberingKeepRealTime) {
  const fs::path dir = test::make_7scenes("lib-7scenes-gaps", 3);
  fs::rename(dir / test::frame_name(2, "color.jpg"), dir / test::frame_name(10, "color.jpg"));
  fs::rename(dir / test::frame_name(2, "depth.png"), dir / test::frame_name(10, "depth.png"));
  fs::rename(dir / test::frame_name(2, "pose.txt"), dir / test::frame_name(10, "pose.txt"));
  FolderOptions o;
  o.fps = 10.0;
  auto src = open_folder(dir.string(), o);
  EXPECT_EQ(src->size(), 3u);
  std::vector<std::size_t> idx;
  std::vector<double> t;
  while (auto f = src->next()) {
    idx.push_back(f->index);
    t.push_back(f->timestamp_s);
  }
  EXPECT_EQ(idx, (std::vector<std::size_t>{0, 1, 10}));
  EXPECT_EQ(t, (std::vector<double>{0.0, 0.1, 1.0}));
  EXPECT_DOUBLE_EQ(src->ground_truth()->back().timestamp_s, 1.0);
}

TEST(SevenScenes, IntrinsicsOptionOverridesTheFile) {
  FolderOptions o;
  PinholeIntrinsics k;
  k.fx = 500;
  k.fy = 501;
  k.cx = 300;
  k.cy = 200;
  o.intrinsics = k;
  auto src = open_7scenes(test::make_7scenes("lib-7scenes-k", 1).string(), o);
  auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_DOUBLE_EQ(f->intrinsics.fx, 500.0);
  EXPECT_DOUBLE_EQ(f->intrinsics.cy, 200.0);
  EXPECT_EQ(f->intrinsics.width, 640);
}

TEST(SevenScenes, ThreeDMatchLayoutTakesTheSceneIntrinsics) {
  // 3DMatch: scene/camera-intrinsics.txt, scene/seq-01/frame-*.color.png.
  const fs::path scene = test::make_7scenes("lib-3dmatch", 1), seq = scene / "seq-01";
  fs::create_directories(seq);
  fs::rename(scene / test::frame_name(0, "depth.png"), seq / test::frame_name(0, "depth.png"));
  fs::rename(scene / test::frame_name(0, "pose.txt"), seq / test::frame_name(0, "pose.txt"));
  // A PNG color image, as 3DMatch has them.
  ASSERT_TRUE(cv::imwrite((seq / "frame-000000.color.png").string(),
                          cv::imread((scene / test::frame_name(0, "color.jpg")).string())));
  fs::remove(scene / test::frame_name(0, "color.jpg"));
  test::write_text(scene / "camera-intrinsics.txt", "583 0 320\n0 584 240\n0 0 1\n");
  auto src = open_folder(seq.string());
  EXPECT_EQ(src->kind(), "7scenes");
  auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_DOUBLE_EQ(f->intrinsics.fx, 583.0);
  EXPECT_DOUBLE_EQ(f->intrinsics.fy, 584.0);
  EXPECT_EQ(f->color.width, 640);
  // Without any intrinsics file: the documented 7-Scenes default.
  fs::remove(scene / "camera-intrinsics.txt");
  EXPECT_DOUBLE_EQ(open_folder(seq.string())->next()->intrinsics.fy, 585.0);
}

// Reads a 16-bit binary PGM's pixels as big-endian, independently of OpenCV.
std::vector<std::uint16_t> pgm_big_endian(const fs::path& p, int& w, int& h) {
  const std::vector<char> b = test::read_bytes(p);
  std::istringstream hdr(std::string(b.begin(), b.begin() + 64));
  std::string magic;
  int maxval = 0;
  hdr >> magic >> w >> h >> maxval;
  const std::size_t off = std::size_t(hdr.tellg()) + 1;
  std::vector<std::uint16_t> v(std::size_t(w) * std::size_t(h));
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = std::uint16_t((std::uint8_t(b[off + 2 * i]) << 8) | std::uint8_t(b[off + 2 * i + 1]));
  return v;
}

PinholeIntrinsics kinect_k() {
  PinholeIntrinsics k;
  k.fx = 518.0;
  k.fy = 519.0;
  k.cx = 325.5;
  k.cy = 253.5;
  return k;
}

TEST(PoseList, KinectFiveWideBigEndianPgmDepth) {
  const fs::path dir = test::data("kinect-5-wide");
  FolderOptions o;
  o.intrinsics = kinect_k();
  auto src = open_folder(dir.string(), o);
  EXPECT_EQ(src->kind(), "pose-list");
  EXPECT_EQ(src->size(), 5u);
  const Trajectory* gt = src->ground_truth();
  ASSERT_NE(gt, nullptr);
  ASSERT_EQ(gt->size(), 5u);
  EXPECT_NEAR(gt->front().T_world_camera.translation().x(), -0.228993, 1e-9);
  const Eigen::Quaterniond q1(gt->front().T_world_camera.linear());
  EXPECT_NEAR(std::abs(q1.w()), 0.993042, 1e-5);

  std::size_t n = 0;
  while (auto f = src->next()) {
    ++n;
    EXPECT_EQ(f->index, n);  // files 1..5
    EXPECT_EQ(f->color.width, 640);
    EXPECT_EQ(f->depth.height(), 480);
    EXPECT_DOUBLE_EQ(f->intrinsics.fx, 518.0);
    EXPECT_EQ(f->intrinsics.width, 640);
    const DepthStats s = depth_stats(*f);
    // Millimetres read big-endian: a room at 0.5-5 m, ~32% holes. Little-endian misreading
    // would scatter the values over 0-65 m.
    EXPECT_GT(s.median_m, 0.5) << n;
    EXPECT_LT(s.median_m, 5.0) << n;
    EXPECT_LT(s.max_m, 12.0) << n;
    EXPECT_GT(s.zero_fraction, 0.15) << n;
    EXPECT_LT(s.zero_fraction, 0.50) << n;
    // Every pixel equals the big-endian reading of the file.
    int w = 0, h = 0;
    const auto ref = pgm_big_endian(dir / "depth" / (std::to_string(n) + ".pgm"), w, h);
    ASSERT_EQ(w, 640);
    ASSERT_EQ(h, 480);
    std::size_t diff = 0;
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) diff += f->depth.raw(u, v) != ref[std::size_t(v) * 640 + std::size_t(u)];
    EXPECT_EQ(diff, 0u) << n;
  }
  EXPECT_EQ(n, 5u);
}

TEST(PoseList, IclNuimSyntheticScale5000NoHolesNegativeFy) {
  FolderOptions o;
  PinholeIntrinsics k;
  k.fx = 481.2;
  k.fy = -480.0;
  k.cx = 319.5;
  k.cy = 239.5;
  o.intrinsics = k;
  o.depth_scale = 5000.0;
  auto src = open_folder(test::data("icl-nuim-5").string(), o);
  EXPECT_EQ(src->size(), 5u);
  ASSERT_NE(src->ground_truth(), nullptr);
  EXPECT_EQ(src->ground_truth()->size(), 5u);
  std::size_t n = 0;
  while (auto f = src->next()) {
    ++n;
    EXPECT_DOUBLE_EQ(f->intrinsics.fy, -480.0);
    EXPECT_DOUBLE_EQ(f->depth.metres_per_unit, 1.0 / 5000.0);
    const DepthStats s = depth_stats(*f);
    EXPECT_EQ(s.zero_fraction, 0.0) << n;  // synthetic: no holes
    EXPECT_GT(s.min_m, 0.3) << n;
    EXPECT_LT(s.max_m, 8.0) << n;  // a living room
    EXPECT_GT(s.median_m, 0.8) << n;
    EXPECT_LT(s.median_m, 4.0) << n;
  }
  EXPECT_EQ(n, 5u);
}

TEST(PoseList, WithoutPoseFileOrIntrinsicsUsesDocumentedDefaults) {
  // Open3D's RGBD test folder: color/0000N.jpg, depth/0000N.png (mm), no pose.txt.
  auto src = open_folder(test::data("open3d-testdata/RGBD").string());
  EXPECT_EQ(src->kind(), "pose-list");
  EXPECT_EQ(src->ground_truth(), nullptr);
  EXPECT_EQ(src->size(), 5u);
  auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->index, 0u);
  EXPECT_DOUBLE_EQ(f->intrinsics.fx, 525.0);
  EXPECT_DOUBLE_EQ(f->intrinsics.cx, 319.5);
  const DepthStats s = depth_stats(*f);
  EXPECT_GT(s.median_m, 0.5);
  EXPECT_LT(s.median_m, 5.0);
}

TEST(PoseList, IntrinsicsFilesInTheFolder) {
  const fs::path dir = test::make_pose_list("lib-pose-list-k");
  test::write_text(dir / "intrinsics.json", "{\"fx\": 518.0, \"fy\": 519.0, \"cx\": 325.5, \"cy\": 253.5}\n");
  EXPECT_DOUBLE_EQ(open_pose_list(dir.string())->next()->intrinsics.fy, 519.0);
  fs::remove(dir / "intrinsics.json");
  test::write_text(
      dir / "camera.yaml",
      "# ROS calibration\nimage_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n  cols: 3\n"
      "  data: [518.0, 0, 325.5, 0, 519.0, 253.5, 0, 0, 1]\n");
  auto f = open_pose_list(dir.string())->next();
  EXPECT_DOUBLE_EQ(f->intrinsics.fx, 518.0);
  EXPECT_DOUBLE_EQ(f->intrinsics.cy, 253.5);
  EXPECT_EQ(f->intrinsics.width, 640);
  fs::remove(dir / "camera.yaml");
  test::copy_into(test::data("open3d-testdata/camera_primesense.json"),
                  dir / "camera.json");  // column-major K
  f = open_pose_list(dir.string())->next();
  EXPECT_DOUBLE_EQ(f->intrinsics.fx, 525.0);
  EXPECT_DOUBLE_EQ(f->intrinsics.cx, 319.5);
  EXPECT_DOUBLE_EQ(f->intrinsics.cy, 239.5);
}

TEST(Tum, FolderFromTheFr2DeskPair) {
  // Named like a TUM download, so the fr2 intrinsics are taken from the name.
  const fs::path dir = test::make_tum("lib-tum-pair", "rgbd_dataset_freiburg2_desk");
  test::write_text(dir / "groundtruth.txt",
                   "# timestamp tx ty tz qx qy qz qw\n1.0 0 0 0 0 0 0 1\n2.0 0.1 0 0 0 0 0 1\n");
  auto src = open_folder(dir.string());
  EXPECT_EQ(src->kind(), "tum");
  EXPECT_EQ(src->size(), 2u);
  ASSERT_NE(src->ground_truth(), nullptr);
  EXPECT_EQ(src->ground_truth()->size(), 2u);
  EXPECT_NEAR(src->fps(), 1.0, 1e-12);  // measured from the (made-up) timestamps
  std::size_t n = 0;
  while (auto f = src->next()) {
    EXPECT_EQ(f->index, n);
    EXPECT_DOUBLE_EQ(f->timestamp_s, double(n + 1));  // the rgb timestamp
    EXPECT_DOUBLE_EQ(f->intrinsics.fx, 520.9);
    EXPECT_DOUBLE_EQ(f->intrinsics.cy, 249.7);
    EXPECT_DOUBLE_EQ(f->depth.metres_per_unit, 1.0 / 5000.0);
    const DepthStats s = depth_stats(*f);
    // SOURCE.txt: about 33% zeros, median about 1.5 m at scale 5000.
    EXPECT_GT(s.zero_fraction, 0.2);
    EXPECT_LT(s.zero_fraction, 0.45);
    EXPECT_GT(s.median_m, 1.0);
    EXPECT_LT(s.median_m, 2.0);
    ++n;
  }
  EXPECT_EQ(n, 2u);
}

TEST(Tum, IntrinsicsFallbacks) {
  const fs::path dir = test::make_tum("lib-tum-k", "some_recording");
  EXPECT_DOUBLE_EQ(open_tum(dir.string())->next()->intrinsics.fx, 525.0);  // generic default
  FolderOptions o;
  o.intrinsics_name = "fr3";
  EXPECT_DOUBLE_EQ(open_tum(dir.string(), o)->next()->intrinsics.fy, 539.2);
  test::write_text(dir / "intrinsics.json", "{\"fx\": 1, \"fy\": 2, \"cx\": 3, \"cy\": 4}");
  EXPECT_DOUBLE_EQ(open_tum(dir.string())->next()->intrinsics.cx, 3.0);
}

TEST(TumIntrinsics, KnownCameras) {
  const auto fr1 = tum_intrinsics("fr1");
  ASSERT_TRUE(fr1);
  EXPECT_DOUBLE_EQ(fr1->fx, 517.3);
  EXPECT_DOUBLE_EQ(fr1->fy, 516.5);
  EXPECT_DOUBLE_EQ(fr1->cx, 318.6);
  EXPECT_DOUBLE_EQ(fr1->cy, 255.3);
  const auto fr2 = tum_intrinsics("fr2");
  ASSERT_TRUE(fr2);
  EXPECT_DOUBLE_EQ(fr2->fx, 520.9);
  EXPECT_DOUBLE_EQ(fr2->fy, 521.0);
  EXPECT_DOUBLE_EQ(fr2->cx, 325.1);
  EXPECT_DOUBLE_EQ(fr2->cy, 249.7);
  const auto fr3 = tum_intrinsics("fr3");
  ASSERT_TRUE(fr3);
  EXPECT_DOUBLE_EQ(fr3->fx, 535.4);
  EXPECT_DOUBLE_EQ(fr3->fy, 539.2);
  EXPECT_DOUBLE_EQ(fr3->cx, 320.1);
  EXPECT_DOUBLE_EQ(fr3->cy, 247.6);
  EXPECT_FALSE(tum_intrinsics("fr4"));
  EXPECT_FALSE(tum_intrinsics(""));
}

}  // namespace
}  // namespace ifs
