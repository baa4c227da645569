// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Feature extraction on real 7-Scenes frames.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/core/error.hpp>
#include <ifs/opencv/feature_extractor.hpp>

#include "feature_fixtures.hpp"

namespace ifs {
namespace {

using test::frame_from_mats;
using test::read_seven_scenes_images;
using test::seven_scenes_frame;
using test::seven_scenes_intrinsics;

constexpr FeatureType kFreeTypes[] = {FeatureType::kOrb, FeatureType::kSift, FeatureType::kAkaze,
                                      FeatureType::kBrisk};

FeatureSettings settings_for(FeatureType t) {
  FeatureSettings s;
  s.type = t;
  return s;
}

/// The invariants of FrameFeatures that every extraction must keep, checked against the frame:
/// equal counts, depth valid and in range at the nearest pixel, points = back_project.
void expect_consistent(const FrameFeatures& f, const Frame& frame, const FeatureSettings& s) {
  ASSERT_EQ(f.keypoints.size(), f.points.size());
  ASSERT_EQ(std::size_t(f.descriptors.rows), f.points.size());
  EXPECT_LE(f.size(), f.detected);
  EXPECT_LE(f.detected, std::size_t(s.max_features));
  EXPECT_EQ(f.frame_index, frame.index);
  EXPECT_EQ(f.timestamp_s, frame.timestamp_s);
  const std::size_t n = std::size_t(f.descriptors.rows) * std::size_t(f.descriptors.cols);
  if (f.descriptors.kind == Descriptors::Kind::kBinary) {
    EXPECT_EQ(f.descriptors.bytes.size(), n);
    EXPECT_TRUE(f.descriptors.floats.empty());
  } else {
    EXPECT_EQ(f.descriptors.floats.size(), n);
    EXPECT_TRUE(f.descriptors.bytes.empty());
  }
  const bool same_size = frame.depth.width() == frame.color.width && frame.depth.height() == frame.color.height;
  ASSERT_TRUE(same_size) << "this check is for registered, same-size depth";
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Eigen::Vector2f kp = f.keypoints[i];
    const int u = int(std::lround(kp.x())), v = int(std::lround(kp.y()));
    ASSERT_TRUE(u >= 0 && v >= 0 && u < frame.depth.width() && v < frame.depth.height()) << i;
    float z = frame.depth.at_m(u, v);
    ASSERT_GE(z, s.min_depth_m) << i;
    ASSERT_LE(z, s.max_depth_m) << i;
    if (s.max_depth_step > 0.0f) {  // off a depth edge; the 3x3 median depth
      std::vector<float> nb;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) nb.push_back(frame.depth.at_m(u + du, v + dv));
      std::sort(nb.begin(), nb.end());
      ASSERT_GT(nb.front(), 0.0f) << i;
      ASSERT_LE(nb.back() - nb.front(), s.max_depth_step * z) << i;
      z = nb[4];
      ASSERT_GE(z, s.min_depth_m) << i;
      ASSERT_LE(z, s.max_depth_m) << i;
    }
    const Eigen::Vector3d expected = frame.intrinsics.back_project(kp.x(), kp.y(), z);
    ASSERT_LT((f.points[i] - expected).norm(), 1e-9) << i;
  }
}

void expect_identical(const FrameFeatures& a, const FrameFeatures& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.detected, b.detected);
  EXPECT_EQ(a.sharpness, b.sharpness);
  EXPECT_EQ(a.descriptors.kind, b.descriptors.kind);
  EXPECT_EQ(a.descriptors.cols, b.descriptors.cols);
  EXPECT_EQ(a.descriptors.bytes, b.descriptors.bytes);
  EXPECT_EQ(a.descriptors.floats, b.descriptors.floats);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.keypoints[i], b.keypoints[i]) << i;
    ASSERT_EQ(a.points[i], b.points[i]) << i;
  }
}

