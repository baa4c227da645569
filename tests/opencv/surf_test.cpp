// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// ifs's own SURF (src/opencv/surf.hpp, internal; built with IFS_ENABLE_NONFREE): the detector on
// synthetic Gaussian blobs of known scale, the descriptor's rotation invariance (and the upright
// variant's lack of it) on a synthetic texture, repeatability and matching score on the graffiti
// pair 1-3 (opencv-doc) against OpenCV's SIFT, ORB and AKAZE, and SURF through the extractor on
// 7-Scenes frames.
#ifdef IFS_TEST_HAVE_OWN_SURF

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/core/error.hpp>
#include <ifs/opencv/feature_extractor.hpp>

#include "../../src/opencv/surf.hpp"
#include "opencv/feature_fixtures.hpp"
#include "test_util.hpp"

namespace ifs {
namespace {

using test::median;

using detail::Surf;
using detail::SurfParams;

cv::Ptr<Surf> make_surf(bool upright = false, double threshold = SurfParams{}.hessian_threshold) {
  SurfParams p;
  p.hessian_threshold = threshold;
  p.upright = upright;
  return cv::makePtr<Surf>(p);
}

struct Blob {
  double x, y, sigma;
};

/// Bright Gaussian blobs (peak +120 gray levels) on a flat background of 60.
cv::Mat blob_image(const std::vector<Blob>& blobs, int cols, int rows) {
  cv::Mat f(rows, cols, CV_64F, cv::Scalar(60.0));
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x)
      for (const Blob& b : blobs) {
        const double r2 = (x - b.x) * (x - b.x) + (y - b.y) * (y - b.y);
        f.at<double>(y, x) += 120.0 * std::exp(-r2 / (2.0 * b.sigma * b.sigma));
      }
  cv::Mat out;
  f.convertTo(out, CV_8U);  // (rounds)
  return out;
}

TEST(Surf, FindsEachGaussianBlobAtItsCentreWithASizeProportionalToItsSigma) {
  // A Gaussian blob of standard deviation sigma has its scale-normalised det(H) maximum at scale
  // sigma. SURF's box filters of size L respond like Gaussians somewhat wider than the paper's
  // s = 1.2 L / 9: the blob is found at s ~= 0.75 sigma, i.e. size = 2 s ~= 1.5 sigma (surf.hpp).
  // Asserted: size / (2 sigma) in 0.75 +- 0.12 for each blob, and the same for all of them
  // within 8% of their mean (the size is proportional to the scale). Centres are off the
  // sample grids of every octave (odd coordinates, quarter pixels).
  const std::vector<Blob> blobs = {{161.25, 121.0, 3.0}, {481.0, 119.5, 5.0}, {159.0, 361.75, 8.0},
                                   {479.5, 357.0, 12.0}};
  const cv::Mat img = blob_image(blobs, 640, 480);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  make_surf(false, 20.0)->detectAndCompute(img, cv::noArray(), kps, desc);
  ASSERT_EQ(desc.rows, int(kps.size()));
  std::vector<int> found(blobs.size(), 0);
  std::vector<double> ratio(blobs.size(), 0.0);
  for (const cv::KeyPoint& kp : kps) {
    int nearest = -1;
    double best = 1e9;
    for (std::size_t b = 0; b < blobs.size(); ++b) {
      const double d = std::hypot(kp.pt.x - blobs[b].x, kp.pt.y - blobs[b].y);
      if (d < best) best = d, nearest = int(b);
    }
    // None elsewhere: every keypoint is one of the blobs'.
    ASSERT_LE(best, 1.0) << "keypoint at (" << kp.pt.x << ", " << kp.pt.y << ") size " << kp.size
                         << " response " << kp.response << ": no blob within 1 px";
    const Blob& b = blobs[std::size_t(nearest)];
    ratio[std::size_t(nearest)] = kp.size / (2.0 * b.sigma);
    std::printf("blob sigma %4.1f at (%.2f, %.2f): keypoint at (%.2f, %.2f), size %.2f (size / 2 sigma %.3f), "
                "response %.0f\n", b.sigma, b.x, b.y, kp.pt.x, kp.pt.y, kp.size, ratio[std::size_t(nearest)],
                kp.response);
    EXPECT_NEAR(ratio[std::size_t(nearest)], 0.75, 0.12) << "blob sigma " << b.sigma;
    EXPECT_EQ(kp.class_id, -1) << "a bright blob: negative Laplacian";
    ++found[std::size_t(nearest)];
  }
  for (std::size_t b = 0; b < blobs.size(); ++b) ASSERT_EQ(found[b], 1) << "blob sigma " << blobs[b].sigma;
  double mean = 0.0;
  for (double r : ratio) mean += r / double(ratio.size());
  for (std::size_t b = 0; b < blobs.size(); ++b)
    EXPECT_NEAR(ratio[b] / mean, 1.0, 0.08) << "blob sigma " << blobs[b].sigma;
}

TEST(Surf, AFlatImageHasNoKeypointsAndTheFeature2DInterfaceHolds) {
  const cv::Ptr<Surf> surf = make_surf();
  EXPECT_EQ(surf->descriptorSize(), 64);
  EXPECT_EQ(surf->descriptorType(), CV_32F);
  EXPECT_EQ(surf->defaultNorm(), cv::NORM_L2);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  surf->detectAndCompute(cv::Mat(240, 320, CV_8U, cv::Scalar(90)), cv::noArray(), kps, desc);
  EXPECT_TRUE(kps.empty());
  EXPECT_TRUE(desc.empty());
  EXPECT_THROW(Surf(SurfParams{-1.0, 4, false, 0}), InvalidArgument);
  EXPECT_THROW(Surf(SurfParams{4.0, 0, false, 0}), InvalidArgument);
  EXPECT_THROW(surf->detectAndCompute(cv::Mat(64, 64, CV_16U, cv::Scalar(0)), cv::noArray(), kps, desc),
               InvalidArgument);
}

/// A deterministic synthetic texture: random filled rectangles and ellipses of random gray
/// levels, smoothed.
cv::Mat texture(int side) {
  cv::Mat img(side, side, CV_8U, cv::Scalar(128));
  cv::RNG rng(20260);
  for (int k = 0; k < 260; ++k) {
    // One draw after the other, y first: the order GCC evaluated the constructor's arguments
    // in (C++ leaves it unspecified; clang's left-to-right gave another texture).
    const int y = rng.uniform(0, side), x = rng.uniform(0, side);
    const cv::Point c(x, y);
    const int a = rng.uniform(3, 22), b = rng.uniform(3, 22);
    const cv::Scalar gray(rng.uniform(0, 256));
    if (k % 2 == 0)
      cv::rectangle(img, cv::Rect(c.x - a, c.y - b, 2 * a, 2 * b), gray, cv::FILLED);
    else
      cv::ellipse(img, c, cv::Size(a, b), rng.uniform(0.0, 180.0), 0.0, 360.0, gray, cv::FILLED, cv::LINE_AA);
  }
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.2);
  return img;
}

