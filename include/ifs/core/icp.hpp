// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Dense geometric registration of two depth frames: ICP point-to-point (Besl and McKay 1992,
// closed-form SVD step), point-to-plane (Chen and Medioni 1992, linearised 6x6 Gauss-Newton
// step) and Generalized ICP (Segal et al. 2009, Gauss-Newton on the plane-to-plane Mahalanobis
// cost). Outliers rejected beyond a maximum correspondence distance, optional Kinect
// depth-noise weights (Nguyen et al. 2012).
//
// Nearest neighbours: a policy. Each estimator is a class template over a NeighbourIndex,
// default the core's own KdTree3 (point_cloud.hpp, Eigen only), and the familiar names are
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
// (The pipeline policies of dense_registration.hpp keep a PreparedCloud, i.e. KdTree3, per
// frame, so they take the default instances.)
//
// A NeighbourIndex `I` (under C++20 the concept NeighbourIndexLike, concepts.hpp) provides
//   I idx;                          default-constructible; need not be copyable or movable
//   idx.build(points);              indexes a const std::vector<Eigen::Vector3d>&, which the
//                                   caller keeps alive and unchanged while idx is used
//   idx.size()                      the number of indexed points (std::size_t)
//   idx.nearest(q, max_d2, d2)      int: the nearest point with squared distance <= max_d2
//                                   (its squared distance in double& d2), -1 when none
//   idx.knn(q, k)                   std::vector<int>: the k nearest points, nearest first
// for an Eigen::Vector3d q. Results are exact (no approximate search) and ties between
// equidistant points go to the lower index, so every conforming index gives the same pairs,
// hence the same registration; queries are const and may run on several threads.
// The index answers the per-iteration nearest-neighbour queries of ICP and, with
// GeneralizedIcpSettings::covariance_source = kKnn, the k-nearest-neighbour queries of GICP's
// covariances (estimate_covariances<Index>); by default GICP builds them from the organised
// normals instead (covariances_from_normals), with no neighbour search.
//
// How a pipeline uses these. They are not RigidEstimator policies (ransac.hpp): they take two
// frames (or two clouds) and an initial guess, not descriptor correspondences. A registration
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
#include <ifs/core/point_cloud.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/core/ransac.hpp>
#include <ifs/core/rigid.hpp>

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
  /// Gauss-Newton step is refused below it.
  double min_constraint_eigenvalue = 1e-3;
  // ---- Kinect depth-noise weights ----
  /// Weight each pair by 1 / (sigma(z_origin)^2 + sigma(z_candidate)^2) with the axial noise
  /// sigma(z) = depth_noise_base_m + depth_noise_m_per_m2 * (z - depth_noise_offset_m)^2
  /// (Nguyen, Izadi and Lovell 2012), z the depth of each point in its own camera frame.
  bool depth_weighted = false;
  double depth_noise_base_m = 0.0012;
  double depth_noise_m_per_m2 = 0.0019;
  double depth_noise_offset_m = 0.4;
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

/// An origin cloud with its NeighbourIndex, built once and reused for many candidates. Copies
/// share the cloud and the index.
template <class Index = KdTree3>
class BasicPreparedCloud {
 public:
  using NeighbourIndex = Index;

  BasicPreparedCloud() : BasicPreparedCloud(PointCloud{}) {}
  explicit BasicPreparedCloud(PointCloud c) : cloud_(std::make_shared<const PointCloud>(std::move(c))) {
    auto tree = std::make_shared<Index>();
    tree->build(cloud_->points);  // cloud_ is shared and immutable: the points stay put
    tree_ = std::move(tree);
  }
  const PointCloud& cloud() const noexcept { return *cloud_; }
  const Index& tree() const noexcept { return *tree_; }

 private:
  std::shared_ptr<const PointCloud> cloud_;
  std::shared_ptr<const Index> tree_;  // declared after cloud_: destroyed first
};

using PreparedCloud = BasicPreparedCloud<>;

