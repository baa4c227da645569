// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The library's one model of an RGB-D camera's depth noise. Every user of a depth sigma takes
// it from here: RANSAC's weighted refit and information matrix (registration/ransac.hpp,
// uncertainty.hpp), the ICP family's weights (IcpSettings::depth_noise), the TSDF's weights
// (mapping/tsdf.hpp), the synthetic hallway's sensor (sim/hallway_spec.hpp KinectModel) and
// the depth-noise study's reference curve (`ifs depth-noise`). Eigen only.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace ifs {

/// Noise of an RGB-D camera's back-projected points. Axial (along the viewing ray):
/// sigma_z(z) = base_m + m_per_m2 * (z - offset_m)^2 (Nguyen, Izadi and Lovell 2012, Kinect v1;
/// 1.2 mm at 0.4 m, 8 mm at 2 m, 2.1 cm at 3.5 m); lateral: z * lateral_rad (keypoint
/// localisation, about one pixel at the Kinect's 525 px focal length).
struct DepthNoiseModel {
  double base_m = 0.0012;
  double m_per_m2 = 0.0019;
  double offset_m = 0.4;
  double lateral_rad = 1.0 / 525.0;

  /// The axial sigma [m] of a depth z [m].
  double axial_sigma_m(double z) const { return base_m + m_per_m2 * (z - offset_m) * (z - offset_m); }
  /// The lateral sigma [m] of a point at depth z [m].
  double lateral_sigma_m(double z) const { return std::abs(z) * lateral_rad; }
  /// The covariance of a point p [m] in its camera's frame.
  Eigen::Matrix3d point_covariance(const Eigen::Vector3d& p) const {
    const double n = p.norm();
    const Eigen::Vector3d u = n > 0.0 ? Eigen::Vector3d(p / n) : Eigen::Vector3d::UnitZ();
    const double sa = axial_sigma_m(p.z()), sl = lateral_sigma_m(p.z());
    const Eigen::Matrix3d uu = u * u.transpose();
    return sa * sa * uu + sl * sl * (Eigen::Matrix3d::Identity() - uu);
  }
  /// sigma(z)^2 relative to its value at the model's best range (offset_m, where it is
  /// base_m): 1 there, larger beyond. Only ratios of weights matter to a least-squares fit;
  /// this scale keeps them near 1.
  double relative_variance(double z) const {
    const double r = axial_sigma_m(z) / base_m;
    return r * r;
  }
  /// The weight of a pair of points at depths z_a and z_b [m] in a least-squares fit:
  /// 1 / (sigma(z_a)^2 + sigma(z_b)^2), in relative_variance's scale (1 for two points at the
  /// best range).
  double pair_weight(double z_a, double z_b) const { return 2.0 / (relative_variance(z_a) + relative_variance(z_b)); }

  bool operator==(const DepthNoiseModel& o) const {
    return base_m == o.base_m && m_per_m2 == o.m_per_m2 && offset_m == o.offset_m && lateral_rad == o.lateral_rad;
  }
  bool operator!=(const DepthNoiseModel& o) const { return !(*this == o); }
};

}  // namespace ifs
