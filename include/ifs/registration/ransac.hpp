// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// RANSAC over 3D-3D correspondences with SVD hypotheses: the registration of the IFS paper
// (Section III.C): random samples of four matched pairs, a rigid hypothesis by SVD, inliers
// within a distance threshold, the hypothesis with most inliers kept, then a least-squares SVD
// refit on all its inliers.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include <ifs/core/cpu_features.hpp>
#include <ifs/core/error.hpp>
#include <ifs/registration/rigid.hpp>
#include <ifs/registration/rigid_result.hpp>
#include <ifs/registration/uncertainty.hpp>

namespace ifs {

/// Settings of RansacSvdEstimator. Distances in metres.
struct RansacSettings {
  double inlier_threshold_m = 0.04;  ///< the published sweet spot is 30-65 mm
  int max_iterations = 500;          ///< hypotheses drawn at most
  bool adaptive = true;              ///< stop once `confidence` of an all-inlier sample is reached
  double confidence = 0.999;
  int sample_size = 4;               ///< points per hypothesis: 4 as published, 3 is the minimum
  int min_inliers = 12;              ///< fewer inliers is an invalid result
  double min_sample_spread_m = 0.01; ///< a sample whose 2nd principal extent is below this is degenerate
  int refit_rounds = 2;              ///< least-squares refits on the inliers (each re-selects them)
  /// Weight the refit by the Kinect's axial depth noise (`noise`, below):
  /// w = 1 / (sigma(z_origin)^2 + sigma(z_candidate)^2) (DepthNoiseModel::pair_weight).
  /// (It had a model of its own before, sigma = 1.5 mm z^2 after Khoshelham and Elberink 2012;
  /// the library has one now.)
  bool depth_weighted_refit = false;
  /// After the least-squares refit, iteratively reweighted SVD refits on the same inliers with
  /// Cauchy weights w = 1 / (1 + (r / robust_scale_m)^2): the inlier set (and count) stays the
  /// one the threshold defines, but residuals near the threshold pull less. 0 turns it off.
  double robust_scale_m = 0.0;
  int robust_rounds = 5;
  /// The result is invalid when its inliers determine the candidate's position worse than this
  /// (the largest one-sigma of registration_sigma under `noise`, in metres): inliers along a
  /// line or in one small far patch. 0: no such check (the papers' RANSAC).
  double max_translation_sigma_m = 0.0;
  /// The sensor's depth noise: the weighted refit's weights and the result's information.
  DepthNoiseModel noise;
  std::uint64_t seed = 0x1f5eedULL;  ///< each estimate() starts from this seed: same input, same output
  /// Skip a sample whose pairs' distances differ between origin and candidate by more than twice
  /// the inlier threshold before fitting it: no rigid motion takes all four within the
  /// threshold, so it is not an all-inlier sample (a rigid motion keeps distances). The draw
  /// still counts as an iteration. It saves time, most where few matches are right, but not
  /// always nothing else: a hypothesis from such a sample can have had the most inliers (on
  /// 7-Scenes 1-2 keyframe choices of some strides change), hence off by default.
  bool prerejection = false;
};

namespace detail {

// Whether the middle eigenvalue of the symmetric C is below m, i.e. C - m I has two or more
// negative eigenvalues: the sign changes of its leading principal minors (Jacobi's rule), no
// trigonometry; where a minor is zero, the closed-form eigenvalues decide.
inline bool middle_eigenvalue_below(const Eigen::Matrix3d& C, double m) {
  const Eigen::Matrix3d A = C - m * Eigen::Matrix3d::Identity();
  const double d1 = A(0, 0), d2 = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0), d3 = A.determinant();
  if (d1 != 0.0 && d2 != 0.0 && d3 != 0.0)
    return int(d1 < 0.0) + int((d1 < 0.0) != (d2 < 0.0)) + int((d2 < 0.0) != (d3 < 0.0)) >= 2;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(C, Eigen::EigenvaluesOnly);  // closed form: a 3x3 needs no iterations
  return es.eigenvalues()(1) < m;               // ascending: (1) is the middle one
}

/// The correspondences as six coordinate arrays (origin x, y, z, candidate x, y, z): the layout
/// in which the inlier count of a hypothesis runs four points at a time.
struct CoordinateArrays {
  std::vector<double> ox, oy, oz, cx, cy, cz;
  explicit CoordinateArrays(const Correspondences& c) {
    for (auto* v : {&ox, &oy, &oz, &cx, &cy, &cz}) v->resize(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
      ox[i] = c.origin[i].x(), oy[i] = c.origin[i].y(), oz[i] = c.origin[i].z();
      cx[i] = c.candidate[i].x(), cy[i] = c.candidate[i].y(), cz[i] = c.candidate[i].z();
    }
  }
};

#if defined(__GNUC__) || defined(__clang__)
#define IFS_DETAIL_INLINE_ALWAYS inline __attribute__((always_inline))
#else
#define IFS_DETAIL_INLINE_ALWAYS inline
#endif

/// How many i have |origin_i - (R candidate_i + t)|^2 <= thr2. Each sum is taken in the order
/// in which Eigen evaluates (c.origin[i] - (R * c.candidate[i] + t)).squaredNorm() (rows 0 and 1
/// of the product as one packet, column by column, row 2 from its last column), so the count is
/// that expression's, bit for bit (RansacInlierCount.IsTheEigenExpressions asserts it); no
/// fused multiply-adds, which would round differently.
IFS_DETAIL_INLINE_ALWAYS int count_within_body(const CoordinateArrays& a, const Eigen::Matrix3d& R,
                                                const Eigen::Vector3d& t, double thr2) noexcept {
  const double r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2), r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2);
  const double r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2), t0 = t(0), t1 = t(1), t2 = t(2);
  const double *ox = a.ox.data(), *oy = a.oy.data(), *oz = a.oz.data();
  const double *cx = a.cx.data(), *cy = a.cy.data(), *cz = a.cz.data();
  const std::size_t n = a.ox.size();
  int k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = ox[i] - (((r00 * cx[i] + r01 * cy[i]) + r02 * cz[i]) + t0);
    const double dy = oy[i] - (((r10 * cx[i] + r11 * cy[i]) + r12 * cz[i]) + t1);
    const double dz = oz[i] - (((r22 * cz[i] + r21 * cy[i]) + r20 * cx[i]) + t2);
    k += ((dx * dx + dy * dy) + dz * dz) <= thr2 ? 1 : 0;
  }
  return k;
}

