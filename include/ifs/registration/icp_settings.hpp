// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Settings of the ICP estimators: IcpSettings, the per-estimator settings and CovarianceSource.
#pragma once

#include <ifs/core/depth_noise_model.hpp>
#include <ifs/registration/point_cloud.hpp>

namespace ifs {

/// Settings every ICP estimator shares. Distances in metres, angles in radians.
struct IcpSettings {
  int max_iterations = 50;
  /// Pairs farther apart than this (after applying the current estimate) are outliers.
  double max_correspondence_distance_m = 0.08;
  /// Coarse to fine: iterations first accept pairs up to this distance; each time they converge
  /// the distance shrinks by `correspondence_distance_decay`, down to
  /// max_correspondence_distance_m, where convergence ends the registration. Widens the basin
  /// where the start leaves surfaces farther apart than the final distance (they would
  /// otherwise slide together a few mm per iteration, or not at all). 0: off.
  double initial_correspondence_distance_m = 0.25;
  double correspondence_distance_decay = 0.7;
  /// Converged when one iteration changes the pose by less than both of these.
  double convergence_rotation_rad = 1e-4;
  double convergence_translation_m = 1e-4;
  // ---- validity of the result ----
  /// Fraction of the candidate's points with an origin neighbour within the maximum
  /// correspondence distance at the result; less is "too little overlap".
  /// (7-Scenes pairs up to 30 frames apart: 0.95-0.99; unrelated views that ICP dragged into
  /// a local minimum: 0.2-0.63.)
  double min_overlap_fraction = 0.7;
  int min_correspondences = 30;  ///< fewer matched pairs at any iteration: invalid
  /// Bound on the RMS residual at the result: the point-to-plane distance where the origin has
  /// normals (or GICP covariances), else the point-to-point distance (which, between two
  /// sparse samplings of a surface, is about half the point spacing: loosen this for clouds
  /// without normals). 7-Scenes (Kinect v1) pairs: 8-14 mm.
  double max_rmse_m = 0.015;
  bool require_convergence = true;  ///< not converged within max_iterations: invalid
  /// Degenerate geometry (one plane, two parallel planes, a cylinder: surfaces that slide along
  /// each other): at the result, the smallest eigenvalue of the point-to-plane information
  /// matrix sum J J^T (J = [p x n; n], origin normals, per matched pair, divided by the
  /// pair count) below this is invalid. Checked where the origin has normals, and every
  /// Gauss-Newton step is refused below it. 0.01 (was 1e-3) from the honesty suite
  /// (tests/odometry/honesty_test.cpp): a plain corridor's axis gives 0.0009-0.0045 at results
  /// 4 m off along it (point-to-point ICP and GICP then claimed them), 7-Scenes pairs 3-10
  /// frames apart 0.018-0.041 (chosen on the default hallway, seed 7, and every 97th 7-Scenes
  /// frame).
  double min_constraint_eigenvalue = 0.01;
  /// Point-to-plane only: up to this many degenerate directions are not a failure. Each
  /// Gauss-Newton step then moves the estimate only along the information matrix's eigenvectors
  /// whose eigenvalue (per matched pair) is at least min_constraint_eigenvalue; along the others
  /// the estimate keeps the initial one (solution remapping, Zhang, Kaess and Singh 2016): a
  /// corridor's walls say nothing about the motion along its axis, so that component stays
  /// what the caller's initial estimate (features, a motion prediction) says. The result's
  /// `degenerate_dof` counts them. 0: degenerate geometry is invalid, as above.
  int max_degenerate_dof = 0;
  // ---- Kinect depth-noise weights ----
  /// Weight each pair by the depth noise of its two points (z the depth of each in its own
  /// camera frame, sigma(z) = depth_noise.axial_sigma_m): point-to-point and point-to-plane
  /// ICP by 1 / (sigma(z_origin)^2 + sigma(z_candidate)^2) (DepthNoiseModel::pair_weight);
  /// GICP by scaling each point's plane covariance by its own sigma(z)^2 (relative to the
  /// model's best range), so that a far point's surface counts less and, in a pair of a near
  /// and a far point, the far one's covariance dominates the combined one.
  bool depth_weighted = false;
  /// The sensor's noise: the weights above and every result's information matrix.
  DepthNoiseModel depth_noise;
  /// Clouds register_frames builds (both frames: point budget, sampling, normals).
  CloudSettings cloud;
};

struct IcpPointToPointSettings : IcpSettings {
  IcpPointToPointSettings() { max_iterations = 100; }  // linear convergence: slow along sliding surfaces
};

struct IcpPointToPlaneSettings : IcpSettings {};

/// Where GICP's plane-to-plane covariances come from.
enum class CovarianceSource {
  /// From each point's normal (covariances_from_normals): with cloud_from_depth, the organised
  /// normal of the depth image (points without one are dropped from the cloud), as in Segal et
  /// al. 2009. No KD-tree or neighbour search. A cloud without normals falls back to kKnn.
  kNormals,
  /// From the covariance of each point's covariance_neighbours nearest neighbours in the
  /// cloud (estimate_covariances<Index>): a KD-tree and a k-NN search per point.
  kKnn,
};

struct GeneralizedIcpSettings : IcpSettings {
  /// The organised normals of GICP's clouds from a 17x17-pixel window sampled every 4th pixel
  /// (the same 25 samples as the 9x9 / 2 default): with eps = 1e-3 the 9x9 window's noisier
  /// normals left GICP unsettled on 12% of the 7-Scenes benchmark pairs (refused, mostly
  /// at the iteration cap; 100 iterations no better), the wider one on 6%, as the k-NN covariances
  /// (BENCHMARK.md, "Registration against the packaged peers").
  GeneralizedIcpSettings() {
    cloud.normal_radius_px = 8;
    cloud.normal_step_px = 4;
  }
  CovarianceSource covariance_source = CovarianceSource::kNormals;
  int covariance_neighbours = 20;   ///< k of the k-nearest-neighbour covariances (kKnn)
  /// Variance along the normal, against 1 along the plane (Segal et al.'s epsilon): small makes
  /// each point a plane (plane-to-plane), 1 a point (point-to-point).
  double covariance_epsilon = 1e-3;
};

}  // namespace ifs
