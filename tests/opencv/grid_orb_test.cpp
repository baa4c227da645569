// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The grid ORB detector (src/opencv/grid_orb.hpp, internal) and ORB through the extractor with
// either detector: on an exactly known synthetic image, on real 7-Scenes frames and on a real
// frame with its contrast scaled down 4x.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <set>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/core/error.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/registration/ransac.hpp>

#include "../../src/opencv/grid_orb.hpp"
#include "opencv/feature_fixtures.hpp"

namespace ifs {
namespace {

using detail::GridOrbParams;

cv::Mat gray_of(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}

cv::Mat real_gray(int i) { return gray_of(test::read_seven_scenes_images(i).color_bgr); }

/// cv::ORB as FeatureSettings' kOpenCv creates it.
cv::Ptr<cv::ORB> opencv_orb(const FeatureSettings& s = {}) {
  return cv::ORB::create(s.max_features, s.orb_scale_factor, s.orb_levels, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31,
                         s.orb_fast_threshold);
}

std::vector<cv::KeyPoint> opencv_keypoints(const cv::Mat& gray) {
  std::vector<cv::KeyPoint> kps;
  opencv_orb()->detect(gray, kps);
  return kps;
}

/// How many cells of a cols x rows grid over the image hold a keypoint.
int occupied_cells(const std::vector<cv::KeyPoint>& kps, cv::Size image, int cols = 8, int rows = 6) {
  std::set<int> cells;
  for (const cv::KeyPoint& k : kps)
    cells.insert(int(k.pt.y * float(rows) / float(image.height)) * cols + int(k.pt.x * float(cols) / float(image.width)));
  return int(cells.size());
}

/// Contrast scaled by `factor` about gray level 128 (every channel).
cv::Mat low_contrast(const cv::Mat& image, double factor) {
  cv::Mat out;
  image.convertTo(out, -1, factor, 128.0 * (1.0 - factor));
  return out;
}

// The synthetic image: gray 128 with 12x12 squares every 40 px; those left of x = 320 at 208
// (contrast 80), those right of it at 140 (contrast 12: below FAST's 20, above its 7).
constexpr int kPitch = 40, kSide = 12, kSplitX = 320;

cv::Mat squares_image() {
  cv::Mat img(480, 640, CV_8UC1, cv::Scalar(128));
  for (int y = kPitch; y + kSide < img.rows; y += kPitch)
    for (int x = kPitch; x + kSide < img.cols; x += kPitch)
      img(cv::Rect(x, y, kSide, kSide)).setTo(x < kSplitX ? 208 : 140);
  return img;
}

/// Distance [level-0 px] from `p` to the nearest square corner of squares_image().
double to_nearest_square_corner(const cv::Point2f& p) {
  double best = 1e9;
  for (int y = kPitch; y + kSide < 480; y += kPitch)
    for (int x = kPitch; x + kSide < 640; x += kPitch)
      for (int cy : {y, y + kSide - 1})
        for (int cx : {x, x + kSide - 1}) best = std::min(best, std::hypot(double(p.x) - cx, double(p.y) - cy));
  return best;
}

TEST(GridOrb, LevelBudgetsFollowTheAreaAndSumToTheMaximum) {
  GridOrbParams p;
  const std::vector<int> b = detail::grid_orb_level_budgets(p);
  ASSERT_EQ(b.size(), 8u);
  EXPECT_EQ(std::accumulate(b.begin(), b.end(), 0), 1000);
  // ratio 1 / 1.2^2: 1000 * (1 - 0.694) / (1 - 0.694^8) = 323 on level 0.
  EXPECT_NEAR(b[0], 323, 1);
  for (std::size_t l = 1; l < b.size(); ++l) {
    EXPECT_LT(b[l], b[l - 1]);
    // Each level's budget is the geometric share rounded to whole keypoints: within 1.5 of
    // 1 / 1.44 of the level above (the last level takes the remainder).
    EXPECT_NEAR(double(b[l]), double(b[l - 1]) / 1.44, 1.5) << "level " << l;
  }
  p.levels = 1;
  EXPECT_EQ(detail::grid_orb_level_budgets(p), std::vector<int>{1000});
  p.levels = 8;
  p.max_features = 3;
  const std::vector<int> few = detail::grid_orb_level_budgets(p);
  EXPECT_EQ(std::accumulate(few.begin(), few.end(), 0), 3);
}

TEST(GridOrb, KeypointsAreLevelZeroWithOctaveSizeAndAngle) {
  const cv::Mat gray = real_gray(0);
  const GridOrbParams p;
  const std::vector<cv::KeyPoint> kps = detail::detect_grid_orb(gray, p);
  ASSERT_FALSE(kps.empty());
  EXPECT_LE(kps.size(), 1000u);
  EXPECT_GE(kps.size(), 900u);  // a textured frame: nearly every level fills its budget
  std::vector<int> per_octave(8, 0);
  for (const cv::KeyPoint& k : kps) {
    ASSERT_GE(k.octave, 0);
    ASSERT_LT(k.octave, 8);
    ++per_octave[std::size_t(k.octave)];
    const float scale = std::pow(1.2f, float(k.octave));
    EXPECT_FLOAT_EQ(k.size, 31.0f * scale);
    // At least the level's border inside the image, in level-0 pixels (31 px at least).
    const float border = float(detail::grid_orb_border(p, k.octave)) * scale;
    EXPECT_GE(std::min(k.pt.x, k.pt.y), std::max(31.0f, border - 0.01f));
    EXPECT_LE(k.pt.x, float(gray.cols) - 31.0f);
    EXPECT_LE(k.pt.y, float(gray.rows) - 31.0f);
    EXPECT_GE(k.angle, 0.0f);
    EXPECT_LT(k.angle, 360.0f);
    EXPECT_GE(k.response, 7.0f);
  }
  // Every level contributes, and no level more than its budget.
  const std::vector<int> budget = detail::grid_orb_level_budgets(p);
  for (std::size_t l = 0; l < 8; ++l) {
    EXPECT_GT(per_octave[l], 0) << "level " << l;
    EXPECT_LE(per_octave[l], budget[l]) << "level " << l;
  }
}

TEST(GridOrb, IsDeterministic) {
  const cv::Mat gray = real_gray(10);
  const std::vector<cv::KeyPoint> a = detail::detect_grid_orb(gray, GridOrbParams{});
  const std::vector<cv::KeyPoint> b = detail::detect_grid_orb(gray.clone(), GridOrbParams{});
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].pt, b[i].pt);
    EXPECT_EQ(a[i].angle, b[i].angle);
    EXPECT_EQ(a[i].octave, b[i].octave);
    EXPECT_EQ(a[i].response, b[i].response);
  }
  const Frame frame = test::seven_scenes_frame(10);
  const FrameFeatures f1 = FeatureExtractor().extract(frame), f2 = FeatureExtractor().extract(frame);
  EXPECT_EQ(f1.keypoints, f2.keypoints);
  EXPECT_EQ(f1.descriptors.bytes, f2.descriptors.bytes);
}