inline int count_within_generic(const CoordinateArrays& a, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                double thr2) noexcept {
  return count_within_body(a, R, t, thr2);
}

// AVX2 (four doubles a step) where the CPU has it. Not FMA: AVX2 alone has no fused multiply-add
// for the compiler to contract the products into.
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define IFS_DETAIL_AVX2_COUNT 1
__attribute__((target("avx2"))) inline int count_within_avx2(const CoordinateArrays& a, const Eigen::Matrix3d& R,
                                                             const Eigen::Vector3d& t, double thr2) noexcept {
  return count_within_body(a, R, t, thr2);
}
#endif

/// count_within_body on the widest kernel the CPU runs (`generic` forces the scalar one).
inline int count_within(const CoordinateArrays& a, const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double thr2,
                        bool generic = false) noexcept {
#ifdef IFS_DETAIL_AVX2_COUNT
  if (!generic && cpu_has_avx2()) return count_within_avx2(a, R, t, thr2);
#endif
  return count_within_generic(a, R, t, thr2);
}

}  // namespace detail

/// RANSAC + SVD rigid estimator: a RigidEstimator (pipeline/contracts.hpp). Its results have
/// method "ransac".
class RansacSvdEstimator {
 public:
  RansacSettings settings;

  RansacSvdEstimator() = default;
  explicit RansacSvdEstimator(RansacSettings s) : settings(s) {}

