// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The error of a pose-graph edge (pose_graph.hpp's convention), Eigen only: the SE(3) logarithm,
// templated on the scalar so that the Ceres optimiser differentiates the very same code
// (ceres::Jet), and edge_error / edge_chi2 for the mapping code, which need not link Ceres.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <ifs/core/error.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/mapping/pose_graph.hpp>

namespace ifs {

/// The SE(3) logarithm xi = (omega, v), rotation first, of the rigid motion (q, t): exp(xi) is
/// the motion, omega = angle * axis with the angle in [0, pi] and v = V(omega)^-1 t.
/// Precondition: q is a unit quaternion. T is double or any scalar whose <, sqrt and atan2 are
/// found by argument-dependent lookup (ceres::Jet); exact, with the series of the V^-1
/// coefficient near angle 0 so that its derivatives are finite there.
template <typename T>
Eigen::Matrix<T, 6, 1> se3_log(const Eigen::Quaternion<T>& q_in, const Eigen::Matrix<T, 3, 1>& t) {
  using std::atan2;
  using std::sqrt;
  // q and -q are the same rotation: w >= 0 puts the angle in [0, pi].
  Eigen::Quaternion<T> q = q_in;
  if (q.w() < T(0)) q.coeffs() = -q.coeffs();
  const Eigen::Matrix<T, 3, 1> u = q.vec();
  const T n2 = u.squaredNorm();
  Eigen::Matrix<T, 3, 1> omega;
  T half_cot = T(1);  // (angle / 2) * cot(angle / 2)
  if (n2 > T(0)) {
    const T n = sqrt(n2);
    const T half = atan2(n, q.w());  // angle / 2
    omega = u * (T(2) * half / n);
    half_cot = half * q.w() / n;
  } else {  // angle 0: the limit of 2 * half / n, with its derivative (sqrt is not differentiable at 0)
    omega = u * (T(2) / q.w());
  }
  // V^-1 = I - [omega]x / 2 + c [omega]x^2, c = (1 - (angle/2) cot(angle/2)) / angle^2.
  const T theta2 = omega.squaredNorm();
  const T c = theta2 > T(1e-4) ? T((T(1) - half_cot) / theta2)
                               : T(T(1) / T(12) + theta2 / T(720) + theta2 * theta2 / T(30240));
  const Eigen::Matrix<T, 3, 1> wxt = omega.cross(t);
  Eigen::Matrix<T, 6, 1> xi;
  xi.template head<3>() = omega;
  xi.template tail<3>() = t - wxt / T(2) + c * omega.cross(wxt);
  return xi;
}

/// The error of an edge from `from` to `to` with measurement T_from_to (pose_graph.hpp):
/// xi = log(T_world_from^-1 * T_world_to * T_from_to^-1), a left perturbation of the
/// measurement, rotation first. Poses as (unit quaternion, translation); any scalar se3_log takes.
template <typename T>
Eigen::Matrix<T, 6, 1> relative_pose_error(const Eigen::Quaternion<T>& q_world_from,
                                           const Eigen::Matrix<T, 3, 1>& t_world_from,
                                           const Eigen::Quaternion<T>& q_world_to,
                                           const Eigen::Matrix<T, 3, 1>& t_world_to,
                                           const Eigen::Quaternion<T>& q_from_to,
                                           const Eigen::Matrix<T, 3, 1>& t_from_to) {
  const Eigen::Quaternion<T> q_from_world = q_world_from.conjugate();
  const Eigen::Quaternion<T> q_rel = q_from_world * q_world_to;
  const Eigen::Matrix<T, 3, 1> t_rel = q_from_world * (t_world_to - t_world_from);
  const Eigen::Quaternion<T> q_err = q_rel * q_from_to.conjugate();
  const Eigen::Matrix<T, 3, 1> t_err = t_rel - q_err * t_from_to;
  return se3_log<T>(q_err, t_err);
}

/// The unit quaternion of a pose's rotation.
inline Eigen::Quaterniond pose_quaternion(const Pose& T) {
  return Eigen::Quaterniond(Eigen::Matrix3d(T.linear())).normalized();
}

/// The error xi of edge `e` of `g` at the nodes' current poses (relative_pose_error).
/// Throws InvalidArgument when the edge names a node `g` does not have.
inline Eigen::Matrix<double, 6, 1> edge_error(const PoseGraph& g, const PoseGraphEdge& e) {
  if (e.from >= g.nodes.size() || e.to >= g.nodes.size())
    throw InvalidArgument("pose graph edge " + std::to_string(e.from) + " -> " + std::to_string(e.to) +
                          ": the graph has " + std::to_string(g.nodes.size()) + " nodes");
  const Pose& A = g.nodes[e.from].T_world_camera;
  const Pose& B = g.nodes[e.to].T_world_camera;
  return relative_pose_error<double>(pose_quaternion(A), A.translation(), pose_quaternion(B), B.translation(),
                                     pose_quaternion(e.T_from_to), e.T_from_to.translation());
}

/// The edge's chi2 = xi^T * information * xi at the nodes' current poses: what the optimiser's
/// consistency check compares with PoseGraphOptions::consistency_chi2. Without a robust loss
/// the optimiser's cost is half the sum of these over the active edges (for symmetric positive
/// semi-definite information). Throws InvalidArgument like edge_error.
inline double edge_chi2(const PoseGraph& g, const PoseGraphEdge& e) {
  const Eigen::Matrix<double, 6, 1> xi = edge_error(g, e);
  return xi.dot(e.information * xi);
}

}  // namespace ifs