struct RotationFigures {
  int pairs = 0;                   // keypoints found again at the mapped position
  double median_true = 0.0;        // descriptor distance of the pair
  double median_other = 0.0;       // nearest descriptor distance to any other keypoint
  double median_angle_error = 0.0; // |angle difference - expected| [deg]
  double within_10deg = 0.0;       // share of pairs with an angle error below 10 deg
};


/// `img` and `img` rotated by `degrees` about its centre (cv::getRotationMatrix2D: positive is
/// counter-clockwise on screen): keypoints of the original inside the central disc are paired
/// with the rotated image's keypoint within 1.5 px of their mapped position and of a size within
/// 15%; the figures of those pairs.
RotationFigures rotation_figures(const cv::Mat& img, double degrees, bool upright) {
  const cv::Point2f centre(float(img.cols - 1) / 2.0f, float(img.rows - 1) / 2.0f);
  const cv::Mat R = cv::getRotationMatrix2D(centre, degrees, 1.0);
  cv::Mat rotated;
  cv::warpAffine(img, rotated, R, img.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(128));
  const cv::Ptr<Surf> surf = make_surf(upright);
  std::vector<cv::KeyPoint> k0, k1;
  cv::Mat d0, d1;
  surf->detectAndCompute(img, cv::noArray(), k0, d0);
  surf->detectAndCompute(rotated, cv::noArray(), k1, d1);
  const cv::Matx23d M(R);
  // The direction an angle of the original takes in the rotated image (the linear part of M).
  auto expected_angle = [&](double a_deg) {
    const double a = a_deg * CV_PI / 180.0;
    const double ex = M(0, 0) * std::cos(a) + M(0, 1) * std::sin(a), ey = M(1, 0) * std::cos(a) + M(1, 1) * std::sin(a);
    return std::atan2(ey, ex) * 180.0 / CV_PI;
  };
  std::vector<double> d_true, d_other, angle_err;
  const double radius = 0.5 * img.cols - 70.0;  // the 20s window of most keypoints stays inside
  for (std::size_t i = 0; i < k0.size(); ++i) {
    const cv::Point2f p = k0[i].pt;
    if (std::hypot(p.x - centre.x, p.y - centre.y) > radius) continue;
    const cv::Point2f q(float(M(0, 0) * p.x + M(0, 1) * p.y + M(0, 2)), float(M(1, 0) * p.x + M(1, 1) * p.y + M(1, 2)));
    int j_best = -1;
    double best = 1.5;
    for (std::size_t j = 0; j < k1.size(); ++j) {
      const double d = std::hypot(k1[j].pt.x - q.x, k1[j].pt.y - q.y);
      if (d < best && std::abs(k1[j].size / k0[i].size - 1.0f) < 0.15f) best = d, j_best = int(j);
    }
    if (j_best < 0) continue;
    const double dt = cv::norm(d0.row(int(i)), d1.row(j_best), cv::NORM_L2);
    double other = 1e9;
    for (std::size_t j = 0; j < k1.size(); ++j)
      if (std::hypot(k1[j].pt.x - q.x, k1[j].pt.y - q.y) > 4.0)
        other = std::min(other, cv::norm(d0.row(int(i)), d1.row(int(j)), cv::NORM_L2));
    d_true.push_back(dt);
    d_other.push_back(other);
    double e = std::fmod(std::abs(double(k1[std::size_t(j_best)].angle) - expected_angle(k0[i].angle)), 360.0);
    angle_err.push_back(std::min(e, 360.0 - e));
  }
  RotationFigures f;
  f.pairs = int(d_true.size());
  f.median_true = median(d_true);
  f.median_other = median(d_other);
  f.median_angle_error = median(angle_err);
  f.within_10deg = f.pairs ? double(std::count_if(angle_err.begin(), angle_err.end(), [](double e) { return e < 10.0; })) /
                                double(f.pairs)
                          : 0.0;
  return f;
}

