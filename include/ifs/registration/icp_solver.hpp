// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// What the ICP estimators share: BasicPreparedCloud, and in detail the pairs, the loop, IcpEntryPoints.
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
#include <ifs/registration/kdtree.hpp>
#include <ifs/registration/point_cloud.hpp>
#include <ifs/registration/rigid.hpp>
#include <ifs/registration/rigid_result.hpp>

namespace ifs {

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

/// A matched pair: candidate point `c` and its nearest origin point `o`, with its weight.
struct IcpPair {
  int c;
  int o;
  double w;
};

/// The pairs at pose T within `max_distance_m`. `hints` (null, or one entry per candidate
/// point: its origin neighbour so far, -1 for none) seeds an index that takes hints
/// (has_nearest_hint_v) and is updated with the neighbours found; the pairs do not depend on it.
template <class Index>
std::vector<IcpPair> icp_pairs(const PointCloud& origin, const Index& tree, const PointCloud& cand, const Pose& T,
                               const IcpSettings& s, double max_distance_m, std::vector<int>* hints = nullptr) {
  std::vector<IcpPair> pairs;
  pairs.reserve(cand.size());
  const double max2 = max_distance_m * max_distance_m;
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  if (hints) hints->resize(cand.size(), -1);
  for (std::size_t i = 0; i < cand.size(); ++i) {
    double d2 = 0.0;
    int j = -1;
    if constexpr (has_nearest_hint_v<Index>) {
      if (hints) {
        j = tree.nearest(R * cand.points[i] + t, max2, d2, (*hints)[i]);
        if (j >= 0) (*hints)[i] = j;
      } else {
        j = tree.nearest(R * cand.points[i] + t, max2, d2);
      }
    } else {
      j = tree.nearest(R * cand.points[i] + t, max2, d2);
    }
    if (j < 0) continue;
    const double w = s.depth_weighted ? s.depth_noise.pair_weight(cand.points[i].z(), origin.points[std::size_t(j)].z()) : 1.0;
    pairs.push_back(IcpPair{int(i), j, w});
  }
  return pairs;
}

using ifs::skew;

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

/// Solves H x = -g where the geometry observes the motion, and leaves x at 0 along the
/// eigenvectors of H whose eigenvalue per unit weight (H / weight_sum) is below
/// `min_eigenvalue` (solution remapping): at most `max_degenerate` of them, else nullopt.
inline std::optional<Eigen::Matrix<double, 6, 1>> solve_observed_directions(const Eigen::Matrix<double, 6, 6>& H,
                                                                            const Eigen::Matrix<double, 6, 1>& g,
                                                                            double weight_sum, double min_eigenvalue,
                                                                            int max_degenerate) {
  if (!H.allFinite() || !g.allFinite() || !(weight_sum > 0.0)) return std::nullopt;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(H);
  if (es.info() != Eigen::Success) return std::nullopt;
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  int degenerate = 0;
  for (int i = 0; i < 6; ++i) {
    const double ev = es.eigenvalues()(i);
    if (!(ev / weight_sum >= min_eigenvalue)) {
      ++degenerate;
      continue;
    }
    const Eigen::Matrix<double, 6, 1> v = es.eigenvectors().col(i);
    x -= v * (v.dot(g) / ev);
  }
  if (degenerate > max_degenerate || !x.allFinite()) return std::nullopt;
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
inline Eigen::Matrix<double, 6, 1> constraint_eigenvalues(const PointCloud& origin, const PointCloud& cand,
                                                           const std::vector<IcpPair>& pairs, const Pose& T) {
  if (pairs.empty()) return Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  for (const IcpPair& p : pairs) {
    const Eigen::Vector3d& n = origin.normals[std::size_t(p.o)];
    Eigen::Matrix<double, 6, 1> J;
    J << (T * cand.points[std::size_t(p.c)]).cross(n), n;
    H.noalias() += J * J.transpose();
  }
  H /= double(pairs.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(H, Eigen::EigenvaluesOnly);
  return es.eigenvalues();
}
inline double constraint_eigenvalue(const PointCloud& origin, const PointCloud& cand, const std::vector<IcpPair>& pairs,
                                    const Pose& T) {
  return constraint_eigenvalues(origin, cand, pairs, T)(0);
}

/// The information matrix of an ICP result from its final pairs, in RigidResult::information's
/// coordinates (left perturbation, rotation first): each pair's residual along the origin's
/// surface normal (the point-to-point residual in full where the origin has neither normals nor
/// covariances), with the axial depth noise of both points, sigma^2 = sigma(z_o)^2 + sigma(z_c)^2.
/// The pairs of a cloud are not independent measurements (neighbouring points share the
/// depth camera's correlated error), so the sum is divided by pairs / `independent_pairs` when
/// there are more pairs than that: a cloud of any size counts as at most that many.
inline Information6 icp_information(const PointCloud& origin, const PointCloud& cand, const std::vector<IcpPair>& pairs,
                                    const Pose& T, const IcpSettings& s, double independent_pairs = 200.0) {
  Information6 H = Information6::Zero();
  for (const IcpPair& p : pairs) {
    const Eigen::Vector3d q = T * cand.points[std::size_t(p.c)];
    const Eigen::Vector3d& o = origin.points[std::size_t(p.o)];
    const double so = s.depth_noise.axial_sigma_m(o.z()), sc = s.depth_noise.axial_sigma_m(cand.points[std::size_t(p.c)].z());
    const double w = 1.0 / (so * so + sc * sc);
    if (origin.has_normals() || origin.has_covariances()) {
      const Eigen::Vector3d n = origin.has_normals() ? Eigen::Vector3d(origin.normals[std::size_t(p.o)])
                                                     : covariance_normal(origin.covariances[std::size_t(p.o)]);
      Eigen::Matrix<double, 6, 1> J;
      J << q.cross(n), n;
      H.noalias() += w * J * J.transpose();
    } else {
      Eigen::Matrix<double, 3, 6> J;
      J << -skew(q), Eigen::Matrix3d::Identity();
      H.noalias() += w * J.transpose() * J;
    }
  }
  if (double(pairs.size()) > independent_pairs) H *= independent_pairs / double(pairs.size());
  return H;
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
  std::vector<int> hints;  // each candidate point's last neighbour: the next search starts there
  for (; it < std::max(1, s.max_iterations) && !converged; ++it) {
    const std::vector<IcpPair> pairs = icp_pairs(origin, tree, cand, T, s, dist_m, &hints);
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
  const std::vector<IcpPair> pairs = icp_pairs(origin, tree, cand, T, s, final_m, &hints);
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
  r.information = icp_information(origin, cand, pairs, T, s);
  int degenerate = 0;
  if (origin.has_normals() && !pairs.empty()) {
    const Eigen::Matrix<double, 6, 1> ev = constraint_eigenvalues(origin, cand, pairs, T);
    for (int i = 0; i < 6; ++i) degenerate += ev(i) < s.min_constraint_eigenvalue ? 1 : 0;
  }
  r.degenerate_dof = degenerate;
  const double overlap = double(pairs.size()) / double(cand.size());
  if (int(pairs.size()) < min_pairs)
    r.failure = "too few correspondences";
  else if (overlap < s.min_overlap_fraction)
    r.failure = "too little overlap";
  else if (degenerate > s.max_degenerate_dof)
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
    return named(self().solve(origin.cloud(), origin.tree(), candidate, initial_T_origin_candidate));
  }
  /// Builds the origin's index here (completing a copy of the origin first where the estimator
  /// needs that); pass prepared clouds to register many candidates to one origin.
  RigidResult register_clouds(const PointCloud& origin, const PointCloud& candidate,
                              const Pose& initial_T_origin_candidate = Pose::Identity()) const {
    const std::optional<PointCloud> copy = self().completed(origin);
    const PointCloud& o = copy ? *copy : origin;
    Index tree;
    tree.build(o.points);
    return named(self().solve(o, tree, candidate, initial_T_origin_candidate));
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
  static RigidResult named(RigidResult r) {
    r.method = Derived::name();
    return r;
  }
};

}  // namespace detail

}  // namespace ifs