  RigidResult estimate(const Correspondences& c) const {
    check_settings();
    RigidResult r;
    r.method = "ransac";
    const int n = int(c.size());
    r.correspondences = n;
    if (c.origin.size() != c.candidate.size()) throw InvalidArgument("Correspondences: origin and candidate sizes differ");
    if (n < settings.sample_size || n < settings.min_inliers) {
      r.failure = "too few correspondences";
      return r;
    }
    const double thr2 = settings.inlier_threshold_m * settings.inlier_threshold_m;
    std::mt19937_64 rng(settings.seed);
    std::vector<int> sample(std::size_t(settings.sample_size));
    int best_count = 0;
    Pose best = Pose::Identity();
    int max_iter = settings.max_iterations;
    int degenerate = 0;
    int it = 0;
    const double max_stretch = 2.0 * settings.inlier_threshold_m;
    const detail::CoordinateArrays coords(c);
    for (; it < max_iter; ++it) {
      draw_sample(rng, n, sample);
      if (is_degenerate(c, sample)) {
        // Degenerate draws do not count towards the budget, up to a bound that keeps it finite.
        if (++degenerate < 10 * settings.max_iterations) --it;
        continue;
      }
      if (settings.prerejection && !keeps_distances(c, sample, max_stretch)) continue;
      const auto T = fit_rigid_quaternion(c, sample);
      if (!T) continue;
      const int count = detail::count_within(coords, T->linear(), T->translation(), thr2);
      if (count > best_count) {
        best_count = count;
        best = *T;
        if (settings.adaptive) max_iter = std::min(max_iter, adaptive_iterations(best_count, n));
      }
    }
    r.iterations = it;
    if (best_count < settings.sample_size) {
      r.failure = "no non-degenerate hypothesis";
      return r;
    }
    // Least-squares SVD refit on all inliers of the best hypothesis.
    Pose T = best;
    std::vector<int> inl = inliers_of(c, T, thr2);
    std::vector<double> weights;
    if (settings.depth_weighted_refit) {
      weights.resize(c.size());
      for (std::size_t i = 0; i < c.size(); ++i) weights[i] = settings.noise.pair_weight(c.origin[i].z(), c.candidate[i].z());
    }
    for (int round = 0; round < settings.refit_rounds; ++round) {
      const auto refit = fit_rigid(c, &inl, weights.empty() ? nullptr : &weights);
      if (!refit) break;
      std::vector<int> next = inliers_of(c, *refit, thr2);
      if (next.size() < inl.size()) break;  // never trade inliers away
      T = *refit;
      const bool same = next == inl;
      inl = std::move(next);
      if (same) break;
    }
    if (settings.robust_scale_m > 0.0 && inl.size() >= 3) {
      const double s2 = settings.robust_scale_m * settings.robust_scale_m;
      std::vector<double> w(c.size(), 0.0);
      for (int round = 0; round < settings.robust_rounds; ++round) {
        for (int i : inl) {
          const double r2 = (c.origin[std::size_t(i)] - T * c.candidate[std::size_t(i)]).squaredNorm();
          w[std::size_t(i)] = (weights.empty() ? 1.0 : weights[std::size_t(i)]) / (1.0 + r2 / s2);
        }
        const auto refit = fit_rigid(c, &inl, &w);
        if (!refit) break;
        T = *refit;
      }
    }
    r.T_origin_candidate = T;
    r.inliers = int(inl.size());
    double sse = 0.0;
    for (int i : inl) sse += (c.origin[std::size_t(i)] - T * c.candidate[std::size_t(i)]).squaredNorm();
    r.inlier_rmse_m = inl.empty() ? 0.0 : std::sqrt(sse / double(inl.size()));
    r.inlier_indices = std::move(inl);
    r.valid = r.inliers >= settings.min_inliers;
    if (!r.valid) {
      r.failure = "too few inliers";
      return r;
    }
    r.information = rigid_fit_information(c, r.inlier_indices, T, settings.noise);
    r.sigma = registration_sigma(r.information, T);
    if (settings.max_translation_sigma_m > 0.0 && !(r.sigma.translation_m <= settings.max_translation_sigma_m)) {
      r.valid = false;
      r.failure = "inliers constrain the motion poorly (collinear or far)";
    }
    return r;
  }