TEST(GridOrb, SyntheticSquaresAreFoundWhereTheyAreAtBothContrasts) {
  const cv::Mat img = squares_image();
  const std::vector<cv::KeyPoint> grid = detail::detect_grid_orb(img, GridOrbParams{});
  const std::vector<cv::KeyPoint> cv_kps = opencv_keypoints(img);
  ASSERT_FALSE(grid.empty());
  ASSERT_FALSE(cv_kps.empty());
  int grid_low = 0;
  for (const cv::KeyPoint& k : grid) {
    // On the squares' corners (resampling moves them by a pixel or two per level).
    EXPECT_LE(to_nearest_square_corner(k.pt), 2.0 + 2.0 * std::pow(1.2, k.octave)) << k.pt << " octave " << k.octave;
    if (k.pt.x > float(kSplitX + 10)) ++grid_low;
  }
  // FAST at 20 sees none of the contrast-12 squares; the grid's second pass at 7 sees them.
  for (const cv::KeyPoint& k : cv_kps) EXPECT_LT(k.pt.x, float(kSplitX + 10)) << k.pt;
  EXPECT_GT(grid_low, 100);
  // A plain image has no corner at all.
  EXPECT_TRUE(detail::detect_grid_orb(cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)), GridOrbParams{}).empty());
}

