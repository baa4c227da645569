// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Closed-form rigid alignment of 3D-3D correspondences (Kabsch / Umeyama, without scale).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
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

/// The same least-squares rigid motion of the selected correspondences (unweighted) by Horn's
/// unit quaternion method, its largest eigenvalue found as the root of the characteristic
/// polynomial by Newton's method and its eigenvector from the adjugate (Theobald 2005,
/// "QCP"): a few hundred flops and no iterative SVD, for RANSAC's hypotheses. The optimum is
/// the one fit_rigid finds (the proper rotation of least squares), to rounding. Where the
/// eigenvector is ill-conditioned (a near-repeated largest eigenvalue, as for nearly collinear
/// points) it returns fit_rigid's answer, so the two agree on degenerate sets too.
inline std::optional<Pose> fit_rigid_quaternion(const Correspondences& c, const std::vector<int>& indices) {
  const std::size_t n = indices.size();
  if (n < 3) return std::nullopt;
  Eigen::Vector3d mo = Eigen::Vector3d::Zero(), mc = Eigen::Vector3d::Zero();
  for (int i : indices) {
    mo += c.origin[std::size_t(i)];
    mc += c.candidate[std::size_t(i)];
  }
  mo /= double(n);
  mc /= double(n);
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();  // S(a, b) = sum (candidate - mc)_a (origin - mo)_b
  double e = 0.0;                               // sum of both sets' squared norms about their centroids
  for (int i : indices) {
    const Eigen::Vector3d a = c.candidate[std::size_t(i)] - mc, b = c.origin[std::size_t(i)] - mo;
    S += a * b.transpose();
    e += a.squaredNorm() + b.squaredNorm();
  }
  const double sxx = S(0, 0), sxy = S(0, 1), sxz = S(0, 2), syx = S(1, 0), syy = S(1, 1), syz = S(1, 2);
  const double szx = S(2, 0), szy = S(2, 1), szz = S(2, 2);
  Eigen::Matrix4d N;
  N << sxx + syy + szz, syz - szy, szx - sxz, sxy - syx,  //
      syz - szy, sxx - syy - szz, sxy + syx, szx + sxz,   //
      szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy,  //
      sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz;
  // det(N - l I) = l^4 + c2 l^2 + c1 l + c0 (N is traceless); its largest root is at most e / 2.
  const double c2 = -2.0 * S.squaredNorm(), c1 = -8.0 * S.determinant(), c0 = N.determinant();
  double l = 0.5 * e;
  for (int it = 0; it < 50; ++it) {
    const double p = ((l * l + c2) * l + c1) * l + c0, dp = (4.0 * l * l + 2.0 * c2) * l + c1;
    if (!(std::abs(dp) > 0.0)) break;
    const double step = p / dp;
    l -= step;
    if (std::abs(step) <= 1e-13 * std::max(1.0, std::abs(l))) break;
  }
  // The eigenvector: the adjugate of N - l I has rank one, adj = c q q^T; its largest diagonal
  // entry picks the best-conditioned column, the one computed.
  const Eigen::Matrix4d A = N - l * Eigen::Matrix4d::Identity();
  auto minor = [&A](int row, int col) {  // A without that row and column
    Eigen::Matrix3d m;
    for (int i = 0, ii = 0; i < 4; ++i) {
      if (i == row) continue;
      for (int j = 0, jj = 0; j < 4; ++j)
        if (j != col) m(ii, jj++) = A(i, j);
      ++ii;
    }
    return m.determinant();
  };
  double diag[4];
  int best = 0;
  for (int k = 0; k < 4; ++k) {
    diag[k] = minor(k, k);
    if (std::abs(diag[k]) > std::abs(diag[best])) best = k;
  }
  Eigen::Vector4d column;
  for (int r = 0; r < 4; ++r) column(r) = r == best ? diag[best] : ((r + best) % 2 ? -1.0 : 1.0) * minor(best, r);
  const double norm = column.norm(), scale = std::max(e, 1e-300);
  // A well-separated largest eigenvalue gives an adjugate of the order of the spectrum cubed.
  if (!(norm > 1e-6 * scale * scale * scale)) return fit_rigid(c, &indices);
  const Eigen::Vector4d q = column / norm;
  Pose T = Pose::Identity();
  T.linear() = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix();
  T.translation() = mo - T.linear() * mc;
  return T;
}

}  // namespace ifs
