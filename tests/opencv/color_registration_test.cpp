// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Colour registration decided by the data: the edge-agreement measurement on real 7-Scenes
// (unregistered), on registered real data in their own layouts, and on a registered
// 7-Scenes-layout folder made here by warping 7-Scenes colour into the depth frame (the exact
// known answer); the option wins over the measurement.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/opencv/folder_sources.hpp>
#include <ifs/pipeline/decorators.hpp>

#include "test_data.hpp"

namespace ifs {
namespace {

namespace fs = std::filesystem;

std::string seven(int i, const char* what, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "frame-%06d.%s.%s", i, what, ext);
  return buf;
}

/// 7-Scenes frames whose colour is warped into the depth camera (depth pixel -> ray -> colour
/// pixel of the 525/525/320/240 colour camera, bilinear), written losslessly: colour
/// registered to depth by construction.
fs::path registered_7scenes_folder(const std::vector<int>& frames) {
  const fs::path src = test::data("7scenes-seq");
  const fs::path dst = test::scratch("7scenes-registered");
  const PinholeIntrinsics c = kinect_v1_color_intrinsics(640, 480);
  cv::Mat mapx(480, 640, CV_32FC1), mapy(480, 640, CV_32FC1);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      mapx.at<float>(v, u) = float(c.cx + c.fx * (u - 320.0) / 585.0);
      mapy.at<float>(v, u) = float(c.cy + c.fy * (v - 240.0) / 585.0);
    }
  for (int i : frames) {
    const cv::Mat color = cv::imread((src / seven(i, "color", "jpg")).string(), cv::IMREAD_COLOR);
    if (color.empty()) throw std::runtime_error("cannot read 7-Scenes frame " + std::to_string(i));
    cv::Mat warped;
    cv::remap(color, warped, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::imwrite((dst / seven(i, "color", "png")).string(), warped);
    fs::copy_file(src / seven(i, "depth", "png"), dst / seven(i, "depth", "png"));
    fs::copy_file(src / seven(i, "pose", "txt"), dst / seven(i, "pose", "txt"));
  }
  fs::copy_file(src / "camera-intrinsics.txt", dst / "camera-intrinsics.txt");
  return dst;
}

const std::vector<int> kSpread = {0, 250, 500, 750, 999};

TEST(ColorRegistration, SevenScenesMeasuresUnregistered) {
  const auto t0 = std::chrono::steady_clock::now();
  auto src = open_folder(test::data("7scenes-seq").string());
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const ColorRegistration* r = find_color_registration(*src);
  ASSERT_NE(r, nullptr);
  EXPECT_FALSE(r->registered) << r->how;
  EXPECT_EQ(r->how.rfind("measured (", 0), 0u) << r->how;
  EXPECT_GE(r->agreement_unregistered, r->agreement_registered + kColorRegistrationMinGain);
  EXPECT_DOUBLE_EQ(r->color_intrinsics.fx, 525.0);
  EXPECT_DOUBLE_EQ(r->color_intrinsics.cx, 320.0);
  const auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_FALSE(f->color_registered());
  EXPECT_DOUBLE_EQ(f->color_intrinsics.fy, 525.0);
  EXPECT_DOUBLE_EQ(f->intrinsics.fx, 585.0);
  const fs::path d = test::data("7scenes-seq");
  std::vector<std::pair<std::string, std::string>> five;
  for (int i : {0, 250, 500, 750, 999})
    five.emplace_back((d / seven(i, "color", "jpg")).string(), (d / seven(i, "depth", "png")).string());
  const auto t1 = std::chrono::steady_clock::now();
  const ColorRegistration again = detect_color_registration(five, f->intrinsics, 0.001);
  const double measure_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  EXPECT_FALSE(again.registered);
  std::printf("7scenes-seq: %s; open took %.0f ms, the measurement %.0f ms\n", r->how.c_str(), ms, measure_ms);
}

TEST(ColorRegistration, WarpedSevenScenesMeasuresRegistered) {
  const fs::path dir = registered_7scenes_folder(kSpread);
  auto src = open_folder(dir.string());
  const ColorRegistration* r = find_color_registration(*src);
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(r->registered) << r->how;
  EXPECT_GE(r->agreement_registered, r->agreement_unregistered + kColorRegistrationMinGain) << r->how;
  const auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->color_registered());
  std::printf("warped 7-Scenes: %s\n", r->how.c_str());
}

