// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Dense geometric registration of two depth frames: ICP point-to-point (Besl and McKay 1992,
// closed-form SVD step), point-to-plane (Chen and Medioni 1992, linearised 6x6 Gauss-Newton
// step) and Generalized ICP (Segal et al. 2009, Gauss-Newton on the plane-to-plane Mahalanobis
// cost). Outliers rejected beyond a maximum correspondence distance, optional Kinect
// depth-noise weights (Nguyen et al. 2012).
//
// Nearest neighbours: a policy. Each estimator is a class template over a NeighbourIndex,
// default the core's own KdTree3 (kdtree.hpp, Eigen only), and the familiar names are
// that default: IcpPointToPoint = BasicIcpPointToPoint<>, IcpPointToPlane =
// BasicIcpPointToPlane<>, GeneralizedIcp = BasicGeneralizedIcp<>, PreparedCloud =
// BasicPreparedCloud<>. Packaged indexes with the same results, each behind its own target:
// FlannKdTree3 (ifs::flann, <ifs/flann/flann_kdtree.hpp>) and NanoflannKdTree3 (ifs::nanoflann,
// <ifs/nanoflann/nanoflann_kdtree.hpp>), e.g. BasicGeneralizedIcp<NanoflannKdTree3>.
// BENCHMARK.md ("Nearest neighbours for ICP") compares the three on 7-Scenes: the packaged
// trees build 2-2.5x faster and answer 1.9x faster on a full-resolution cloud (274k points),
// but ICP's 3000-point lookups take twice as long with them (0.72 / 0.66 ms against 0.36 ms
// per 3000 at 0.08 m), so a registration is 1.3-1.5x faster with KdTree3, which therefore
// stays the default, in `ifs run` too. For full-resolution clouds pick a packaged index.
// (The pipeline policies of registration/dense.hpp keep a PreparedCloud, i.e. KdTree3, per
// frame, so they take the default instances.)
//
// The neighbour index is a NeighbourIndex (the contract is stated in pipeline/contracts.hpp):
// exact results with ties to the lower index, so every conforming index gives the same pairs,
// hence the same registration.
// The index answers the per-iteration nearest-neighbour queries of ICP and, with
// GeneralizedIcpSettings::covariance_source = kKnn, the k-nearest-neighbour queries of GICP's
// covariances (estimate_covariances<Index>); by default GICP builds them from the organised
// normals instead (covariances_from_normals), with no neighbour search.
//
// How a pipeline uses these. They are not RigidEstimators themselves: they take two frames (or
// two clouds) and an initial guess, not correspondences; registration/dense.hpp's
// DenseEstimator is the RigidEstimator over them. A registration
// stage built on them
//   * builds the origin's cloud once per origin: `auto origin = est.make_prepared(frame)` (a
//     BasicPreparedCloud<Index>: cloud, normals or covariances as the estimator needs, and
//     the estimator's NeighbourIndex over it), and reuses it
//     for every candidate of the origin's window through register_prepared;
//   * gives each candidate an initial T_origin_candidate: identity or the last registered
//     neighbour's relative pose for small motions (ICP's basin is a few cm and ~10 deg), or a
//     feature RANSAC result (RansacSvdEstimator) for a hybrid: RANSAC for the coarse pose, dense
//     ICP to refine it, RANSAC's result kept when ICP's is invalid;
//   * treats RigidResult exactly as RANSAC's: `valid` gates the frame, `inliers` (candidate
//     points with an origin neighbour within the maximum correspondence distance) plays the
//     role of the inlier count, and `failure` says why a registration was refused.
// Results are deterministic: clouds are sampled with fixed seeds and the solvers hold no state.
//
// The settings are in icp_settings.hpp, the shared machinery (BasicPreparedCloud, the loop) in
// icp_solver.hpp; this header includes both.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <ifs/core/frame.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/registration/icp_settings.hpp>
#include <ifs/registration/icp_solver.hpp>
#include <ifs/registration/kdtree.hpp>
#include <ifs/registration/point_cloud.hpp>
#include <ifs/registration/ransac.hpp>
#include <ifs/registration/rigid.hpp>
#include <ifs/registration/rigid_result.hpp>

namespace ifs {

/// ICP point-to-point: each iteration the weighted closed-form SVD fit (fit_rigid) of the
/// candidate's points to their nearest origin points. Needs points only.
template <class Index = KdTree3>
class BasicIcpPointToPoint : public detail::IcpEntryPoints<BasicIcpPointToPoint<Index>, Index> {
 public:
  IcpPointToPointSettings settings;