TEST(Surf, DescriptorsAreRotationInvariantAndTheUprightOnesAreNot) {
  const cv::Mat img = texture(480);
  for (double deg : {30.0, 60.0, 90.0}) {
    const RotationFigures f = rotation_figures(img, deg, false);
    const RotationFigures u = rotation_figures(img, deg, true);
    std::printf("rotation %2.0f deg: SURF %d pairs, distance %.3f (to others %.3f), angle error median %.2f deg, "
                "%.0f%% within 10 deg; U-SURF %d pairs, distance %.3f (to others %.3f)\n",
                deg, f.pairs, f.median_true, f.median_other, f.median_angle_error, 100.0 * f.within_10deg, u.pairs,
                u.median_true, u.median_other);
    ASSERT_GE(f.pairs, 40) << deg;
    EXPECT_LT(f.median_true, 0.4 * f.median_other) << deg;
    // SURF's orientation comes from a few dozen Haar responses on an axis-aligned grid (it does
    // not turn with the image) after resampling: a few degrees off, now and then more.
    EXPECT_LT(f.median_angle_error, 4.0) << deg;
    EXPECT_GT(f.within_10deg, 0.8) << deg;
    // Upright descriptors of a rotated patch are those of another patch: as far apart as to
    // other keypoints.
    ASSERT_GE(u.pairs, 40) << deg;
    EXPECT_GT(u.median_true, 0.7 * u.median_other) << deg;
    EXPECT_GT(u.median_true, 2.5 * f.median_true) << deg;
  }
  // Not rotated: the upright descriptors match (they are rotation's only weakness) and carry
  // angle 0.
  const RotationFigures u0 = rotation_figures(img, 0.0, true);
  EXPECT_LT(u0.median_true, 0.05);
  std::vector<cv::KeyPoint> kps;
  make_surf(true)->detect(img, kps);
  ASSERT_FALSE(kps.empty());
  for (const cv::KeyPoint& kp : kps) ASSERT_EQ(kp.angle, 0.0f);
}