TEST(GridOrb, SpreadsOverTheImageFarMoreThanCvOrb) {
  // 8x6 cells of 80 px: the grid should fill nearly all, cv::ORB leaves the plainer ones empty.
  for (int i : {0, 300, 600}) {
    SCOPED_TRACE(i);
    const cv::Mat gray = real_gray(i);
    const int grid = occupied_cells(detail::detect_grid_orb(gray, GridOrbParams{}), gray.size());
    const int opencv = occupied_cells(opencv_keypoints(gray), gray.size());
    EXPECT_GE(grid, 40);
    EXPECT_GE(grid, opencv + 6);
  }
}

TEST(GridOrb, OrbComputeHonoursOctaveAndAngleOfProvidedKeypoints) {
  // The grid's descriptors come from cv::ORB::compute on its keypoints: compute() must describe
  // each keypoint at its octave, rotated by its angle, from level-0 coordinates, and keep them all.
  const cv::Mat gray = real_gray(0);
  const cv::Ptr<cv::ORB> orb = opencv_orb();
  std::vector<cv::KeyPoint> kps;
  cv::Mat own;
  orb->detectAndCompute(gray, cv::noArray(), kps, own);
  ASSERT_GT(kps.size(), 500u);
  EXPECT_GT(std::count_if(kps.begin(), kps.end(), [](const cv::KeyPoint& k) { return k.octave > 0; }), 200);
  std::vector<cv::KeyPoint> given = kps;
  cv::Mat again;
  orb->compute(gray, given, again);
  ASSERT_EQ(given.size(), kps.size());
  EXPECT_EQ(cv::norm(own, again, cv::NORM_HAMMING), 0.0);  // identical descriptors
  for (std::size_t i = 0; i < kps.size(); ++i) EXPECT_EQ(given[i].angle, kps[i].angle);

  auto changed_rows = [&](std::vector<cv::KeyPoint> k) {
    cv::Mat d;
    orb->compute(gray, k, d);
    int n = 0;
    for (int r = 0; r < d.rows; ++r) n += cv::norm(d.row(r), own.row(r), cv::NORM_HAMMING) > 20.0 ? 1 : 0;
    return double(n) / double(d.rows);
  };
  std::vector<cv::KeyPoint> turned = kps, moved_up = kps;
  for (cv::KeyPoint& k : turned) k.angle = std::fmod(k.angle + 90.0f, 360.0f);
  for (cv::KeyPoint& k : moved_up) k.octave = std::min(k.octave + 1, 7);
  EXPECT_GT(changed_rows(turned), 0.9);
  EXPECT_GT(changed_rows(moved_up), 0.8);

  // GridOrb as a Feature2D: every detected keypoint is described, none dropped or moved.
  detail::GridOrb grid{GridOrbParams{}};
  std::vector<cv::KeyPoint> gk;
  cv::Mat gd;
  grid.detectAndCompute(gray, cv::noArray(), gk, gd);
  const std::vector<cv::KeyPoint> detected = detail::detect_grid_orb(gray, GridOrbParams{});
  ASSERT_EQ(gk.size(), detected.size());
  EXPECT_EQ(gd.rows, int(gk.size()));
  EXPECT_EQ(gd.cols, 32);
  for (std::size_t i = 0; i < gk.size(); ++i) {
    EXPECT_EQ(gk[i].pt, detected[i].pt);
    EXPECT_EQ(gk[i].octave, detected[i].octave);
    EXPECT_EQ(gk[i].angle, detected[i].angle);
  }
}