TEST(ColorRegistration, OptionWinsOverTheMeasurement) {
  FolderOptions o;
  o.color_intrinsics = PinholeIntrinsics{};  // "registered"
  auto reg = open_folder(test::data("7scenes-seq").string(), o);
  const ColorRegistration* r = find_color_registration(*reg);
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(r->registered);
  EXPECT_EQ(r->how, "option (--color-intrinsics)");
  EXPECT_TRUE(std::isnan(r->agreement_registered));
  EXPECT_TRUE(reg->next()->color_registered());

  const fs::path dir = registered_7scenes_folder({0, 500});
  FolderOptions u;
  PinholeIntrinsics c;
  c.fx = 530.0;
  c.fy = 531.0;
  c.cx = 321.0;
  c.cy = 241.0;
  u.color_intrinsics = c;
  auto unreg = open_folder(dir.string(), u);
  r = find_color_registration(*unreg);
  ASSERT_NE(r, nullptr);
  EXPECT_FALSE(r->registered);
  EXPECT_EQ(r->how, "option (--color-intrinsics)");
  const auto f = unreg->next();
  ASSERT_TRUE(f);
  EXPECT_FALSE(f->color_registered());
  EXPECT_DOUBLE_EQ(f->color_intrinsics.fx, 530.0);
  EXPECT_DOUBLE_EQ(f->color_intrinsics.cy, 241.0);
}

TEST(ColorRegistration, FoundThroughDecorators) {
  RangeOptions ro;
  ro.last = 3;
  RangeSource range(open_folder(test::data("7scenes-seq").string()), ro);
  const ColorRegistration* r = find_color_registration(range);
  ASSERT_NE(r, nullptr);
  EXPECT_FALSE(r->registered);
}

TEST(ColorRegistration, KinectWideMeasuresRegistered) {
  auto src = open_folder(test::data("kinect-5-wide").string());  // pose-list layout
  const ColorRegistration* r = find_color_registration(*src);
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(r->registered) << r->how;
  EXPECT_GE(r->agreement_registered, r->agreement_unregistered + kColorRegistrationMinGain) << r->how;
  EXPECT_TRUE(src->next()->color_registered());
  std::printf("kinect-5-wide: %s\n", r->how.c_str());
}

TEST(ColorRegistration, TumPairMeasuresRegistered) {
  // The pair's own layout (1.png + 1_depth.png, TUM fr2 camera, depth scale 5000).
  const fs::path d = test::data("tum-fr2desk-pair");
  const ColorRegistration r = detect_color_registration(
      {{(d / "1.png").string(), (d / "1_depth.png").string()}, {(d / "2.png").string(), (d / "2_depth.png").string()}},
      *tum_intrinsics("fr2"), 1.0 / 5000.0);
  // The fr2 camera is close to the Kinect v1 color camera: the two hypotheses nearly coincide,
  // and the rule falls back to registered.
  EXPECT_TRUE(r.registered) << r.how;
  EXPECT_GE(r.agreement_registered, r.agreement_unregistered) << r.how;
  EXPECT_LT(r.agreement_unregistered, kColorRegistrationMinRatio * r.agreement_registered) << r.how;
  std::printf("tum-fr2desk-pair: %s\n", r.how.c_str());
}

TEST(ColorRegistration, SyntheticDataMeasureRegistered) {
  FolderOptions icl;
  icl.depth_scale = 5000.0;
  PinholeIntrinsics k;
  k.fx = 481.2;
  k.fy = -480.0;
  k.cx = 319.5;
  k.cy = 239.5;
  icl.intrinsics = k;
  auto a = open_folder(test::data("icl-nuim-5").string(), icl);
  const ColorRegistration* r = find_color_registration(*a);
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(r->registered) << r->how;
  EXPECT_GE(r->agreement_registered, r->agreement_unregistered + kColorRegistrationMinGain) << r->how;
  std::printf("icl-nuim-5: %s\n", r->how.c_str());
  auto b = open_folder(test::data("open3d-testdata/RGBD").string());
  r = find_color_registration(*b);
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(r->registered) << r->how;
  std::printf("open3d-testdata/RGBD: %s\n", r->how.c_str());
}

TEST(ColorRegistration, UnreadableFramesAreAssumedRegistered) {
  const ColorRegistration r = detect_color_registration({{"/nonexistent/c.png", "/nonexistent/d.png"}},
                                                        PinholeIntrinsics{}, 0.001);
  EXPECT_TRUE(r.registered);
  EXPECT_EQ(r.how.rfind("assumed (", 0), 0u) << r.how;
  EXPECT_TRUE(std::isnan(r.agreement_registered));
}

}  // namespace
}  // namespace ifs