TEST(FeatureType, NamesRoundTrip) {
  for (FeatureType t : {FeatureType::kOrb, FeatureType::kSift, FeatureType::kAkaze, FeatureType::kBrisk,
                        FeatureType::kSurf})
    EXPECT_EQ(parse_feature_type(feature_type_name(t)), t);
  EXPECT_STREQ(feature_type_name(FeatureType::kOrb), "orb");
  EXPECT_STREQ(feature_type_name(FeatureType::kSurf), "surf");
  EXPECT_EQ(parse_feature_type("SIFT"), FeatureType::kSift);
  EXPECT_THROW(parse_feature_type("freak"), InvalidArgument);
  EXPECT_THROW(parse_feature_type(""), InvalidArgument);
}

TEST(FeatureType, FreeTypesAreAvailable) {
  for (FeatureType t : kFreeTypes) EXPECT_TRUE(feature_type_available(t)) << feature_type_name(t);
}

TEST(FeatureExtractor, SurfAvailabilityIsConsistent) {
  FeatureSettings s = settings_for(FeatureType::kSurf);
  if (!feature_type_available(FeatureType::kSurf)) {
    try {
      FeatureExtractor ex(s);
      FAIL() << "SURF reported unavailable but the extractor was created";
    } catch (const InvalidArgument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("xfeatures2d"), std::string::npos) << what;
      EXPECT_NE(what.find("sift|orb|akaze|brisk"), std::string::npos) << what;
    }
    return;
  }
  const Frame frame = seven_scenes_frame(0);
  const FeatureExtractor ex(s);
  const FrameFeatures f = ex.extract(frame);
  EXPECT_EQ(f.descriptors.kind, Descriptors::Kind::kFloat);
  EXPECT_EQ(f.descriptors.cols, 64);
  EXPECT_GT(f.size(), 100u);
  expect_consistent(f, frame, s);
}

TEST(FeatureExtractor, OrbOnRealFrame) {
  const Frame frame = seven_scenes_frame(0);
  const FeatureSettings s;  // ORB, 1000
  const FeatureExtractor ex(s);
  const FrameFeatures f = ex.extract(frame);
  EXPECT_EQ(f.descriptors.kind, Descriptors::Kind::kBinary);
  EXPECT_EQ(f.descriptors.cols, 32);
  // Measured on frame 0: 987 detected, 752 with valid depth in range.
  EXPECT_GE(f.detected, 900u);
  EXPECT_LE(f.size(), 1000u);
  EXPECT_GE(f.size(), 600u);
  EXPECT_GT(f.sharpness, 0.0);
  EXPECT_DOUBLE_EQ(f.sharpness, image_sharpness(frame));
  expect_consistent(f, frame, s);
}

TEST(FeatureExtractor, SiftAkazeBriskOnRealFrame) {
  const Frame frame = seven_scenes_frame(0);
  struct Expect {
    FeatureType type;
    Descriptors::Kind kind;
    int cols;
    std::size_t min_features;
  };
  // Measured on frame 0: SIFT 887, AKAZE ~390, BRISK ~700 with valid depth.
  for (const Expect& e : {Expect{FeatureType::kSift, Descriptors::Kind::kFloat, 128, 600},
                          Expect{FeatureType::kAkaze, Descriptors::Kind::kBinary, 61, 200},
                          Expect{FeatureType::kBrisk, Descriptors::Kind::kBinary, 64, 400}}) {
    SCOPED_TRACE(feature_type_name(e.type));
    const FeatureSettings s = settings_for(e.type);
    const FrameFeatures f = FeatureExtractor(s).extract(frame);
    EXPECT_EQ(f.descriptors.kind, e.kind);
    EXPECT_EQ(f.descriptors.cols, e.cols);
    EXPECT_GE(f.size(), e.min_features);
    expect_consistent(f, frame, s);
  }
}

TEST(FeatureExtractor, MaxFeaturesIsACap) {
  const Frame frame = seven_scenes_frame(0);
  for (FeatureType t : kFreeTypes) {
    SCOPED_TRACE(feature_type_name(t));
    FeatureSettings s = settings_for(t);
    s.max_features = 150;
    const FrameFeatures f = FeatureExtractor(s).extract(frame);
    EXPECT_LE(f.detected, 150u);
    EXPECT_GE(f.detected, 140u);  // every detector finds far more than 150 on this frame
    expect_consistent(f, frame, s);
  }
}

