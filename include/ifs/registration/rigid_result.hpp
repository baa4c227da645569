// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// RigidResult: what every RigidEstimator (RANSAC, the ICP family, the hybrid) returns.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include <ifs/core/pose.hpp>

namespace ifs {

/// A registration's information matrix, in the coordinates of a left perturbation
/// T' = exp(xi) T, xi = (omega, v): rotation first (registration/uncertainty.hpp).
using Information6 = Eigen::Matrix<double, 6, 6>;

/// One-sigma bounds a registration's information implies (registration_sigma): the largest
/// standard deviation of the candidate's position in the origin frame along any axis [m], and
/// of the rotation about any axis [deg]. Infinite where unknown or unconstrained.
struct RegistrationSigma {
  double translation_m = std::numeric_limits<double>::infinity();
  double rotation_deg = std::numeric_limits<double>::infinity();
  bool finite() const { return std::isfinite(translation_m) && std::isfinite(rotation_deg); }
};

/// Outcome of a registration. T_origin_candidate maps candidate-frame points into the origin
/// frame: p_origin = T_origin_candidate * p_candidate.
struct RigidResult {
  Pose T_origin_candidate = Pose::Identity();
  bool valid = false;
  int inliers = 0;
  int correspondences = 0;
  double inlier_rmse_m = 0.0;
  int iterations = 0;
  std::vector<int> inlier_indices;
  const char* failure = "";  ///< why the result is invalid ("" when valid)
  /// Directions of the motion the registration could not observe (degenerate geometry) and left
  /// at its initial estimate (see IcpSettings::max_degenerate_dof); 0 when all six were observed.
  int degenerate_dof = 0;
  /// The feature matches came from guided matching around a motion prediction (the unguided
  /// matches gave too few inliers); the pose is still the registration's own.
  bool guided = false;
  /// How well the measurements determine T (zero and infinite sigma where the estimator does
  /// not say): RANSAC from its inliers under the depth-noise model (registration/uncertainty.hpp).
  Information6 information = Information6::Zero();
  RegistrationSigma sigma;
  const char* method = "";  ///< the estimator path that produced it ("ransac", "icp", "ransac+icp", ...)
};

}  // namespace ifs
