// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Uses ifs::core (and ifs::opencv when present) the way a SLAM front end would.
#include <cmath>
#include <sstream>

#include <ifs/core.hpp>
#include <ifs/io.hpp>
#ifdef CONSUMER_HAS_OPENCV
#include <ifs/opencv/folder_sources.hpp>
#endif
#ifdef CONSUMER_HAS_NANOFLANN
#include <ifs/registration/icp.hpp>
#include <ifs/nanoflann/nanoflann_kdtree.hpp>
#endif

int main() {
  ifs::Trajectory traj;
  traj.push_back(0.0, ifs::Pose::Identity());
  traj.push_back(1.0, ifs::make_pose({1.0, 0.0, 0.0}, Eigen::Quaterniond::Identity()));
  std::stringstream ss;
  ifs::write_tum(ss, traj);
  const ifs::Trajectory back = ifs::read_tum(ss, "memory");
  if (back.size() != 2 || std::abs(back.path_length_m() - 1.0) > 1e-9) return 1;
#ifdef CONSUMER_HAS_OPENCV
  // Opening a folder that does not exist must throw a clear InputError.
  try {
    ifs::open_folder("/nonexistent/ifs-consumer", {});
    return 1;
  } catch (const ifs::InputError&) {
  }
#endif
#ifdef CONSUMER_HAS_NANOFLANN
  // The nanoflann index as the ICP estimators' neighbour search.
  ifs::PointCloud cloud;
  for (int i = 0; i < 50; ++i) cloud.points.emplace_back(0.01 * i, 0.02 * (i % 7), 1.0 + 0.01 * (i % 5));
  const ifs::BasicIcpPointToPoint<ifs::NanoflannKdTree3>::Prepared prepared(cloud);
  double d2 = 0.0;
  if (prepared.tree().nearest(cloud.points[17], 1e-6, d2) != 17) return 1;
#endif
  return 0;
}