 private:
  void check_settings() const {
    if (settings.sample_size < 3) throw InvalidArgument("RANSAC sample_size must be at least 3");
    if (!(settings.inlier_threshold_m > 0.0)) throw InvalidArgument("RANSAC inlier threshold must be positive");
    if (settings.max_iterations < 1) throw InvalidArgument("RANSAC needs at least one iteration");
    if (!(settings.confidence > 0.0 && settings.confidence < 1.0))
      throw InvalidArgument("RANSAC confidence must be in (0, 1)");
  }

  // Distinct indices by partial Fisher-Yates on the fly; rng() % n keeps the sequence the same
  // on every standard library (std::uniform_int_distribution is implementation-defined).
  static void draw_sample(std::mt19937_64& rng, int n, std::vector<int>& sample) {
    for (std::size_t k = 0; k < sample.size(); ++k) {
      int idx;
      bool dup;
      do {
        idx = int(rng() % std::uint64_t(n));
        dup = false;
        for (std::size_t j = 0; j < k; ++j) dup |= sample[j] == idx;
      } while (dup);
      sample[k] = idx;
    }
  }

  // Whether every pair of the sample is as far apart in the candidate as in the origin, within
  // `tolerance`: true for any sample whose points a rigid motion puts within tolerance / 2.
  static bool keeps_distances(const Correspondences& c, const std::vector<int>& s, double tolerance) {
    for (std::size_t a = 0; a < s.size(); ++a)
      for (std::size_t b = a + 1; b < s.size(); ++b) {
        const std::size_t i = std::size_t(s[a]), j = std::size_t(s[b]);
        const double d_origin = (c.origin[i] - c.origin[j]).norm();
        const double d_candidate = (c.candidate[i] - c.candidate[j]).norm();
        if (std::abs(d_origin - d_candidate) > tolerance) return false;
      }
    return true;
  }

  // Near-collinear or coincident samples fix no rotation: reject them when the second
  // principal extent of either side is below min_sample_spread_m.
  bool is_degenerate(const Correspondences& c, const std::vector<int>& s) const {
    const double min_var = settings.min_sample_spread_m * settings.min_sample_spread_m;
    for (const auto* side : {&c.origin, &c.candidate}) {
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (int i : s) m += (*side)[std::size_t(i)];
      m /= double(s.size());
      Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
      for (int i : s) {
        const Eigen::Vector3d d = (*side)[std::size_t(i)] - m;
        C += d * d.transpose();
      }
      C /= double(s.size());
      if (detail::middle_eigenvalue_below(C, min_var)) return true;
    }
    return false;
  }

  static std::vector<int> inliers_of(const Correspondences& c, const Pose& T, double thr2) {
    std::vector<int> out;
    const Eigen::Matrix3d R = T.linear();
    const Eigen::Vector3d t = T.translation();
    for (std::size_t i = 0; i < c.size(); ++i)
      if ((c.origin[i] - (R * c.candidate[i] + t)).squaredNorm() <= thr2) out.push_back(int(i));
    return out;
  }

  // Iterations for `confidence` that one sample is all inliers, at inlier ratio w = k / n.
  int adaptive_iterations(int k, int n) const {
    const double w = double(k) / double(n);
    const double p_good = std::pow(w, settings.sample_size);
    if (p_good >= 1.0) return 1;
    if (p_good <= 0.0) return settings.max_iterations;
    const double iters = std::log(1.0 - settings.confidence) / std::log(1.0 - p_good);
    return int(std::min<double>(settings.max_iterations, std::ceil(iters)));
  }
};

}  // namespace ifs

#undef IFS_DETAIL_INLINE_ALWAYS
#undef IFS_DETAIL_AVX2_COUNT
