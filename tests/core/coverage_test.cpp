// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Path length (the one implementation), path length between two times, coverage and consistent
// coverage on trajectories with known answers.
#include <vector>

#include <gtest/gtest.h>

#include <ifs/core/trajectory.hpp>
#include <ifs/eval/coverage.hpp>

namespace ifs {
namespace {

Pose at(double x) {
  Pose P = Pose::Identity();
  P.translation() = Eigen::Vector3d(x, 0.0, 0.0);
  return P;
}

/// Stamps 0, 1, 2, 3, 4 s at x = 0, 1, 3, 6, 10 m: steps of 1, 2, 3 and 4 m.
Trajectory line() {
  Trajectory t;
  const double xs[] = {0, 1, 3, 6, 10};
  for (int k = 0; k < 5; ++k) t.push_back(double(k), at(xs[k]));
  return t;
}

TEST(PathLengthEval, SumsTheStepsOfPosesAndStampedPoses) {
  const Trajectory t = line();
  EXPECT_DOUBLE_EQ(t.path_length_m(), 10.0);
  EXPECT_DOUBLE_EQ(path_length_m(t.begin(), t.end()), 10.0);
  EXPECT_DOUBLE_EQ(path_length_m(t.begin() + 1, t.begin() + 3), 2.0);
  const std::vector<Pose> poses = {at(0), at(-2), at(1)};
  EXPECT_DOUBLE_EQ(path_length_m(poses.begin(), poses.end()), 5.0);
  EXPECT_DOUBLE_EQ(path_length_m(poses.begin(), poses.begin() + 1), 0.0);
  EXPECT_DOUBLE_EQ(Trajectory().path_length_m(), 0.0);
}

TEST(PathLengthEval, BetweenTwoTimesCountsTheStepsInside) {
  const Trajectory t = line();
  EXPECT_DOUBLE_EQ(path_length_m(t, 0.0, 4.0), 10.0);
  EXPECT_DOUBLE_EQ(path_length_m(t, 1.0, 3.0), 5.0);
  EXPECT_DOUBLE_EQ(path_length_m(t, 0.5, 3.5), 5.0);              // only steps with both ends inside
  EXPECT_DOUBLE_EQ(path_length_m(t, 1.0000005, 2.9999995), 5.0);  // 1 us of slack at either end
  EXPECT_DOUBLE_EQ(path_length_m(t, 1.00001, 3.0), 3.0);
  EXPECT_DOUBLE_EQ(path_length_m(t, 2.0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(path_length_m(t, 3.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(path_length_m(t, 5.0, 9.0), 0.0);
}

TEST(CoverageEval, TheLongestSegmentsShareOfTheRunsPath) {
  const Trajectory gt = line();
  EXPECT_DOUBLE_EQ(*coverage(gt, {0, 4}, {{0, 1}, {1, 3}}), 0.5);
  EXPECT_DOUBLE_EQ(*coverage(gt, {0, 4}, {}), 0.0);
  EXPECT_DOUBLE_EQ(*coverage(gt, {1, 3}, {{0, 4}}), 1.0);  // at most 1
  EXPECT_DOUBLE_EQ(*coverage(gt, {1, 4}, {{3, 4}}), 4.0 / 9.0);
  EXPECT_FALSE(coverage(gt, {2, 2}, {{0, 4}}));  // no ground-truth path over the run
}

TEST(CoverageEval, ConsistentCoverageEndsAStretchAtAWrongStep) {
  const Trajectory gt = line();
  const std::vector<int> one(5, 0);
  EXPECT_DOUBLE_EQ(*consistent_coverage(gt, {0, 4}, gt, one), 1.0);
  // From pose 3 on, 3 m further along x: stretches 0..2 s (3 m) and 3..4 s (4 m); the longer
  // in time wins.
  Trajectory jumped;
  for (std::size_t k = 0; k < gt.size(); ++k)
    jumped.push_back(gt[k].timestamp_s, at(gt[k].T_world_camera.translation().x() + (k >= 3 ? 3.0 : 0.0)));
  EXPECT_DOUBLE_EQ(*consistent_coverage(gt, {0, 4}, jumped, one), 0.3);
  EXPECT_DOUBLE_EQ(*consistent_coverage(gt, {0, 4}, jumped, one, 3.5, 5.0), 1.0);  // a bound above the jump
  // A segment change ends a stretch too: after pose 1, 2..4 s remains (7 m); after pose 0, 1..4 s (9 m).
  EXPECT_DOUBLE_EQ(*consistent_coverage(gt, {0, 4}, gt, {0, 0, 1, 1, 1}), 0.7);
  EXPECT_DOUBLE_EQ(*consistent_coverage(gt, {0, 4}, gt, {0, 1, 1, 1, 1}), 0.9);
  // One keyframe is no stretch; no path over the run is no answer.
  Trajectory single;
  single.push_back(gt[2]);
  EXPECT_DOUBLE_EQ(*consistent_coverage(gt, {0, 4}, single, {0}), 0.0);
  EXPECT_FALSE(consistent_coverage(gt, {4, 4}, gt, one));
  EXPECT_DOUBLE_EQ(kConsistentStepM, 0.25);
  EXPECT_DOUBLE_EQ(kConsistentStepDeg, 5.0);
}

}  // namespace
}  // namespace ifs