  BasicIcpPointToPoint() = default;
  explicit BasicIcpPointToPoint(IcpPointToPointSettings s) : settings(std::move(s)) {}

  static constexpr const char* name() noexcept { return "icp"; }

  /// The frame's cloud with what this estimator needs (points).
  PointCloud make_cloud(const Frame& f) const { return cloud_from_depth(f, settings.cloud); }

 private:
  friend class detail::IcpEntryPoints<BasicIcpPointToPoint<Index>, Index>;

  RigidResult solve(const PointCloud& origin, const Index& tree, const PointCloud& cand, const Pose& init) const {
    Correspondences c;
    std::vector<double> w;
    auto step = [&](const std::vector<detail::IcpPair>& pairs, const Pose&) -> std::optional<Pose> {
      c.origin.clear();
      c.candidate.clear();
      w.clear();
      for (const auto& p : pairs) {
        c.origin.push_back(origin.points[std::size_t(p.o)]);
        c.candidate.push_back(cand.points[std::size_t(p.c)]);
        w.push_back(p.w);
      }
      return fit_rigid(c, nullptr, settings.depth_weighted ? &w : nullptr);
    };
    return detail::run_icp(origin, tree, cand, init, settings, step);
  }
};

/// ICP point-to-plane: minimises sum w (n_origin . (T p_candidate - q_origin))^2 by a
/// linearised (small-angle) 6x6 Gauss-Newton step per iteration. Needs normals on the origin.
template <class Index = KdTree3>
class BasicIcpPointToPlane : public detail::IcpEntryPoints<BasicIcpPointToPlane<Index>, Index> {
 public:
  IcpPointToPlaneSettings settings;


  BasicIcpPointToPlane() = default;
  explicit BasicIcpPointToPlane(IcpPointToPlaneSettings s) : settings(std::move(s)) {}

  static constexpr const char* name() noexcept { return "plane-icp"; }

  /// The frame's cloud with what this estimator needs (points and normals).
  PointCloud make_cloud(const Frame& f) const {
    CloudSettings cs = settings.cloud;
    cs.normals = true;
    return cloud_from_depth(f, cs);
  }

 private:
  friend class detail::IcpEntryPoints<BasicIcpPointToPlane<Index>, Index>;

  RigidResult solve(const PointCloud& origin, const Index& tree, const PointCloud& cand, const Pose& init) const {
    if (!origin.empty() && !origin.has_normals()) {
      RigidResult r;
      r.T_origin_candidate = init;
      r.correspondences = int(cand.size());
      r.failure = "origin cloud has no normals";
      return r;
    }
    auto step = [&](const std::vector<detail::IcpPair>& pairs, const Pose& T) -> std::optional<Pose> {
      Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
      double wsum = 0.0;
      for (const auto& p : pairs) {
        const Eigen::Vector3d q = origin.points[std::size_t(p.o)];
        const Eigen::Vector3d& n = origin.normals[std::size_t(p.o)];
        const Eigen::Vector3d pc = T * cand.points[std::size_t(p.c)];
        Eigen::Matrix<double, 6, 1> J;
        J << pc.cross(n), n;
        const double e = n.dot(pc - q);
        H.noalias() += p.w * J * J.transpose();
        g.noalias() += p.w * e * J;
        wsum += p.w;
      }
      const auto x = settings.max_degenerate_dof > 0
                         ? detail::solve_observed_directions(H, g, wsum, settings.min_constraint_eigenvalue,
                                                             settings.max_degenerate_dof)
                         : detail::solve_normal_equations(H, g);
      if (!x) return std::nullopt;
      return detail::apply_twist(*x, T);
    };
    return detail::run_icp(origin, tree, cand, init, settings, step);
  }
};

/// Generalized ICP (plane-to-plane): minimises sum d^T (C_o + R C_c R^T)^-1 d with
/// d = q_origin - T p_candidate by Gauss-Newton (the combined covariance fixed per
/// iteration); depth-weighted, each C is scaled by its point's relative depth variance
/// (DepthNoiseModel::relative_variance). Needs covariances on both clouds (make_cloud and prepare add them: from the
/// normals by default, settings.covariance_source).
template <class Index = KdTree3>
class BasicGeneralizedIcp : public detail::IcpEntryPoints<BasicGeneralizedIcp<Index>, Index> {
 public:
  GeneralizedIcpSettings settings;


