// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/pipeline/decorators.hpp>
#include <ifs/core/error.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/registration/ransac.hpp>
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

// RANSAC on r's correspondences against the ground truth 0 -> i (fails the test when invalid).
struct GroundTruthError {
  int inliers = 0;
  double t_m = 0.0, r_deg = 0.0;
};
GroundTruthError error_to_ground_truth(const KltResult& r, int i) {
  const RigidResult est = RansacSvdEstimator{}.estimate(r.correspondences);
  EXPECT_TRUE(est.valid) << est.failure;
  const Pose d = ground_truth_0_to(i).inverse() * est.T_origin_candidate;
  return {est.inliers, d.translation().norm(), rotation_angle_rad(d.linear()) * kDeg};
}

// A wider pair (half a second of hand motion) with the default settings.
TEST(Klt, SevenScenesFrames0To15MatchGroundTruth) {
  const auto frames = seven_scenes_frames(15);
  ASSERT_EQ(frames.size(), 2u);
  const KltResult r = KltTracker{}.track_detailed(frames[0], frames[1]);
  const GroundTruthError e = error_to_ground_truth(r, 15);
  const Pose gt = ground_truth_0_to(15);
  std::printf("[ klt ] 0->15: %zu corners, %zu pass forward-backward, %zu with depth, %d inliers; motion %.1f mm, "
              "%.2f deg; error %.1f mm, %.2f deg\n",
              r.corners(), r.fb_passed(), r.correspondences.size(), e.inliers, 1000.0 * gt.translation().norm(),
              rotation_angle_rad(gt.linear()) * kDeg, 1000.0 * e.t_m, e.r_deg);
  EXPECT_GE(r.correspondences.size(), 100u);
  EXPECT_LT(e.t_m, 0.03);
  EXPECT_LT(e.r_deg, 2.0);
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


// ---- KltChain --------------------------------------------------------------------------------

// A deterministic texture (smoothed noise: corners everywhere, no repetition) on a canvas large
// enough for `frames` crops of 640x480 moved by (dx, dy) pixels per frame. Frame k is the crop
// at (k dx, k dy): a point at (x, y) of frame 0 is at (x - k dx, y - k dy) in frame k, which is
// what a camera translating parallel to a fronto-parallel plane sees. Depth: the plane at 1.5 m,
// color registered to depth.
struct ShiftedTexture {
  static constexpr int kW = 640, kH = 480;
  static constexpr double kDepthM = 1.5;
  int dx, dy;
  cv::Mat canvas;
  ShiftedTexture(int dx_, int dy_, int frames) : dx(dx_), dy(dy_) {
    // Noise smoothed at three scales, so that every pyramid level has texture to track.
    const cv::Size size(kW + dx * frames + 1, kH + dy * frames + 1);
    cv::Mat sum = cv::Mat::zeros(size, CV_32F);
    cv::RNG rng(12345);
    for (const double sigma : {1.5, 4.0, 10.0}) {
      cv::Mat noise(size, CV_32F), smooth;
      rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
      cv::GaussianBlur(noise, smooth, cv::Size(0, 0), sigma);
      cv::normalize(smooth, smooth, -1.0, 1.0, cv::NORM_MINMAX);
      sum += smooth;
    }
    cv::normalize(sum, sum, 0, 255, cv::NORM_MINMAX);
    sum.convertTo(canvas, CV_8U);
  }
  Frame frame(int k) const {
    cv::Mat gray = canvas(cv::Rect(k * dx, k * dy, kW, kH)).clone(), color;
    cv::cvtColor(gray, color, cv::COLOR_GRAY2BGR);
    const cv::Mat depth(kH, kW, CV_16UC1, cv::Scalar(int(kDepthM * 1000)));
    return test::frame_from_mats(color, depth, ColorOrder::kBGR, test::seven_scenes_intrinsics(), std::size_t(k));
  }
};

// How the lifted tracks of r compare with the true shift (sx, sy) of the candidate.
struct ShiftCheck {
  std::size_t interior = 0;        // lifted tracks whose ends are both >= 11 px from the border
  std::size_t interior_exact = 0;  // ...and KLT put within 0.05 px of it
  float worst_px = 0.0f;           // the largest miss of any lifted track
};
ShiftCheck check_shift(const KltResult& r, float sx, float sy) {
  // Within half a window (21 px) of the border, KLT's window reaches outside the image (OpenCV
  // replicates the border), so those tracks are biased by a fraction of a pixel.
  constexpr float kMargin = 11.0f;
  ShiftCheck c;
  auto interior = [](const Eigen::Vector2f& p) {
    return p.x() >= kMargin && p.y() >= kMargin && p.x() <= ShiftedTexture::kW - 1 - kMargin &&
           p.y() <= ShiftedTexture::kH - 1 - kMargin;
  };
  for (const int i : r.track_of) {
    const KltTrack& t = r.tracks[std::size_t(i)];
    const Eigen::Vector2f truth = t.origin_px + Eigen::Vector2f(sx, sy);
    const float miss = (t.candidate_px - truth).norm();
    c.worst_px = std::max(c.worst_px, miss);
    // The shift is monotonic: a track whose two ends are interior stayed interior in between.
    if (interior(t.origin_px) && interior(truth)) {
      ++c.interior;
      c.interior_exact += miss <= 0.05f;
    }
  }
  return c;
}

// Corners of r whose true end (shift (sx, sy)) is inside the image, >= 11 px from the border.
std::size_t corners_still_inside(const KltResult& r, float sx, float sy) {
  std::size_t n = 0;
  for (const KltTrack& t : r.tracks) {
    const Eigen::Vector2f p = t.origin_px + Eigen::Vector2f(sx, sy);
    n += p.x() >= 11 && p.y() >= 11 && p.x() <= ShiftedTexture::kW - 12 && p.y() <= ShiftedTexture::kH - 12;
  }
  return n;
}

TEST(KltChain, RecoversAShiftTooLargeForDirectKlt) {
  // (16, 4) px per frame is well inside the pyramid's reach (21 px window, 3 levels above the
  // image: about 10 px at the top level, 80 px in the image); 12 frames, (192, 48) px, are not.
  constexpr int kFrames = 12, kDx = 16, kDy = 4;
  const ShiftedTexture tex(kDx, kDy, kFrames);
  std::vector<std::shared_ptr<const Frame>> frames;
  KltChain chain;
  for (int k = 0; k <= kFrames; ++k) {
    frames.push_back(std::make_shared<const Frame>(tex.frame(k)));
    chain.add(frames.back());
  }
  const Frame& origin = *frames[0];
  for (int k = 1; k <= kFrames; ++k) {
    const KltResult r = chain.track_detailed(origin, *frames[std::size_t(k)]);
    const float sx = -float(k * kDx), sy = -float(k * kDy);
    ASSERT_GE(r.corners(), 300u);
    EXPECT_EQ(r.steps, std::size_t(k));
    // Every lifted track away from the border is at the true position to 0.05 px (measured:
    // all of them, every frame), and none is off by more than the forward-backward bound...
    const ShiftCheck c = check_shift(r, sx, sy);
    EXPECT_EQ(c.interior_exact, c.interior) << "frame " << k;
    EXPECT_LE(c.worst_px, 1.0f) << "frame " << k;
    // ...and they are nearly all the corners still inside (the others left the image on the way).
    const std::size_t inside_now = corners_still_inside(r, sx, sy);
    EXPECT_GE(c.interior, inside_now * 95 / 100) << "frame " << k << ": " << inside_now << " corners inside";
    EXPECT_LE(r.correspondences.size(), r.fb_passed());

    // The 3D correspondences give the camera's translation (k * shift * z / f).
    const RigidResult est = RansacSvdEstimator{}.estimate(r.correspondences);
    ASSERT_TRUE(est.valid) << "frame " << k << ": " << est.failure;
    const Eigen::Vector3d t_true(k * kDx * ShiftedTexture::kDepthM / 585.0, k * kDy * ShiftedTexture::kDepthM / 585.0, 0.0);
    EXPECT_LT((est.T_origin_candidate.translation() - t_true).norm(), 1e-3) << "frame " << k;
    EXPECT_LT(rotation_angle_rad(est.T_origin_candidate.linear()) * kDeg, 0.05);

    // Direct KLT: the same at one step; across the whole shift it finds (nearly) nothing.
    const KltResult d = KltTracker{}.track_detailed(origin, *frames[std::size_t(k)]);
    const ShiftCheck cd = check_shift(d, sx, sy);
    if (k == 1) {
      EXPECT_EQ(cd.interior_exact, c.interior_exact);
    }
    if (k == kFrames) {
      std::printf("[ klt ] shift (%d, %d) px over %d frames: chain %zu lifted tracks, %zu within 0.05 px of %zu "
                  "away from the border (worst %.2f px); direct %zu lifted, %zu within 0.05 px\n",
                  k * kDx, k * kDy, k, r.correspondences.size(), c.interior_exact, c.interior, c.worst_px,
                  d.correspondences.size(), cd.interior_exact);
      EXPECT_LT(cd.interior_exact * 10, c.interior_exact);
    }
  }
  // Incremental: one step per frame for the whole window.
  EXPECT_EQ(chain.steps_computed(), std::size_t(kFrames));
}

// Chain length 1 (the consecutive selector, or no frame added in between) is direct KLT, exactly.
TEST(KltChain, OneStepIsExactlyDirectKlt) {
  const auto frames = seven_scenes_frames(3);
  const KltResult d = KltTracker{}.track_detailed(frames[0], frames[1]);
  KltChain chain;
  chain.add(std::make_shared<const Frame>(frames[0]));  // held only for the call: never between the two
  const KltResult c = chain.track_detailed(frames[0], frames[1]);
  EXPECT_EQ(c.steps, 1u);
  ASSERT_EQ(c.tracks.size(), d.tracks.size());
  for (std::size_t i = 0; i < d.tracks.size(); ++i) {
    EXPECT_EQ(c.tracks[i].origin_px, d.tracks[i].origin_px);
    EXPECT_EQ(c.tracks[i].candidate_px, d.tracks[i].candidate_px);
    EXPECT_EQ(c.tracks[i].fb_error_px, d.tracks[i].fb_error_px);
    EXPECT_EQ(c.tracks[i].tracked, d.tracks[i].tracked);
    EXPECT_EQ(c.tracks[i].fb_ok, d.tracks[i].fb_ok);
    EXPECT_EQ(c.tracks[i].lifted, d.tracks[i].lifted);
  }
  ASSERT_EQ(c.correspondences.size(), d.correspondences.size());
  for (std::size_t i = 0; i < d.correspondences.size(); ++i) {
    EXPECT_EQ(c.correspondences.origin[i], d.correspondences.origin[i]);
    EXPECT_EQ(c.correspondences.candidate[i], d.correspondences.candidate[i]);
  }
  EXPECT_EQ(c.track_of, d.track_of);
}

// Each frame's step is computed once per origin, whatever order the candidates come in; a
// stride-like jump goes through the frames skipped; a new origin restarts the chain.
TEST(KltChain, StepsAreComputedOncePerOriginAndReused) {
  const ShiftedTexture tex(6, 2, 12);
  std::vector<std::shared_ptr<const Frame>> frames;
  KltChain chain;
  for (int k = 0; k <= 12; ++k) {
    frames.push_back(std::make_shared<const Frame>(tex.frame(k)));
    chain.add(frames.back());
  }
  EXPECT_EQ(chain.frames_held(), 13u);
  // Stride: origin 0 straight to frame 5 goes through 1..4.
  const KltResult to5 = chain.track_detailed(*frames[0], *frames[5]);
  EXPECT_EQ(to5.steps, 5u);
  EXPECT_EQ(chain.steps_computed(), 5u);
  // Frames 1..5 again (the IFS's order): all kept, nothing recomputed, the same result.
  for (int k = 1; k <= 5; ++k) EXPECT_EQ(chain.track_detailed(*frames[0], *frames[std::size_t(k)]).steps, std::size_t(k));
  EXPECT_EQ(chain.steps_computed(), 5u);
  const KltResult again = chain.track_detailed(*frames[0], *frames[5]);
  ASSERT_EQ(again.correspondences.size(), to5.correspondences.size());
  for (std::size_t i = 0; i < again.correspondences.size(); ++i)
    EXPECT_EQ(again.correspondences.candidate[i], to5.correspondences.candidate[i]);
  // Further on: only the new steps.
  EXPECT_EQ(chain.track_detailed(*frames[0], *frames[8]).steps, 8u);
  EXPECT_EQ(chain.steps_computed(), 8u);
  EXPECT_EQ(chain.chains(), 1u);

  // The origin moves to frame 5: a new chain from it, 5 -> 6 -> 7. The old one is kept while
  // frame 0 is held, and dropped once it is released.
  const KltResult from5 = chain.track_detailed(*frames[5], *frames[7]);
  EXPECT_EQ(from5.steps, 2u);
  EXPECT_EQ(chain.steps_computed(), 10u);
  const ShiftCheck c5 = check_shift(from5, -12.0f, -4.0f);
  EXPECT_EQ(c5.interior_exact, c5.interior);
  EXPECT_GT(from5.correspondences.size(), 200u);
  EXPECT_EQ(chain.chains(), 2u);
  frames[0].reset();
  EXPECT_EQ(chain.frames_held(), 12u);
  chain.track_detailed(*frames[5], *frames[6]);
  EXPECT_EQ(chain.chains(), 1u);
  EXPECT_EQ(chain.steps_computed(), 10u);

  // A released frame between origin and candidate is stepped over (frames 8 and 9 here).
  frames[8].reset();
  frames[9].reset();
  const KltResult over = chain.track_detailed(*frames[5], *frames[10]);
  EXPECT_EQ(over.steps, 3u);  // 7 (kept) -> 10
  const ShiftCheck co = check_shift(over, -30.0f, -10.0f);
  EXPECT_EQ(co.interior_exact, co.interior);
  EXPECT_GT(co.interior, 200u);

  chain.clear();
  EXPECT_EQ(chain.frames_held(), 0u);
  EXPECT_EQ(chain.chains(), 0u);
}

TEST(KltChain, BadInputThrows) {
  const Frame a = uniform_frame(640, 480, 1), small = uniform_frame(320, 240, 1);
  KltChain chain;
  EXPECT_THROW(chain.add(nullptr), InvalidArgument);
  auto f3 = std::make_shared<Frame>(a);
  f3->index = 3;
  chain.add(f3);
  EXPECT_THROW(chain.add(f3), InvalidArgument);  // not above the last index
  Frame later = a;
  later.index = 4;
  EXPECT_THROW(chain.track(later, *f3), InvalidArgument);  // the candidate must come after the origin
  EXPECT_THROW(chain.track(*f3, *f3), InvalidArgument);
  Frame small5 = small;
  small5.index = 5;
  EXPECT_THROW(chain.track(*f3, small5), InvalidArgument);
  Frame no_color = later;
  no_color.color = {};
  EXPECT_THROW(chain.track(*f3, no_color), InvalidArgument);
  KltSettings s;
  s.window_px = 4;
  EXPECT_THROW(KltChain{s}, InvalidArgument);
  // A uniform image: no corners, an empty result that still counts its steps.
  EXPECT_EQ(chain.track_detailed(*f3, later).correspondences.size(), 0u);
  EXPECT_EQ(chain.track_detailed(*f3, later).steps, 1u);
}

// The 7-Scenes pair 0 -> 15 of the direct test above, through frames 1..14.
TEST(KltChain, SevenScenesFrames0To15ThroughTheFramesBetween) {
  auto src = open_7scenes(test::data("7scenes-seq").string());
  std::vector<std::shared_ptr<const Frame>> frames;
  KltChain chain;
  for (int k = 0; k <= 15; ++k) {
    auto f = src->next();
    ASSERT_TRUE(f);
    frames.push_back(std::make_shared<const Frame>(std::move(*f)));
    chain.add(frames.back());
  }
  const KltResult r = chain.track_detailed(*frames[0], *frames[15]);
  EXPECT_EQ(r.steps, 15u);
  const GroundTruthError e = error_to_ground_truth(r, 15);
  std::printf("[ klt ] chain 0->15: %zu corners, %zu pass every forward-backward check, %zu with depth, %d inliers; "
              "error %.1f mm, %.2f deg\n",
              r.corners(), r.fb_passed(), r.correspondences.size(), e.inliers, 1000.0 * e.t_m, e.r_deg);
  EXPECT_GE(r.correspondences.size(), 100u);
  EXPECT_LT(e.t_m, 0.03);
  EXPECT_LT(e.r_deg, 2.0);
}

}  // namespace
}  // namespace ifs