TEST(Surf, IsDeterministicAndDescribesProvidedKeypointsAlike) {
  const cv::Mat img = texture(320);
  const cv::Ptr<Surf> surf = make_surf();
  std::vector<cv::KeyPoint> a, b;
  cv::Mat da, db;
  surf->detectAndCompute(img, cv::noArray(), a, da);
  surf->detectAndCompute(img, cv::noArray(), b, db);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(cv::norm(da, db, cv::NORM_INF), 0.0);
  // compute() on the detected keypoints gives the same descriptors (and angles).
  std::vector<cv::KeyPoint> c = a;
  cv::Mat dc;
  surf->compute(img, c, dc);
  ASSERT_EQ(c.size(), a.size());
  EXPECT_EQ(cv::norm(da, dc, cv::NORM_INF), 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].angle, c[i].angle) << i;
    EXPECT_NEAR(cv::norm(da.row(int(i))), 1.0, 1e-4) << i;
  }
  // A mask keeps the keypoints on its non-zero pixels.
  cv::Mat mask(img.size(), CV_8U, cv::Scalar(0));
  mask(cv::Rect(0, 0, img.cols / 2, img.rows)).setTo(255);
  std::vector<cv::KeyPoint> m;
  surf->detect(img, m, mask);
  EXPECT_FALSE(m.empty());
  EXPECT_LT(m.size(), a.size());
  for (const cv::KeyPoint& kp : m) EXPECT_LT(kp.pt.x, float(img.cols / 2) + 0.5f);
}

// ---- graffiti 1-3 (Mikolajczyk's data set, as opencv-doc ships it) ---------------------------

const std::filesystem::path kGrafDir = "/usr/share/doc/opencv-doc/examples/data";

struct DetectorFigures {
  std::string name;
  double repeatability = 0.0, matching_score = 0.0, ms_per_image = 0.0;
  int keypoints1 = 0, keypoints3 = 0, common = 0;
};

/// Repeatability: of the image-1 keypoints whose position mapped by H lies inside image 3 (the
/// keypoints of the common part), the share with an image-3 keypoint within 2.5 px of it
/// (positions only, no region-overlap criterion). Matching score: of the same keypoints, the
/// share whose nearest image-3 descriptor (the detector's norm) is one within 2.5 px of the
/// mapped position.
DetectorFigures graffiti_figures(const std::string& name, const cv::Ptr<cv::Feature2D>& det, const cv::Mat& g1,
                                 const cv::Mat& g3, const cv::Matx33d& H) {
  DetectorFigures f;
  f.name = name;
  std::vector<cv::KeyPoint> k1, k3;
  cv::Mat d1, d3;
  const auto t0 = std::chrono::steady_clock::now();
  det->detectAndCompute(g1, cv::noArray(), k1, d1);
  det->detectAndCompute(g3, cv::noArray(), k3, d3);
  const auto t1 = std::chrono::steady_clock::now();
  f.ms_per_image = std::chrono::duration<double, std::milli>(t1 - t0).count() / 2.0;
  f.keypoints1 = int(k1.size());
  f.keypoints3 = int(k3.size());
  if (k1.empty() || k3.empty()) return f;
  std::vector<cv::DMatch> nn;
  cv::BFMatcher(det->defaultNorm()).match(d1, d3, nn);
  std::vector<int> nn_of(k1.size(), -1);
  for (const cv::DMatch& m : nn) nn_of[std::size_t(m.queryIdx)] = m.trainIdx;
  int repeated = 0, correct = 0;
  for (std::size_t i = 0; i < k1.size(); ++i) {
    const cv::Vec3d p = H * cv::Vec3d(k1[i].pt.x, k1[i].pt.y, 1.0);
    const double x = p[0] / p[2], y = p[1] / p[2];
    if (x < 0.0 || y < 0.0 || x > g3.cols - 1.0 || y > g3.rows - 1.0) continue;
    ++f.common;
    bool any = false;
    for (const cv::KeyPoint& k : k3)
      if (std::hypot(k.pt.x - x, k.pt.y - y) <= 2.5) {
        any = true;
        break;
      }
    repeated += any;
    const int j = nn_of[i];
    if (j >= 0 && std::hypot(k3[std::size_t(j)].pt.x - x, k3[std::size_t(j)].pt.y - y) <= 2.5) ++correct;
  }
  if (f.common > 0) {
    f.repeatability = double(repeated) / double(f.common);
    f.matching_score = double(correct) / double(f.common);
  }
  return f;
}