namespace detail {

inline double depth_sigma_m(const IcpSettings& s, double z) {
  const double dz = z - s.depth_noise_offset_m;
  return s.depth_noise_base_m + s.depth_noise_m_per_m2 * dz * dz;
}

/// A matched pair: candidate point `c` and its nearest origin point `o`, with its weight.
struct IcpPair {
  int c;
  int o;
  double w;
};

template <class Index>
std::vector<IcpPair> icp_pairs(const PointCloud& origin, const Index& tree, const PointCloud& cand, const Pose& T,
                               const IcpSettings& s, double max_distance_m) {
  std::vector<IcpPair> pairs;
  pairs.reserve(cand.size());
  const double max2 = max_distance_m * max_distance_m;
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  const double s0 = s.depth_noise_base_m;
  for (std::size_t i = 0; i < cand.size(); ++i) {
    double d2 = 0.0;
    const int j = tree.nearest(R * cand.points[i] + t, max2, d2);
    if (j < 0) continue;
    double w = 1.0;
    if (s.depth_weighted) {
      const double sc = depth_sigma_m(s, cand.points[i].z()), so = depth_sigma_m(s, origin.points[std::size_t(j)].z());
      w = 2.0 * s0 * s0 / (sc * sc + so * so);  // 1 at the sensor's best range, smaller beyond
    }
    pairs.push_back(IcpPair{int(i), j, w});
  }
  return pairs;
}

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

/// exp of a small twist (rotation vector omega, translation t) applied on the left of T.
inline Pose apply_twist(const Eigen::Matrix<double, 6, 1>& x, const Pose& T) {
  const Eigen::Vector3d omega = x.head<3>();
  const double angle = omega.norm();
  Pose D = Pose::Identity();
  if (angle > 0.0) D.linear() = Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
  D.translation() = x.tail<3>();
  Pose out = D * T;
  out.linear() = orthonormalize(out.linear());
  return out;
}

/// Solves H x = -g; nullopt when H is ill-conditioned (geometry does not fix 6 DoF) or not finite.
inline std::optional<Eigen::Matrix<double, 6, 1>> solve_normal_equations(const Eigen::Matrix<double, 6, 6>& H,
                                                                         const Eigen::Matrix<double, 6, 1>& g) {
  constexpr double min_conditioning = 1e-12;  // numerically singular; geometry is judged at the end
  if (!H.allFinite() || !g.allFinite()) return std::nullopt;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(H, Eigen::EigenvaluesOnly);
  const auto ev = es.eigenvalues();
  if (!(ev(5) > 0.0) || !(ev(0) > min_conditioning * ev(5))) return std::nullopt;
  const Eigen::Matrix<double, 6, 1> x = H.ldlt().solve(-g);
  if (!x.allFinite()) return std::nullopt;
  return x;
}

/// Unit normal of a GICP covariance: the eigenvector of its smallest eigenvalue.
inline Eigen::Vector3d covariance_normal(const Eigen::Matrix3d& C) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  return es.eigenvectors().col(0);
}