TEST(FeatureExtractor, Deterministic) {
  const Frame frame = seven_scenes_frame(20);
  for (FeatureType t : kFreeTypes) {
    SCOPED_TRACE(feature_type_name(t));
    const FeatureExtractor a(settings_for(t)), b(settings_for(t));
    const FrameFeatures first = a.extract(frame);
    ASSERT_GT(first.size(), 100u);
    expect_identical(first, a.extract(frame));
    expect_identical(first, b.extract(frame));
  }
}

TEST(FeatureExtractor, RespectsColorOrderAndGrayInput) {
  const test::SevenScenesImages im = read_seven_scenes_images(0);
  cv::Mat rgb, gray;
  cv::cvtColor(im.color_bgr, rgb, cv::COLOR_BGR2RGB);
  cv::cvtColor(im.color_bgr, gray, cv::COLOR_BGR2GRAY);
  const PinholeIntrinsics k = seven_scenes_intrinsics();
  const Frame bgr_frame = frame_from_mats(im.color_bgr, im.depth_mm, ColorOrder::kBGR, k, 0);
  const FeatureExtractor ex;
  const FrameFeatures ref = ex.extract(bgr_frame);
  expect_identical(ref, ex.extract(frame_from_mats(rgb, im.depth_mm, ColorOrder::kRGB, k, 0)));
  expect_identical(ref, ex.extract(frame_from_mats(gray, im.depth_mm, ColorOrder::kBGR, k, 0)));
  // The same RGB pixels labelled BGR are another gray image: other features.
  const FrameFeatures wrong = ex.extract(frame_from_mats(rgb, im.depth_mm, ColorOrder::kBGR, k, 0));
  EXPECT_TRUE(wrong.size() != ref.size() || wrong.descriptors.bytes != ref.descriptors.bytes);
}

TEST(FeatureExtractor, WrapsStridedViewWithoutCopy) {
  // A frame whose views point into a larger buffer (row stride > width): the region of
  // interest of a cv::Mat, as a non-owning frame.
  const test::SevenScenesImages im = read_seven_scenes_images(0);
  cv::Mat big_color(im.color_bgr.rows, im.color_bgr.cols + 16, CV_8UC3, cv::Scalar(255, 0, 255));
  im.color_bgr.copyTo(big_color(cv::Rect(0, 0, im.color_bgr.cols, im.color_bgr.rows)));
  const cv::Mat roi = big_color(cv::Rect(0, 0, im.color_bgr.cols, im.color_bgr.rows));
  Frame f = frame_from_mats(im.color_bgr, im.depth_mm, ColorOrder::kBGR, seven_scenes_intrinsics(), 0);
  const FeatureExtractor ex;
  const FrameFeatures ref = ex.extract(f);
  f.color = ImageView<const std::uint8_t>(roi.data, roi.cols, roi.rows, 3, std::ptrdiff_t(roi.step[0]));
  expect_identical(ref, ex.extract(f));
}

