// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <sstream>

#include <gtest/gtest.h>

#include <ifs/io/tum_io.hpp>

#include "test_data.hpp"

namespace ifs {
namespace {

TEST(TumIo, RoundTripKeepsPosesAndWritesUnitQuaternions) {
  Trajectory t;
  t.push_back(1.5, make_pose({1.0, -2.0, 0.5}, Eigen::Quaterniond(0.0, 0.6, 0.0, 0.8)));
  t.push_back(1.6, make_pose({1.1, -2.0, 0.5}, Eigen::Quaterniond(-2.0, 0.0, 0.0, 0.0)));  // scaled, qw < 0
  std::stringstream ss;
  write_tum(ss, t);
  const Trajectory back = read_tum(ss, "mem");
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(back[i].timestamp_s, t[i].timestamp_s);
    EXPECT_TRUE(back[i].T_world_camera.isApprox(t[i].T_world_camera, 1e-8));
  }
  std::stringstream again;
  write_tum(again, back);
  std::string line;
  std::getline(again, line);
  std::istringstream fields(line);
  double v[8];
  for (double& x : v) fields >> x;
  EXPECT_NEAR(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7], 1.0, 1e-9);
  EXPECT_GE(v[7], 0.0);
}

TEST(TumIo, AcceptsCommentsCommasAndTabs) {
  std::stringstream ss("# header\n\n1.0,0,0,0,0,0,0,1\n2.0\t1\t0\t0\t0\t0\t0\t1\n  # indented comment\n");
  const Trajectory t = read_tum(ss, "mem");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t.path_length_m(), 1.0);
}

TEST(TumIo, MalformedLineNamesFileAndLine) {
  std::stringstream ss("# c\n1 0 0 0 0 0 0 1\n2 0 0 x 0 0 0 1\n");
  try {
    read_tum(ss, "traj.txt");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_STREQ(e.what(), "traj.txt:3: field 4 is not a number: 'x'");
  }
  std::stringstream few("1 0 0 0 0 0 1\n");
  EXPECT_THROW(read_tum(few, "t"), InputError);
  std::stringstream back("2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n");
  try {
    read_tum(back, "t");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t:2: timestamp goes backwards"), std::string::npos);
  }
  std::stringstream zero("1 0 0 0 0 0 0 0\n");
  EXPECT_THROW(read_tum(zero, "t"), InputError);
}

TEST(TumIo, ReadsTheRealFr1XyzGroundTruth) {
  const Trajectory gt = read_tum(test::data("tum-trajectories/freiburg1_xyz-groundtruth.txt").string());
  EXPECT_EQ(gt.size(), 3000u);
  const Trajectory est = read_tum(test::data("tum-trajectories/freiburg1_xyz-rgbdslam.txt").string());
  EXPECT_EQ(est.size(), 788u);
}

TEST(TumIo, MissingFileIsAnInputError) {
  EXPECT_THROW(read_tum("/nonexistent/traj.txt"), InputError);
}

}  // namespace
}  // namespace ifs