/// Smallest eigenvalue of the mean point-to-plane information matrix J J^T, J = [p x n; n]:
/// how well the matched surfaces pin down the least constrained motion (1 m of translation or
/// 1 rad of rotation about the camera moves the residual by sqrt(this) m on average).
inline double constraint_eigenvalue(const PointCloud& origin, const PointCloud& cand, const std::vector<IcpPair>& pairs,
                                    const Pose& T) {
  if (pairs.empty()) return 0.0;
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  for (const IcpPair& p : pairs) {
    const Eigen::Vector3d& n = origin.normals[std::size_t(p.o)];
    Eigen::Matrix<double, 6, 1> J;
    J << (T * cand.points[std::size_t(p.c)]).cross(n), n;
    H.noalias() += J * J.transpose();
  }
  H /= double(pairs.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(H, Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);
}

/// The shared ICP loop. `step(pairs, T)` returns the next estimate, or nullopt for degenerate
/// geometry.
template <class Index, class Step>
RigidResult run_icp(const PointCloud& origin, const Index& tree, const PointCloud& cand, const Pose& initial,
                    const IcpSettings& s, Step&& step) {
  RigidResult r;
  r.T_origin_candidate = initial;
  r.correspondences = int(cand.size());
  if (origin.empty() || cand.empty()) {
    r.failure = "empty cloud";
    return r;
  }
  if (std::size_t(tree.size()) != origin.size()) {
    r.failure = "origin KD-tree does not match the origin cloud";
    return r;
  }
  const int min_pairs = std::max(6, s.min_correspondences);
  Pose T = initial;
  bool converged = false;
  int it = 0;
  const double final_m = s.max_correspondence_distance_m;
  double dist_m = std::max(final_m, s.initial_correspondence_distance_m);
  const double decay = std::clamp(s.correspondence_distance_decay, 0.0, 0.99);
  for (; it < std::max(1, s.max_iterations) && !converged; ++it) {
    const std::vector<IcpPair> pairs = icp_pairs(origin, tree, cand, T, s, dist_m);
    if (int(pairs.size()) < min_pairs) {
      r.iterations = it;
      r.inliers = int(pairs.size());
      r.failure = "too few correspondences";
      return r;
    }
    const std::optional<Pose> next = step(pairs, T);
    if (!next || !next->matrix().allFinite()) {
      r.iterations = it;
      r.failure = "degenerate geometry";
      return r;
    }
    const Pose D = *next * T.inverse();
    const bool still = rotation_angle_rad(D.linear()) < s.convergence_rotation_rad &&
                       D.translation().norm() < s.convergence_translation_m;
    T = *next;
    if (still) {  // converged at this distance: done at the final one, else the next level
      if (dist_m <= final_m) converged = true;
      dist_m = std::max(final_m, dist_m * decay);
    }
  }
  r.iterations = it;
  r.T_origin_candidate = T;
  // Final correspondences and residual at the result.
  const std::vector<IcpPair> pairs = icp_pairs(origin, tree, cand, T, s, final_m);
  r.inliers = int(pairs.size());
  r.inlier_indices.reserve(pairs.size());
  double sse = 0.0;
  for (const IcpPair& p : pairs) {
    r.inlier_indices.push_back(p.c);
    const Eigen::Vector3d d = T * cand.points[std::size_t(p.c)] - origin.points[std::size_t(p.o)];
    if (origin.has_normals()) {
      const double e = origin.normals[std::size_t(p.o)].dot(d);
      sse += e * e;
    } else if (origin.has_covariances()) {
      const double e = covariance_normal(origin.covariances[std::size_t(p.o)]).dot(d);
      sse += e * e;
    } else {
      sse += d.squaredNorm();
    }
  }
  r.inlier_rmse_m = pairs.empty() ? 0.0 : std::sqrt(sse / double(pairs.size()));
  const double constraint = origin.has_normals() ? constraint_eigenvalue(origin, cand, pairs, T) : 1.0;
  const double overlap = double(pairs.size()) / double(cand.size());
  if (int(pairs.size()) < min_pairs)
    r.failure = "too few correspondences";
  else if (overlap < s.min_overlap_fraction)
    r.failure = "too little overlap";
  else if (constraint < s.min_constraint_eigenvalue)
    r.failure = "degenerate geometry";
  else if (s.require_convergence && !converged)
    r.failure = "did not converge";
  else if (r.inlier_rmse_m > s.max_rmse_m)
    r.failure = "residual too large";
  else
    r.valid = true;
  return r;
}

/// The registration entry points the three ICP estimators share (CRTP). `Derived` provides
/// make_cloud(frame), solve(origin, tree, candidate, init) and, where it adds to clouds that
/// lack something (GICP's covariances), completed(cloud): a completed copy or nullopt.
template <class Derived, class Index>
class IcpEntryPoints {
 public:
  using NeighbourIndex = Index;
  using Prepared = BasicPreparedCloud<Index>;

  /// The frame's cloud with its index, for register_prepared.
  Prepared make_prepared(const Frame& f) const { return Prepared(self().make_cloud(f)); }

  RigidResult register_prepared(const Prepared& origin, const PointCloud& candidate,
                                const Pose& initial_T_origin_candidate = Pose::Identity()) const {
    return self().solve(origin.cloud(), origin.tree(), candidate, initial_T_origin_candidate);
  }
  /// Builds the origin's index here (completing a copy of the origin first where the estimator
  /// needs that); pass prepared clouds to register many candidates to one origin.
  RigidResult register_clouds(const PointCloud& origin, const PointCloud& candidate,
                              const Pose& initial_T_origin_candidate = Pose::Identity()) const {
    const std::optional<PointCloud> copy = self().completed(origin);
    const PointCloud& o = copy ? *copy : origin;
    Index tree;
    tree.build(o.points);
    return self().solve(o, tree, candidate, initial_T_origin_candidate);
  }
  RigidResult register_frames(const Frame& origin, const Frame& candidate,
                              const Pose& initial_T_origin_candidate = Pose::Identity()) const {
    return register_clouds(self().make_cloud(origin), self().make_cloud(candidate), initial_T_origin_candidate);
  }

 protected:
  /// Nothing to complete by default.
  std::optional<PointCloud> completed(const PointCloud&) const { return std::nullopt; }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace detail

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
      for (const auto& p : pairs) {
        const Eigen::Vector3d q = origin.points[std::size_t(p.o)];
        const Eigen::Vector3d& n = origin.normals[std::size_t(p.o)];
        const Eigen::Vector3d pc = T * cand.points[std::size_t(p.c)];
        Eigen::Matrix<double, 6, 1> J;
        J << pc.cross(n), n;
        const double e = n.dot(pc - q);
        H.noalias() += p.w * J * J.transpose();
        g.noalias() += p.w * e * J;
      }
      const auto x = detail::solve_normal_equations(H, g);
      if (!x) return std::nullopt;
      return detail::apply_twist(*x, T);
    };
    return detail::run_icp(origin, tree, cand, init, settings, step);
  }
};

/// Generalized ICP (plane-to-plane): minimises sum w d^T (C_o + R C_c R^T)^-1 d with
/// d = q_origin - T p_candidate by Gauss-Newton (the combined covariance fixed per
/// iteration). Needs covariances on both clouds (make_cloud and prepare add them: from the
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
      for (const auto& p : pairs) {
        const Eigen::Vector3d pc = T * cand.points[std::size_t(p.c)];
        const Eigen::Vector3d d = origin.points[std::size_t(p.o)] - pc;
        const Eigen::Matrix3d C =
            origin.covariances[std::size_t(p.o)] + R * cand.covariances[std::size_t(p.c)] * R.transpose();
        const Eigen::Matrix3d M = C.inverse();
        Eigen::Matrix<double, 3, 6> J;  // d(d)/d(omega, t) of d = q - (exp(x) T p)
        J << detail::skew(pc), -Eigen::Matrix3d::Identity();
        const Eigen::Matrix<double, 6, 3> JtM = J.transpose() * M;
        H.noalias() += p.w * JtM * J;
        g.noalias() += p.w * JtM * d;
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