TEST(GridOrb, LowContrastFrameKeepsKeypointsWithTheGridOnly) {
  // Frame 0 with its contrast scaled down 4x: FAST at 20 loses most corners, the retry at 7 keeps them.
  const test::SevenScenesImages im = test::read_seven_scenes_images(0);
  const Frame frame = test::frame_from_mats(low_contrast(im.color_bgr, 0.25), im.depth_mm, ColorOrder::kBGR,
                                            test::seven_scenes_intrinsics(), 0);
  FeatureSettings grid, opencv;
  opencv.orb_detector = OrbDetector::kOpenCv;
  const FrameFeatures g = FeatureExtractor(grid).extract(frame);
  const FrameFeatures o = FeatureExtractor(opencv).extract(frame);
  EXPECT_GE(g.detected, 500u);
  EXPECT_LT(o.detected, g.detected / 2);
  EXPECT_GE(occupied_cells(detail::detect_grid_orb(gray_of(low_contrast(im.color_bgr, 0.25)), GridOrbParams{}),
                           cv::Size(640, 480)),
            28);
}

TEST(GridOrb, RegistersConsecutiveRealFramesWithManyInliers) {
  // Frames 0 and 1 (grid ORB defaults, brute force, RANSAC defaults), against the ground truth.
  const Frame a = test::seven_scenes_frame(0), b = test::seven_scenes_frame(1);
  const FeatureExtractor ex;  // the default: ORB, grid
  ASSERT_EQ(ex.settings().orb_detector, OrbDetector::kGrid);
  const FrameFeatures fa = ex.extract(a), fb = ex.extract(b);
  const RigidResult r = RansacSvdEstimator{}.estimate(lift_matches(fa, fb, BruteForceMatcher{}.match(fa, fb)));
  ASSERT_TRUE(r.valid);
  EXPECT_GE(r.inliers, 300);
  const Eigen::Matrix4d truth = test::seven_scenes_pose(0).inverse() * test::seven_scenes_pose(1);  // T_a_b
  const Eigen::Matrix4d err = truth.inverse() * r.T_origin_candidate.matrix();
  const Eigen::Vector3d dt = err.topRightCorner<3, 1>();
  EXPECT_LT(dt.norm(), 0.03);
}

TEST(GridOrb, SettingsAreChecked) {
  FeatureSettings s;
  s.orb_fast_min_threshold = 21;  // above orb_fast_threshold 20
  EXPECT_THROW(FeatureExtractor{s}, InvalidArgument);
  s.orb_detector = OrbDetector::kOpenCv;  // which ignores it
  EXPECT_NO_THROW(FeatureExtractor{s});
  s.orb_fast_min_threshold = -1;
  EXPECT_THROW(FeatureExtractor{s}, InvalidArgument);
  s = FeatureSettings{};
  s.orb_fast_min_threshold = 20;
  EXPECT_NO_THROW(FeatureExtractor{s});
  s.orb_fast_min_threshold = 0;
  EXPECT_NO_THROW(FeatureExtractor{s});
  EXPECT_EQ(FeatureSettings{}.orb_detector, OrbDetector::kGrid);
  EXPECT_EQ(parse_orb_detector("grid"), OrbDetector::kGrid);
  EXPECT_EQ(parse_orb_detector("opencv"), OrbDetector::kOpenCv);
  EXPECT_STREQ(orb_detector_name(OrbDetector::kOpenCv), "opencv");
  EXPECT_THROW(parse_orb_detector("Grid"), InvalidArgument);
}

TEST(GridOrb, OpenCvDetectorIsCvOrbAsIs) {
  // kOpenCv: the extractor's detected count is cv::ORB's own on the same gray image.
  const Frame frame = test::seven_scenes_frame(0);
  FeatureSettings s;
  s.orb_detector = OrbDetector::kOpenCv;
  const FrameFeatures f = FeatureExtractor(s).extract(frame);
  const std::size_t own = std::min<std::size_t>(opencv_keypoints(real_gray(0)).size(), 1000);
  EXPECT_EQ(f.detected, own);
}

}  // namespace
}  // namespace ifs
