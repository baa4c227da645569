// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// waypoint_deviation: marks matched through frame times, timestamps or index / fps, and the
// cumulated deviation, on exactly known trajectories.
#include <cmath>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/eval/waypoints.hpp>

namespace ifs {
namespace {

// Frames 0..49 at irregular device times (not index / fps), along x at 0.1 m a frame (and
// bending by `curve` * i^2 in y).
Trajectory walk(std::map<std::size_t, double>& times, double curve = 0.0) {
  Trajectory t;
  for (std::size_t i = 0; i < 50; ++i) {
    const double stamp = 1000.0 + 0.04 * double(i) + 0.003 * double(i % 3);
    times[i] = stamp;
    Pose T = Pose::Identity();
    T.translation() = Eigen::Vector3d(0.1 * double(i), curve * double(i * i), 0.0);
    t.push_back(stamp, T);
  }
  return t;
}

TEST(WaypointDeviation, MarksMatchThroughTheRunsFrameTimes) {
  std::map<std::size_t, double> times;
  const Trajectory est = walk(times);
  // Marks at frames 0, 10, 20, 30, each 0.01 m * k off in y; frame 70 was never read.
  std::vector<Mark> marks;
  for (std::size_t k = 0; k < 4; ++k)
    marks.push_back({10 * k, std::nullopt, Eigen::Vector3d(1.0 * double(k), 0.01 * double(k), 0.0)});
  marks.push_back({70, std::nullopt, Eigen::Vector3d(7, 0, 0)});
  WaypointOptions o;
  o.align = AlignMode::kNone;
  const WaypointDeviation d = waypoint_deviation(marks, est, times, o);
  ASSERT_EQ(d.marks.size(), 4u);
  EXPECT_EQ(d.unmatched, std::vector<std::size_t>{4});
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(d.marks[k].frame_index, 10 * k);
    EXPECT_DOUBLE_EQ(d.marks[k].timestamp_s, times[10 * k]);
    EXPECT_NEAR(d.marks[k].error_m, 0.01 * double(k), 1e-12);
  }
  EXPECT_NEAR(d.cumulated_m, 0.06, 1e-12);
  EXPECT_NEAR(d.translation.mean, 0.015, 1e-12);
  EXPECT_NEAR(d.translation.max, 0.03, 1e-12);
  EXPECT_NEAR(d.translation.rmse, std::sqrt((0.0001 + 0.0004 + 0.0009) / 4.0), 1e-12);

  // Without frame times, index / 30 finds no pose at device times near 1000 s; the marks' own
  // timestamps do.
  EXPECT_THROW(waypoint_deviation(marks, est, {}, o), InputError);
  for (auto& m : marks) m.timestamp_s = times.count(m.frame_index) ? times[m.frame_index] : 5000.0;
  EXPECT_NEAR(waypoint_deviation(marks, est, {}, o).cumulated_m, 0.06, 1e-12);
}

TEST(WaypointDeviation, AlignmentAndErrors) {
  std::map<std::size_t, double> times;
  const Trajectory est = walk(times, 0.002);
  // The marks are the estimate turned by 90 degrees about z and moved: SE(3) alignment recovers it.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<Mark> marks;
  for (std::size_t i : {0, 5, 17, 33, 49})
    marks.push_back({i, std::nullopt, Eigen::Vector3d(R * est[i].T_world_camera.translation() + Eigen::Vector3d(3, 4, 5))});
  marks[3].position->z() += 0.2;
  const WaypointDeviation se3 = waypoint_deviation(marks, est, times);
  EXPECT_GT(se3.cumulated_m, 0.2);  // the 0.2 m off mark spreads over the fit
  WaypointOptions origin;
  origin.align = AlignMode::kOrigin;
  marks[3].position->z() -= 0.2;
  EXPECT_LT(waypoint_deviation(marks, est, times).translation.max, 1e-9);
  EXPECT_GT(waypoint_deviation(marks, est, times, origin).translation.max, 1.0);  // translation only: the turn stays
  marks[2].position.reset();
  EXPECT_THROW(waypoint_deviation(marks, est, times), InputError);
  EXPECT_THROW(waypoint_deviation({}, est, times), InputError);
}

}  // namespace
}  // namespace ifs
