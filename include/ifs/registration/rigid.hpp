// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Closed-form rigid alignment of 3D-3D correspondences (Kabsch / Umeyama, without scale).
#pragma once

#include <algorithm>
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SVD>

#include <ifs/core/features.hpp>
#include <ifs/core/pose.hpp>

namespace ifs {

/// 3D-3D correspondences: origin[i] (in the origin camera frame) matches candidate[i].
struct Correspondences {
  std::vector<Eigen::Vector3d> origin;
  std::vector<Eigen::Vector3d> candidate;
  std::size_t size() const noexcept { return origin.size(); }
};

/// The 3D correspondences of descriptor matches: origin.points[m.query] with candidate.points[m.train].
inline Correspondences lift_matches(const FrameFeatures& origin, const FrameFeatures& candidate,
                                    const std::vector<Match>& matches) {
  Correspondences c;
  c.origin.reserve(matches.size());
  c.candidate.reserve(matches.size());
  for (const Match& m : matches) {
    c.origin.push_back(origin.points[std::size_t(m.query)]);
    c.candidate.push_back(candidate.points[std::size_t(m.train)]);
  }
  return c;
}

/// The rigid transform T_origin_candidate minimising sum ||origin_i - T * candidate_i||^2 over
/// the selected indices (all when `indices` is null), by SVD of the cross-covariance
/// (Umeyama 1991, Eqs. 38-41, scale fixed to 1). Reflection-safe: det(R) = +1 always.
/// Returns nullopt for fewer than 3 points or a degenerate (collinear/coincident) set.
/// With `weights` (one per correspondence, > 0), the weighted least-squares solution.
inline std::optional<Pose> fit_rigid(const Correspondences& c, const std::vector<int>* indices = nullptr,
                                     const std::vector<double>* weights = nullptr) {
  const std::size_t n = indices ? indices->size() : c.size();
  if (n < 3) return std::nullopt;
  auto at = [&](std::size_t k) { return indices ? std::size_t((*indices)[k]) : k; };
  auto w = [&](std::size_t i) { return weights ? (*weights)[i] : 1.0; };
  Eigen::Vector3d mo = Eigen::Vector3d::Zero(), mc = Eigen::Vector3d::Zero();
  double wsum = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = at(k);
    mo += w(i) * c.origin[i];
    mc += w(i) * c.candidate[i];
    wsum += w(i);
  }
  if (!(wsum > 0.0)) return std::nullopt;
  mo /= wsum;
  mc /= wsum;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();  // sum w (candidate - mc)(origin - mo)^T
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = at(k);
    H += w(i) * (c.candidate[i] - mc) * (c.origin[i] - mo).transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  // Rank < 2 (all points on a line or one point): the rotation about that line is free.
  if (!(s(1) > 1e-12 * std::max(1.0, s(0)))) return std::nullopt;
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  Pose T = Pose::Identity();
  T.linear() = svd.matrixV() * D * svd.matrixU().transpose();
  T.translation() = mo - T.linear() * mc;
  return T;
}

}  // namespace ifs
