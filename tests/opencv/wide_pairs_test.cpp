// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Wide-baseline registration on real Kinect frames (kinect-5-wide: 0.3-0.7 m, up to 25 deg
// apart) against the data set's relative poses.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/registration/ransac.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/opencv/folder_sources.hpp>

#include "test_data.hpp"

namespace ifs {
namespace {

struct PairError {
  double translation_m;
  double rotation_deg;
  int inliers;
  bool valid;
};

std::vector<Frame> read_kinect5() {
  FolderOptions o;
  PinholeIntrinsics k;
  k.fx = 518.0;
  k.fy = 519.0;
  k.cx = 325.5;
  k.cy = 253.5;
  o.intrinsics = k;
  o.depth_scale = 1000.0;
  auto src = open_pose_list(test::data("kinect-5-wide").string(), o);
  std::vector<Frame> frames;
  while (auto f = src->next()) frames.push_back(*f);
  return frames;
}

PairError register_pair(const Frame& a, const Frame& b, const Trajectory& gt, FeatureType type, std::size_t ia,
                        std::size_t ib) {
  FeatureSettings fs;
  fs.type = type;
  fs.max_features = 2000;
  const FeatureExtractor ex(fs);
  const FrameFeatures fa = ex.extract(a), fb = ex.extract(b);
  const Correspondences c = lift_matches(fa, fb, BruteForceMatcher{}.match(fa, fb));
  const RigidResult r = RansacSvdEstimator{}.estimate(c);
  const Pose truth = gt[ia].T_world_camera.inverse() * gt[ib].T_world_camera;  // T_a_b
  const Pose d = truth.inverse() * r.T_origin_candidate;
  return {d.translation().norm(), rotation_angle_rad(d.linear()) * 180.0 / M_PI, r.inliers, r.valid};
}

// Measured (ORB-1000..2000 / SIFT, brute force, RANSAC defaults), error against the data set's
// relative pose:
//   pair 4-5 (0.23 m, 4.3 deg): ORB 0.011 m 0.18 deg (111 inliers), SIFT 0.032 m 0.41 deg
//   pair 3-4 (0.73 m, 6.9 deg): SIFT 0.081 m 0.81 deg (16 inliers); ORB 0.24 m off
//   pairs 1-2 (25 deg) and 2-3 (0.73 m): beyond these features' reach (few or wrong inliers).
// The poses' origin is not stated (SOURCE.txt), so the tolerances below leave room for their
// own error: 3 cm / 0.5 deg for the near pair, 10 cm / 1.5 deg for the far one.
TEST(WidePairs, Kinect5WidePairsRegisterToTheGroundTruth) {
  const std::vector<Frame> frames = read_kinect5();
  ASSERT_EQ(frames.size(), 5u);
  auto src = open_pose_list(test::data("kinect-5-wide").string(), {});
  const Trajectory gt = *src->ground_truth();
  ASSERT_EQ(gt.size(), 5u);

  const PairError orb45 = register_pair(frames[3], frames[4], gt, FeatureType::kOrb, 3, 4);
  ASSERT_TRUE(orb45.valid);
  EXPECT_LT(orb45.translation_m, 0.03);
  EXPECT_LT(orb45.rotation_deg, 0.5);
  EXPECT_GT(orb45.inliers, 50);

  const PairError sift45 = register_pair(frames[3], frames[4], gt, FeatureType::kSift, 3, 4);
  ASSERT_TRUE(sift45.valid);
  EXPECT_LT(sift45.translation_m, 0.05);
  EXPECT_LT(sift45.rotation_deg, 0.75);

  const PairError sift34 = register_pair(frames[2], frames[3], gt, FeatureType::kSift, 2, 3);
  ASSERT_TRUE(sift34.valid);
  EXPECT_LT(sift34.translation_m, 0.10);
  EXPECT_LT(sift34.rotation_deg, 1.5);
}

}  // namespace
}  // namespace ifs
