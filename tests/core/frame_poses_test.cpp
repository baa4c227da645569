// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// place_frames (frames.tum): keyframes, registered and interpolated frames on exactly known records.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <ifs/pipeline/frame_poses.hpp>

namespace ifs {
namespace {

Pose pose(double yaw_rad, const Eigen::Vector3d& t) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = t;
  return T;
}

FrameRecord frame(std::size_t i, int segment, bool selected = false) {
  FrameRecord f;
  f.frame_index = i;
  f.timestamp_s = 0.1 * double(i);
  f.segment = segment;
  f.selected = selected;
  return f;
}

FrameRecord registered(std::size_t i, int segment, std::size_t reference, const Pose& T) {
  FrameRecord f = frame(i, segment);
  f.reference_frame_index = reference;
  f.T_reference_frame = T;
  return f;
}

TEST(FramePoses, InterpolationIsLinearInTranslationAndSlerpInRotation) {
  const Pose a = pose(0.2, {1, 2, 3}), b = pose(0.8, {3, 2, -1});
  const Pose m = interpolate_pose(a, b, 0.25);
  EXPECT_NEAR((m.translation() - Eigen::Vector3d(1.5, 2.0, 2.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((m.linear() - pose(0.35, {0, 0, 0}).linear()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((interpolate_pose(a, b, 0.0).matrix() - a.matrix()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((interpolate_pose(a, b, 1.0).matrix() - b.matrix()).norm(), 0.0, 1e-12);
}

TEST(FramePoses, EveryFrameOfASegmentIsPlacedAndFlagged) {
  const Pose K0 = pose(0.1, {0, 0, 1}), K4 = pose(0.5, {2, 0, 1}), K8 = pose(-0.3, {5, 1, 1});
  const Pose T1 = pose(0.05, {0.5, 0, 0}), T2 = pose(0.1, {1.0, 0.1, 0}), T5 = pose(0.02, {0.3, 0, 0});
  // In the order frames leave the pipeline (not by index), as run_odometry records them.
  std::vector<FrameRecord> f = {
      registered(1, 0, 0, T1), registered(2, 0, 0, T2), frame(3, 0), frame(0, 0, true), frame(4, 0, true),
      registered(5, 0, 4, T5), frame(6, 0),          // past the last placed frame of segment 0
      registered(7, -1, 4, T5),                      // in no segment
      frame(8, 1, true), registered(9, 1, 12, T5),   // a reference that is not a keyframe
      frame(10, 1, true)};
  const Pose K10 = pose(-0.1, {6, 1, 1});
  const Trajectory t = place_frames(f, {{0, K0}, {4, K4}, {8, K8}, {10, K10}});

  std::vector<FramePlacement> by_index(11);
  for (const FrameRecord& r : f) by_index[r.frame_index] = r.placement;
  using P = FramePlacement;
  EXPECT_EQ(by_index, (std::vector<P>{P::kKeyframe, P::kRegistered, P::kRegistered, P::kInterpolated, P::kKeyframe,
                                      P::kRegistered, P::kNone, P::kNone, P::kKeyframe, P::kInterpolated,
                                      P::kKeyframe}));
  // In frame order, with the frames' timestamps: 0 1 2 3 4 5 8 9 10.
  ASSERT_EQ(t.size(), 9u);
  const std::vector<std::size_t> placed = {0, 1, 2, 3, 4, 5, 8, 9, 10};
  for (std::size_t k = 0; k < placed.size(); ++k) EXPECT_DOUBLE_EQ(t[k].timestamp_s, 0.1 * double(placed[k]));
  auto near = [](const Pose& x, const Pose& y) { return (x.matrix() - y.matrix()).norm() < 1e-12; };
  EXPECT_TRUE(near(t[0].T_world_camera, K0));
  EXPECT_TRUE(near(t[1].T_world_camera, K0 * T1));
  EXPECT_TRUE(near(t[2].T_world_camera, K0 * T2));
  // Frame 3 halfway (by time) between frame 2 and keyframe 4.
  EXPECT_TRUE(near(t[3].T_world_camera, interpolate_pose(K0 * T2, K4, 0.5)));
  EXPECT_TRUE(near(t[4].T_world_camera, K4));
  EXPECT_TRUE(near(t[5].T_world_camera, K4 * T5));
  EXPECT_TRUE(near(t[6].T_world_camera, K8));
  EXPECT_TRUE(near(t[7].T_world_camera, interpolate_pose(K8, K10, 0.5)));
  EXPECT_TRUE(near(t[8].T_world_camera, K10));
}

TEST(FramePoses, ASegmentWithoutKeyframesPlacesNothing) {
  std::vector<FrameRecord> f = {frame(0, 0), registered(1, 0, 0, Pose::Identity()), frame(2, -1)};
  EXPECT_TRUE(place_frames(f, {}).empty());
  for (const FrameRecord& r : f) EXPECT_EQ(r.placement, FramePlacement::kNone) << r.frame_index;
}

}  // namespace
}  // namespace ifs