TEST(FeatureExtractor, UniformImageGivesNoFeatures) {
  const test::SevenScenesImages im = read_seven_scenes_images(0);
  const cv::Mat flat(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  const Frame frame = frame_from_mats(flat, im.depth_mm, ColorOrder::kBGR, seven_scenes_intrinsics(), 7);
  for (FeatureType t : kFreeTypes) {
    SCOPED_TRACE(feature_type_name(t));
    FrameFeatures f;
    ASSERT_NO_THROW(f = FeatureExtractor(settings_for(t)).extract(frame));
    EXPECT_EQ(f.size(), 0u);
    EXPECT_EQ(f.detected, 0u);
    EXPECT_TRUE(f.descriptors.empty());
    EXPECT_TRUE(f.keypoints.empty());
    EXPECT_EQ(f.frame_index, 7u);
    EXPECT_EQ(f.sharpness, 0.0);
  }
}

TEST(FeatureExtractor, TinyImagesGiveNoFeatures) {
  // Random texture, valid depth, but too small to describe anything (BRISK's pyramid would fail).
  for (int side : {1, 2, 5, 31}) {
    cv::Mat color(side, side, CV_8UC3), depth(side, side, CV_16UC1, cv::Scalar(1500));
    cv::randu(color, 0, 255);
    PinholeIntrinsics k = seven_scenes_intrinsics();
    k.width = k.height = side;
    const Frame frame = frame_from_mats(color, depth, ColorOrder::kBGR, k, 0);
    for (FeatureType t : kFreeTypes) {
      SCOPED_TRACE(std::string(feature_type_name(t)) + " " + std::to_string(side));
      FrameFeatures f;
      ASSERT_NO_THROW(f = FeatureExtractor(settings_for(t)).extract(frame));
      EXPECT_EQ(f.size(), 0u);
      EXPECT_GE(f.sharpness, 0.0);
    }
  }
}

TEST(FeatureExtractor, InvalidDepthGivesNoPoints) {
  const test::SevenScenesImages im = read_seven_scenes_images(0);
  const cv::Mat zeros(im.depth_mm.size(), CV_16UC1, cv::Scalar(0));
  const Frame frame = frame_from_mats(im.color_bgr, zeros, ColorOrder::kBGR, seven_scenes_intrinsics(), 0);
  for (FeatureType t : kFreeTypes) {
    SCOPED_TRACE(feature_type_name(t));
    const FrameFeatures f = FeatureExtractor(settings_for(t)).extract(frame);
    EXPECT_GT(f.detected, 100u);  // the image has texture; only the depth is missing
    EXPECT_EQ(f.size(), 0u);
    EXPECT_TRUE(f.keypoints.empty());
    EXPECT_EQ(f.descriptors.rows, 0);
  }
  // A frame without any depth image behaves the same.
  Frame no_depth = frame;
  no_depth.depth = DepthView{};
  const FrameFeatures f = FeatureExtractor().extract(no_depth);
  EXPECT_GT(f.detected, 100u);
  EXPECT_EQ(f.size(), 0u);
}

TEST(FeatureExtractor, DepthRangeFilters) {
  const Frame frame = seven_scenes_frame(0);
  FeatureSettings s;
  const FrameFeatures all = FeatureExtractor(s).extract(frame);
  s.min_depth_m = 1.0f;
  s.max_depth_m = 2.0f;
  const FrameFeatures near = FeatureExtractor(s).extract(frame);
  EXPECT_EQ(near.detected, all.detected);
  EXPECT_LT(near.size(), all.size());
  EXPECT_GT(near.size(), 0u);
  expect_consistent(near, frame, s);
  for (const Eigen::Vector3d& p : near.points) {
    EXPECT_GE(p.z(), 1.0 - 1e-6);
    EXPECT_LE(p.z(), 2.0 + 1e-6);
  }
}

TEST(FeatureExtractor, KeypointsOnDepthEdgesAreDropped) {
  // The real frame's depth with a step of 1 m at column 320: no kept keypoint near the step.
  test::SevenScenesImages im = read_seven_scenes_images(0);
  cv::Mat stepped = im.depth_mm.clone();
  stepped.colRange(320, 640) += cv::Scalar(1000);
  const Frame frame = frame_from_mats(im.color_bgr, stepped, ColorOrder::kBGR, seven_scenes_intrinsics(), 0);
  FeatureSettings s;
  const FrameFeatures on = FeatureExtractor(s).extract(frame);
  for (const Eigen::Vector2f& kp : on.keypoints) EXPECT_GT(std::abs(std::lround(kp.x()) - 319.5), 1.0);
  s.max_depth_step = 0.0f;  // off: nearest depth pixel, edges kept
  const FrameFeatures off = FeatureExtractor(s).extract(frame);
  EXPECT_GT(off.size(), on.size());
}

TEST(FeatureExtractor, DepthOfAnotherSizeIsScaled) {
  // Half-resolution depth (every other pixel) with the intrinsics of the half-size image: the
  // keypoints stay in color pixels, the points agree with the full-resolution ones.
  const test::SevenScenesImages im = read_seven_scenes_images(0);
  cv::Mat half;
  cv::resize(im.depth_mm, half, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
  PinholeIntrinsics k_half = seven_scenes_intrinsics();
  k_half.fx /= 2;
  k_half.fy /= 2;
  k_half.cx = (k_half.cx + 0.5) / 2 - 0.5;
  k_half.cy = (k_half.cy + 0.5) / 2 - 0.5;
  k_half.width = 320;
  k_half.height = 240;
  const Frame full = seven_scenes_frame(0);
  const Frame frame = frame_from_mats(im.color_bgr, half, ColorOrder::kBGR, k_half, 0);
  const FeatureExtractor ex;
  const FrameFeatures ref = ex.extract(full);
  const FrameFeatures f = ex.extract(frame);
  EXPECT_EQ(f.detected, ref.detected);
  ASSERT_GT(f.size(), ref.size() * 8 / 10);
  // Same detections, so match the keypoints by position and compare their 3D points: the
  // depth pixel is at most one full-resolution pixel away, so most agree within 2 cm.
  std::size_t close = 0, compared = 0;
  std::size_t j = 0;  // both lists are subsequences of the same detections, in order
  for (std::size_t i = 0; i < f.size(); ++i) {
    std::size_t k = j;
    while (k < ref.size() && ref.keypoints[k] != f.keypoints[i]) ++k;
    if (k == ref.size()) continue;  // valid in the half-size depth only
    j = k + 1;
    ++compared;
    if ((f.points[i] - ref.points[k]).norm() < 0.02) ++close;
  }
  EXPECT_GT(compared, f.size() * 8 / 10);
  EXPECT_GT(close, compared * 8 / 10);
}

TEST(FeatureExtractor, BadArgumentsThrow) {
  auto with = [](auto change) {
    FeatureSettings s;
    change(s);
    return s;
  };
  EXPECT_THROW(FeatureExtractor(with([](FeatureSettings& s) { s.max_features = 0; })), InvalidArgument);
  EXPECT_THROW(FeatureExtractor(with([](FeatureSettings& s) { s.min_depth_m = 0.0f; })), InvalidArgument);
  EXPECT_THROW(FeatureExtractor(with([](FeatureSettings& s) { s.max_depth_m = 0.05f; })), InvalidArgument);
  EXPECT_THROW(FeatureExtractor(with([](FeatureSettings& s) { s.orb_scale_factor = 1.0f; })), InvalidArgument);

  const FeatureExtractor ex;
  Frame no_color = seven_scenes_frame(0);
  no_color.color = {};
  EXPECT_THROW(ex.extract(no_color), InvalidArgument);
  EXPECT_THROW(image_sharpness(no_color), InvalidArgument);
  Frame no_k = seven_scenes_frame(0);
  no_k.intrinsics = {};
  EXPECT_THROW(ex.extract(no_k), InvalidArgument);
}

TEST(ImageSharpness, BlurLowersIt) {
  const test::SevenScenesImages im = read_seven_scenes_images(0);
  cv::Mat blurred;
  cv::GaussianBlur(im.color_bgr, blurred, cv::Size(0, 0), 2.0);
  const PinholeIntrinsics k = seven_scenes_intrinsics();
  const double sharp = image_sharpness(frame_from_mats(im.color_bgr, im.depth_mm, ColorOrder::kBGR, k, 0));
  const double soft = image_sharpness(frame_from_mats(blurred, im.depth_mm, ColorOrder::kBGR, k, 0));
  EXPECT_GT(sharp, 0.0);
  EXPECT_LT(soft, 0.5 * sharp);
  const cv::Mat flat(480, 640, CV_8UC3, cv::Scalar(40, 90, 200));
  EXPECT_EQ(image_sharpness(frame_from_mats(flat, im.depth_mm, ColorOrder::kBGR, k, 0)), 0.0);
}

TEST(FeatureExtractor, SharpnessCanBeSkipped) {
  FeatureSettings s;
  s.compute_sharpness = false;
  EXPECT_EQ(FeatureExtractor(s).extract(seven_scenes_frame(0)).sharpness, 0.0);
}

}  // namespace
}  // namespace ifs