  BasicGeneralizedIcp() = default;
  explicit BasicGeneralizedIcp(GeneralizedIcpSettings s) : settings(std::move(s)) {}

  static constexpr const char* name() noexcept { return "gicp"; }

  /// The frame's cloud with what this estimator needs (points, normals, covariances; with
  /// kNormals the cloud's normals are computed whatever settings.cloud.normals says).
  PointCloud make_cloud(const Frame& f) const {
    CloudSettings cs = settings.cloud;
    if (settings.covariance_source == CovarianceSource::kNormals) cs.normals = true;
    PointCloud c = cloud_from_depth(f, cs);
    prepare(c);
    return c;
  }
  /// Adds the plane-to-plane covariances to a cloud that lacks them: from its normals
  /// (kNormals, where it has them), else from its k nearest neighbours.
  void prepare(PointCloud& c) const {
    if (c.has_covariances()) return;
    if (settings.covariance_source == CovarianceSource::kNormals && c.has_normals())
      covariances_from_normals(c, settings.covariance_epsilon);
    else
      estimate_covariances<Index>(c, settings.covariance_neighbours, settings.covariance_epsilon);
  }

 private:
  friend class detail::IcpEntryPoints<BasicGeneralizedIcp<Index>, Index>;

  // Clouds without covariances get them here (a copy); pass prepared clouds to avoid that.
  std::optional<PointCloud> completed(const PointCloud& origin) const {
    if (origin.empty() || origin.has_covariances()) return std::nullopt;
    PointCloud o = origin;
    prepare(o);
    return o;
  }

  RigidResult solve(const PointCloud& origin, const Index& tree, const PointCloud& cand, const Pose& init) const {
    if (!cand.empty() && !cand.has_covariances()) {
      PointCloud c = cand;
      prepare(c);
      return run(origin, tree, c, init);
    }
    return run(origin, tree, cand, init);
  }

  RigidResult run(const PointCloud& origin, const Index& tree, const PointCloud& cand, const Pose& init) const {
    if (!origin.empty() && !origin.has_covariances()) {
      RigidResult r;
      r.T_origin_candidate = init;
      r.correspondences = int(cand.size());
      r.failure = "origin cloud has no covariances";
      return r;
    }
    auto step = [&](const std::vector<detail::IcpPair>& pairs, const Pose& T) -> std::optional<Pose> {
      Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
      const Eigen::Matrix3d R = T.linear();
      const DepthNoiseModel& noise = settings.depth_noise;
      for (const auto& p : pairs) {
        const Eigen::Vector3d& po = origin.points[std::size_t(p.o)];
        const Eigen::Vector3d& pk = cand.points[std::size_t(p.c)];
        const Eigen::Vector3d pc = T * pk;
        const Eigen::Vector3d d = po - pc;
        // Depth-weighted: each plane covariance scaled by its own point's depth variance (the
        // pair's scalar weight p.w is not used: the scaled covariances are the weighting).
        const double ko = settings.depth_weighted ? noise.relative_variance(po.z()) : 1.0;
        const double kc = settings.depth_weighted ? noise.relative_variance(pk.z()) : 1.0;
        const Eigen::Matrix3d C =
            ko * origin.covariances[std::size_t(p.o)] + kc * (R * cand.covariances[std::size_t(p.c)] * R.transpose());
        const Eigen::Matrix3d M = C.inverse();
        Eigen::Matrix<double, 3, 6> J;  // d(d)/d(omega, t) of d = q - (exp(x) T p)
        J << detail::skew(pc), -Eigen::Matrix3d::Identity();
        const Eigen::Matrix<double, 6, 3> JtM = J.transpose() * M;
        H.noalias() += JtM * J;
        g.noalias() += JtM * d;
      }
      const auto x = detail::solve_normal_equations(H, g);
      if (!x) return std::nullopt;
      return detail::apply_twist(*x, T);
    };
    return detail::run_icp(origin, tree, cand, init, settings, step);
  }
};

/// The estimators with the core's own KD-tree.
using IcpPointToPoint = BasicIcpPointToPoint<>;
using IcpPointToPlane = BasicIcpPointToPlane<>;
using GeneralizedIcp = BasicGeneralizedIcp<>;

}  // namespace ifs
