// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/core/decorators.hpp>
#include <ifs/core/error.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/core/ransac.hpp>
#include <ifs/opencv/folder_sources.hpp>
#include <ifs/opencv/klt.hpp>

#include "feature_fixtures.hpp"

namespace ifs {
namespace {

constexpr double kDeg = 57.29577951308232;  // degrees per radian

// Frames 0 and `last` of 7scenes-seq through the library's reader (color intrinsics set).
std::vector<Frame> seven_scenes_frames(std::size_t last) {
  auto src = std::make_unique<RangeSource>(open_7scenes(test::data("7scenes-seq").string()),
                                           RangeOptions{0, last, last});
  std::vector<Frame> out;
  while (auto f = src->next()) out.push_back(*f);
  return out;
}

Pose ground_truth_0_to(int i) {
  const Eigen::Matrix4d T = test::seven_scenes_pose(0).inverse() * test::seven_scenes_pose(i);
  Pose p = Pose::Identity();
  p.matrix() = T;
  return p;
}

TEST(Klt, SevenScenesFrames0To3MatchGroundTruth) {
  const auto frames = seven_scenes_frames(3);
  ASSERT_EQ(frames.size(), 2u);
  ASSERT_EQ(frames[1].index, 3u);
  ASSERT_FALSE(frames[0].color_registered());
  const KltTracker klt;
  const KltResult r = klt.track_detailed(frames[0], frames[1]);
  const std::size_t n = r.correspondences.size();
  std::printf("[ klt ] 0->3: %zu corners, %zu tracked, %zu pass forward-backward, %zu with depth\n", r.corners(),
              r.tracked(), r.fb_passed(), n);
  EXPECT_GE(r.corners(), 300u);
  EXPECT_LE(r.corners(), 500u);
  EXPECT_GE(r.tracked(), r.corners() * 9 / 10);
  EXPECT_GE(r.fb_passed(), r.tracked() * 8 / 10);
  EXPECT_GE(n, 150u);
  ASSERT_EQ(r.track_of.size(), n);
  ASSERT_EQ(r.correspondences.candidate.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    const KltTrack& t = r.tracks[std::size_t(r.track_of[i])];
    EXPECT_TRUE(t.lifted && t.fb_ok && t.tracked);
    EXPECT_LE(t.fb_error_px, 1.0f);
  }
  for (const KltTrack& t : r.tracks) {
    if (t.fb_ok) {
      EXPECT_LT((t.candidate_px - t.origin_px).norm(), 60.0f);  // 3 frames of hand motion
    }
  }

  // Deterministic, and track() gives the same correspondences.
  const Correspondences again = klt.track(frames[0], frames[1]);
  ASSERT_EQ(again.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(again.origin[i], r.correspondences.origin[i]);
    EXPECT_EQ(again.candidate[i], r.correspondences.candidate[i]);
  }

  const RigidResult est = RansacSvdEstimator{}.estimate(r.correspondences);
  ASSERT_TRUE(est.valid) << est.failure;
  const Pose gt = ground_truth_0_to(3);
  const Pose d = gt.inverse() * est.T_origin_candidate;
  const double t_err = d.translation().norm();
  const double r_err = rotation_angle_rad(d.linear()) * kDeg;
  std::printf("[ klt ] 0->3 RANSAC: %d/%d inliers, rmse %.1f mm; vs ground truth (motion %.1f mm, %.2f deg): "
              "%.1f mm, %.2f deg\n",
              est.inliers, est.correspondences, 1000.0 * est.inlier_rmse_m, 1000.0 * gt.translation().norm(),
              rotation_angle_rad(gt.linear()) * kDeg, 1000.0 * t_err, r_err);
  EXPECT_GE(est.inliers, int(n / 2));
  EXPECT_LT(t_err, 0.03);
  EXPECT_LT(r_err, 2.0);
}

// A wider pair (half a second of hand motion) with the default settings.
TEST(Klt, SevenScenesFrames0To15MatchGroundTruth) {
  const auto frames = seven_scenes_frames(15);
  ASSERT_EQ(frames.size(), 2u);
  const KltResult r = KltTracker{}.track_detailed(frames[0], frames[1]);
  const RigidResult est = RansacSvdEstimator{}.estimate(r.correspondences);
  ASSERT_TRUE(est.valid) << est.failure;
  const Pose gt = ground_truth_0_to(15);
  const Pose d = gt.inverse() * est.T_origin_candidate;
  std::printf("[ klt ] 0->15: %zu corners, %zu pass forward-backward, %zu with depth, %d inliers; motion %.1f mm, "
              "%.2f deg; error %.1f mm, %.2f deg\n",
              r.corners(), r.fb_passed(), r.correspondences.size(), est.inliers, 1000.0 * gt.translation().norm(),
              rotation_angle_rad(gt.linear()) * kDeg, 1000.0 * d.translation().norm(),
              rotation_angle_rad(d.linear()) * kDeg);
  EXPECT_GE(r.correspondences.size(), 100u);
  EXPECT_LT(d.translation().norm(), 0.03);
  EXPECT_LT(rotation_angle_rad(d.linear()) * kDeg, 2.0);
}

TEST(Klt, SameFrameGivesIdentity) {
  const auto frames = seven_scenes_frames(3);
  const KltResult r = KltTracker{}.track_detailed(frames[0], frames[0]);
  ASSERT_GE(r.correspondences.size(), 150u);
  for (std::size_t i = 0; i < r.correspondences.size(); ++i)
    EXPECT_LT((r.correspondences.origin[i] - r.correspondences.candidate[i]).norm(), 1e-3);
  const RigidResult est = RansacSvdEstimator{}.estimate(r.correspondences);
  ASSERT_TRUE(est.valid);
  EXPECT_LT(est.T_origin_candidate.translation().norm(), 1e-3);
}

Frame uniform_frame(int w, int h, std::uint8_t gray) {
  FramePixels px;
  px.color = Image<std::uint8_t>(w, h, 3, gray);
  px.depth_raw = Image<std::uint16_t>(w, h, 1, 1000);
  return make_owning_frame(std::move(px), ColorOrder::kBGR, 0.001, test::seven_scenes_intrinsics(), 0, 0.0);
}

TEST(Klt, UniformImageGivesNoCorners) {
  const Frame f = uniform_frame(640, 480, 128);
  const KltResult r = KltTracker{}.track_detailed(f, f);
  EXPECT_EQ(r.corners(), 0u);
  EXPECT_EQ(r.correspondences.size(), 0u);
  EXPECT_EQ(KltTracker{}.track(f, uniform_frame(640, 480, 40)).size(), 0u);
  const Frame tiny = uniform_frame(16, 16, 0);
  EXPECT_EQ(KltTracker{}.track(tiny, tiny).size(), 0u);
  // And the estimator reports the empty input instead of failing.
  EXPECT_FALSE(RansacSvdEstimator{}.estimate(Correspondences{}).valid);
}

TEST(Klt, BadInputThrows) {
  const Frame a = uniform_frame(640, 480, 1), b = uniform_frame(320, 240, 1);
  EXPECT_THROW(KltTracker{}.track(a, b), InvalidArgument);
  KltSettings s;
  s.window_px = 20;
  EXPECT_THROW(KltTracker{s}.track(a, a), InvalidArgument);
  s = KltSettings{};
  s.max_corners = 0;
  EXPECT_THROW(KltTracker{s}.track(a, a), InvalidArgument);
  Frame no_color = a;
  no_color.color = {};
  EXPECT_THROW(KltTracker{}.track(no_color, a), InvalidArgument);
}

}  // namespace
}  // namespace ifs