TEST(SurfGraffiti, RepeatabilityIsAtLeast80PercentOfSifts) {
  const cv::Mat g1 = cv::imread((kGrafDir / "graf1.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat g3 = cv::imread((kGrafDir / "graf3.png").string(), cv::IMREAD_GRAYSCALE);
  cv::Mat Hm;
  if (std::filesystem::exists(kGrafDir / "H1to3p.xml")) {
    const cv::FileStorage fs((kGrafDir / "H1to3p.xml").string(), cv::FileStorage::READ);
    fs["H13"] >> Hm;
  }
  if (g1.empty() || g3.empty() || Hm.empty())
    GTEST_SKIP() << "graffiti pair not found in " << kGrafDir << " (Debian package opencv-doc: graf1.png, "
                 << "graf3.png, H1to3p.xml)";
  const cv::Matx33d H(Hm);
  const std::vector<DetectorFigures> rows = {
      graffiti_figures("SURF (ifs)", make_surf(), g1, g3, H),
      graffiti_figures("U-SURF (ifs)", make_surf(true), g1, g3, H),
      graffiti_figures("SURF (ifs), strongest 2500", cv::makePtr<Surf>(SurfParams{4.0, 4, false, 2500}), g1, g3, H),
      graffiti_figures("SIFT", cv::SIFT::create(), g1, g3, H),
      graffiti_figures("ORB (1000)", cv::ORB::create(1000), g1, g3, H),
      graffiti_figures("AKAZE", cv::AKAZE::create(), g1, g3, H)};
  std::printf("graffiti 1-3 (800x640, 2.5 px)\n| detector | keypoints 1 / 3 | in common part | repeatability | "
              "matching score | ms / image |\n|---|---|---|---|---|---|\n");
  for (const DetectorFigures& r : rows)
    std::printf("| %s | %d / %d | %d | %.1f%% | %.1f%% | %.1f |\n", r.name.c_str(), r.keypoints1, r.keypoints3,
                r.common, 100.0 * r.repeatability, 100.0 * r.matching_score, r.ms_per_image);
  const DetectorFigures& surf = rows[0];
  const DetectorFigures& sift = rows[3];
  ASSERT_GT(surf.common, 200);
  EXPECT_GE(surf.repeatability, 0.8 * sift.repeatability);
  EXPECT_GT(surf.matching_score, 0.0);
}

// ---- through the extractor, on real frames ---------------------------------------------------

TEST(SurfReal, ExtractorGivesUnitDescriptorsOn7ScenesAndItsTimeAgainstSift) {
  FeatureSettings s;
  s.type = FeatureType::kSurf;
  ASSERT_TRUE(feature_type_available(FeatureType::kSurf));
  const FeatureExtractor surf(s);
  s.type = FeatureType::kSift;
  const FeatureExtractor sift(s);
  double ms_surf = 0.0, ms_sift = 0.0;
  std::size_t kept_surf = 0, kept_sift = 0, detected_surf = 0;
  const int frames = 10;
  for (int i = 0; i < frames; ++i) {
    const Frame frame = test::seven_scenes_frame(i * 100);
    const auto t0 = std::chrono::steady_clock::now();
    const FrameFeatures a = surf.extract(frame);
    const auto t1 = std::chrono::steady_clock::now();
    const FrameFeatures b = sift.extract(frame);
    const auto t2 = std::chrono::steady_clock::now();
    ms_surf += std::chrono::duration<double, std::milli>(t1 - t0).count();
    ms_sift += std::chrono::duration<double, std::milli>(t2 - t1).count();
    kept_surf += a.size();
    kept_sift += b.size();
    detected_surf += a.detected;
    ASSERT_EQ(a.descriptors.kind, Descriptors::Kind::kFloat);
    ASSERT_EQ(a.descriptors.cols, 64);
    ASSERT_GT(a.size(), 100u) << "frame " << i * 100;
    for (int r = 0; r < a.descriptors.rows; ++r) {
      double n2 = 0.0;
      for (int c = 0; c < 64; ++c) n2 += double(a.descriptors.floats[std::size_t(r) * 64 + std::size_t(c)]) *
                                         a.descriptors.floats[std::size_t(r) * 64 + std::size_t(c)];
      ASSERT_NEAR(n2, 1.0, 1e-3) << "frame " << i * 100 << " row " << r;
    }
  }
  std::printf("7-Scenes 640x480, %d frames, max_features %d: SURF %.1f ms/frame (%zu detected, %zu kept with depth), "
              "SIFT %.1f ms/frame (%zu kept)\n",
              frames, s.max_features, ms_surf / frames, detected_surf / std::size_t(frames),
              kept_surf / std::size_t(frames), ms_sift / frames, kept_sift / std::size_t(frames));
}

}  // namespace
}  // namespace ifs

#endif  // IFS_TEST_HAVE_OWN_SURF
