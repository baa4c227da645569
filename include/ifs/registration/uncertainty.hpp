// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// How well a registration is determined: the information matrix of a rigid fit to 3D-3D
// correspondences under the sensor's depth noise, and the standard deviations it implies.
//
// A RANSAC result is as good as the geometry of its inliers. Twenty inliers along a door frame
// 3.5 m away (principal extents 0.4 x 0.05 m) leave the rotation about that line almost free,
// and the lever arm turns a degree of it into 6 cm of the candidate's position: on a plain
// hallway such registrations were 0.5-0.9 m off with 26-32 inliers, more than well-spread ones
// had. The inlier count does not see it; the information matrix does.
//
// Model: each back-projected point p has the covariance of an RGB-D measurement, axial
// sigma_z(z) along its viewing ray and lateral sigma_lat = z * lateral_rad across it (the
// library's DepthNoiseModel, core/depth_noise_model.hpp); a pair (q origin, p candidate) with residual r = q - T p has covariance
// S = C(q) + R C(p) R^T. With the motion perturbed on the left, T' = exp(xi) T, xi = (omega, v),
// dr/dxi = -[-[T p]x, I], and the information is H = sum_i J_i^T S_i^-1 J_i (6x6, order
// omega then v; Gauss-Newton's approximation at the estimate). Its inverse is the covariance
// of xi.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <ifs/core/depth_noise_model.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/registration/rigid.hpp>
#include <ifs/registration/rigid_result.hpp>

namespace ifs {

/// The information matrix of T_origin_candidate fitted to the correspondences `inliers` of `c`
/// (origin = T * candidate), in the left-perturbation coordinates (omega, v) described above.
/// Zero for no inliers.
inline Information6 rigid_fit_information(const Correspondences& c, const std::vector<int>& inliers, const Pose& T,
                                          const DepthNoiseModel& noise = {}) {
  Information6 H = Information6::Zero();
  const Eigen::Matrix3d R = T.linear();
  for (int i : inliers) {
    const Eigen::Vector3d y = T * c.candidate[std::size_t(i)];
    Eigen::Matrix<double, 3, 6> J;
    J << -skew(y), Eigen::Matrix3d::Identity();  // d(T' p)/d(omega, v); the residual's sign cancels in H
    const Eigen::Matrix3d S =
        noise.point_covariance(c.origin[std::size_t(i)]) + R * noise.point_covariance(c.candidate[std::size_t(i)]) * R.transpose();
    H.noalias() += J.transpose() * S.ldlt().solve(J);
  }
  return H;
}

/// RegistrationSigma of T from its information H; infinite where H is singular (collinear or
/// fewer than three points).
inline RegistrationSigma registration_sigma(const Information6& H, const Pose& T) {
  RegistrationSigma s;
  const Eigen::SelfAdjointEigenSolver<Information6> es(H);
  if (es.info() != Eigen::Success) return s;
  const double top = es.eigenvalues().maxCoeff();
  if (!(top > 0.0) || !(es.eigenvalues().minCoeff() > top * 1e-12)) return s;
  const Information6 C = es.eigenvectors() * es.eigenvalues().cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  // The position t of T' = exp(xi) T moves by omega x t + v.
  Eigen::Matrix<double, 3, 6> Jt;
  Jt << -skew(T.translation()), Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d Ct = Jt * C * Jt.transpose();
  const Eigen::Matrix3d Cr = C.topLeftCorner<3, 3>();
  s.translation_m = std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(Ct).eigenvalues().maxCoeff()));
  s.rotation_deg =
      std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(Cr).eigenvalues().maxCoeff())) * detail::kDegPerRad;
  return s;
}

}  // namespace ifs
