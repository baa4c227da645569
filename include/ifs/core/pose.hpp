// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Pose (Eigen::Isometry3d, T_a_b naming) and the rotation helpers every module uses.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace ifs {

/// Rigid transforms are named by the frames they map between: T_a_b maps points expressed
/// in frame b into frame a (p_a = T_a_b * p_b). T_world_camera is a camera pose.
using Pose = Eigen::Isometry3d;

/// Builds a pose from a translation and a (not necessarily normalised) quaternion.
inline Pose make_pose(const Eigen::Vector3d& t, const Eigen::Quaterniond& q) {
  Pose T = Pose::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

/// Rotation angle of a rotation matrix [rad], robust near 0 and pi.
inline double rotation_angle_rad(const Eigen::Matrix3d& R) {
  const double c = std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

namespace detail {
constexpr double kDegPerRad = 57.295779513082320876798;
}  // namespace detail

/// How far B is from A: the translation [m] and rotation angle [deg] of A^-1 B (an error
/// between two relative poses, a disagreement between two routes).
struct PoseDifference {
  double translation_m = 0.0;
  double rotation_deg = 0.0;
};
inline PoseDifference pose_difference(const Pose& A, const Pose& B) {
  const Pose E = A.inverse() * B;
  return {E.translation().norm(), rotation_angle_rad(E.linear()) * detail::kDegPerRad};
}

/// The motion T scaled by s along its own screw, to first order: the rotation's angle times s
/// about the same axis, the translation times s. Constant-velocity prediction: the motion per
/// frame of a step over g frames is scale_motion(T, 1 / g), over k frames scale_motion(T, k / g).
inline Pose scale_motion(const Pose& T, double s) {
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(T.linear()));
  Pose out = Pose::Identity();
  out.linear() = Eigen::AngleAxisd(aa.angle() * s, aa.axis()).toRotationMatrix();
  out.translation() = T.translation() * s;
  return out;
}

/// The cross-product matrix [v]x: skew(v) * w == v.cross(w).
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

/// Projects a near-rotation matrix onto SO(3) (nearest in Frobenius norm).
inline Eigen::Matrix3d orthonormalize(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

}  // namespace ifs
