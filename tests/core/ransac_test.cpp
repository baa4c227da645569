// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <ifs/registration/ransac.hpp>
#include <ifs/registration/rigid.hpp>
#include "test_util.hpp"

namespace ifs {
namespace {

using test::rotation_error_deg;

Pose known_transform() {
  return make_pose({0.30, -0.12, 0.45}, Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized())));
}

// Candidate points in a 4 x 3 x 3 m box in front of the camera; origin = T * candidate.
Correspondences synthetic(const Pose& T, int n, double outlier_fraction, double noise_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(-2.0, 2.0), uz(0.5, 3.5);
  std::normal_distribution<double> noise(0.0, noise_m);
  Correspondences c;
  const int outliers = int(std::lround(n * outlier_fraction));
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p(ux(rng), ux(rng) * 0.75, uz(rng));
    c.candidate.push_back(p);
    if (i < outliers)
      c.origin.push_back(Eigen::Vector3d(ux(rng), ux(rng), uz(rng)));  // a wrong match
    else
      c.origin.push_back(T * p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  return c;
}


TEST(FitRigid, ExactRecoveryWithoutNoise) {
  const Pose T = known_transform();
  const Correspondences c = synthetic(T, 50, 0.0, 0.0, 1);
  const auto fit = fit_rigid(c);
  ASSERT_TRUE(fit);
  EXPECT_TRUE(fit->isApprox(T, 1e-9));
  EXPECT_NEAR(fit->linear().determinant(), 1.0, 1e-12);
}

TEST(FitRigid, ReflectionSafe) {
  // A mirrored point set: the best proper rotation, never a reflection.
  Correspondences c;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1),
                                  Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(-1, 0.5, 2)}) {
    c.candidate.push_back(p);
    c.origin.push_back(Eigen::Vector3d(-p.x(), p.y(), p.z()));
  }
  const auto fit = fit_rigid(c);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->linear().determinant(), 1.0, 1e-9);
  EXPECT_TRUE((fit->linear().transpose() * fit->linear()).isIdentity(1e-9));
}

TEST(FitRigid, CollinearOrTooFewIsNoAnswer) {
  Correspondences line;
  for (int i = 0; i < 6; ++i) {
    line.candidate.push_back(Eigen::Vector3d(i, 2 * i, 1));
    line.origin.push_back(Eigen::Vector3d(i, 2 * i, 1));
  }
  EXPECT_FALSE(fit_rigid(line));
  Correspondences two;
  two.candidate = {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 1)};
  two.origin = two.candidate;
  EXPECT_FALSE(fit_rigid(two));
}

TEST(FitRigid, TheQuaternionFitFindsTheSvdFitsOptimum) {
  // RANSAC's hypotheses use fit_rigid_quaternion: on 4-point samples (noisy and exact, any
  // rotation up to a half turn, wrong matches, a mirrored set) it must give fit_rigid's pose.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(0.0, 3.14159265358979323846), u(-1.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Pose T = make_pose({u(rng), u(rng), u(rng)}, Eigen::Quaterniond(Eigen::AngleAxisd(angle(rng), axis)));
    const Correspondences c = synthetic(T, 4 + trial % 3, trial % 4 == 0 ? 0.5 : 0.0, trial % 2 ? 0.01 : 0.0,
                                        std::uint64_t(trial));
    std::vector<int> all(c.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = int(i);
    const auto svd = fit_rigid(c, &all);
    const auto quat = fit_rigid_quaternion(c, all);
    ASSERT_EQ(bool(svd), bool(quat)) << trial;
    if (!svd) continue;
    EXPECT_LT((svd->matrix() - quat->matrix()).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_NEAR(quat->linear().determinant(), 1.0, 1e-12) << trial;
    ++compared;
  }
  EXPECT_EQ(compared, 2000);
  // A mirrored set: the best proper rotation, as fit_rigid gives it.
  Correspondences m;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1),
                                  Eigen::Vector3d(1, 1, 1)}) {
    m.candidate.push_back(p);
    m.origin.push_back(Eigen::Vector3d(-p.x(), p.y(), p.z()));
  }
  const std::vector<int> four{0, 1, 2, 3};
  ASSERT_TRUE(fit_rigid_quaternion(m, four));
  EXPECT_LT((fit_rigid(m, &four)->matrix() - fit_rigid_quaternion(m, four)->matrix()).cwiseAbs().maxCoeff(), 1e-9);
  // Collinear: no answer from either.
  Correspondences line;
  for (int i = 0; i < 4; ++i) {
    line.candidate.push_back(Eigen::Vector3d(i, 2 * i, 1));
    line.origin.push_back(Eigen::Vector3d(i, 2 * i, 1));
  }
  EXPECT_FALSE(fit_rigid_quaternion(line, four));
}

TEST(Ransac, TheDegenerateSampleTestAgreesWithTheEigenvalues) {
  // RANSAC calls a sample degenerate when the middle eigenvalue of its covariance is below
  // (1 cm)^2; the sign test must agree with the eigenvalues on random 4-point covariances of
  // every shape (spread, planar, nearly collinear, coincident), away from exact ties.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const double m = 1e-4;
  int below = 0, above = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double sx = std::pow(10.0, -3.0 + 3.0 * double(trial % 7) / 6.0), sy = sx * double(trial % 5) / 4.0;
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    Eigen::Vector3d p[4], mean = Eigen::Vector3d::Zero();
    for (auto& q : p) {
      q = Eigen::Vector3d(sx * g(rng), sy * g(rng), 0.02 * sy * g(rng));
      mean += q / 4.0;
    }
    for (const auto& q : p) C += (q - mean) * (q - mean).transpose() / 4.0;
    const Eigen::Matrix3d R = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    C = (R * C * R.transpose()).eval();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
    const double mid = es.eigenvalues()(1);
    if (std::abs(mid - m) < 1e-9) continue;
    EXPECT_EQ(detail::middle_eigenvalue_below(C, m), mid < m) << trial << " middle eigenvalue " << mid;
    (mid < m ? below : above)++;
  }
  EXPECT_GT(below, 2000);
  EXPECT_GT(above, 2000);
}

// The four-at-a-time inlier count is the Eigen expression's count, bit for bit: with the
// threshold set to one point's squared distance as Eigen computes it, that point (and every
// one at the same distance) must count, and one ulp below it must not, for every point of
// every hypothesis, on the scalar kernel and on the CPU's own.
TEST(RansacInlierCount, IsTheEigenExpressions) {
  std::mt19937_64 rng(11);
  auto unit = [&rng] { return double(rng() >> 11) * 0x1.0p-53 * 2.0 - 1.0; };  // [-1, 1), every library alike
  Correspondences c;
  for (int i = 0; i < 61; ++i) {  // not a multiple of the four-wide step: the tail runs too
    const Eigen::Vector3d p(2.0 * unit(), 1.5 * unit(), 2.0 + 1.5 * unit());
    c.candidate.push_back(p);
    c.origin.push_back(p + 0.05 * Eigen::Vector3d(unit(), unit(), unit()));
  }
  const detail::CoordinateArrays a(c);
  int checks = 0;
  for (int h = 0; h < 40; ++h) {
    const Eigen::Vector3d axis = Eigen::Vector3d(unit(), unit(), unit()).normalized();
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.2 * unit(), axis).toRotationMatrix();
    const Eigen::Vector3d t = 0.05 * Eigen::Vector3d(unit(), unit(), unit());
    std::vector<double> d2;
    for (std::size_t i = 0; i < c.size(); ++i) d2.push_back((c.origin[i] - (R * c.candidate[i] + t)).squaredNorm());
    for (double thr2 : d2)
      for (double thr : {thr2, std::nextafter(thr2, 0.0)}) {
        const int want = int(std::count_if(d2.begin(), d2.end(), [thr](double v) { return v <= thr; }));
        EXPECT_EQ(detail::count_within(a, R, t, thr, /*generic=*/true), want) << h;
        EXPECT_EQ(detail::count_within(a, R, t, thr), want) << h;
        ++checks;
      }
  }
  EXPECT_EQ(checks, 40 * 61 * 2);
}

TEST(Ransac, RecoversKnownTransformWithHalfOutliersAndNoise) {
  const Pose T = known_transform();
  const Correspondences c = synthetic(T, 400, 0.5, 0.005, 7);
  RansacSvdEstimator est;
  const RigidResult r = est.estimate(c);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_LT((r.T_origin_candidate.translation() - T.translation()).norm(), 0.005);
  EXPECT_LT(rotation_error_deg(r.T_origin_candidate, T), 0.3);
  // Every true inlier lies within 40 mm (noise sigma 5 mm), almost no outlier does.
  EXPECT_GE(r.inliers, 198);
  EXPECT_LE(r.inliers, 205);
  EXPECT_LT(r.inlier_rmse_m, 0.012);
  EXPECT_EQ(r.correspondences, 400);
  for (int i : r.inlier_indices) EXPECT_LT((c.origin[i] - r.T_origin_candidate * c.candidate[i]).norm(), 0.04);
}

// Pre-rejection skips only samples no rigid motion makes all-inlier: over outlier shares from
// none to 80%, with and without it, the same draws, the same inliers and the same motion.
TEST(Ransac, PrerejectionChangesNoResult) {
  for (double outliers : {0.0, 0.3, 0.6, 0.8})
    for (std::uint64_t seed : {3u, 5u}) {
      const Correspondences c = synthetic(known_transform(), 300, outliers, 0.008, seed);
      RansacSettings on, off;
      on.prerejection = true;
      off.prerejection = false;
      const RigidResult a = RansacSvdEstimator(on).estimate(c), b = RansacSvdEstimator(off).estimate(c);
      ASSERT_TRUE(a.valid) << outliers;
      EXPECT_EQ(a.iterations, b.iterations) << outliers;
      EXPECT_EQ(a.inlier_indices, b.inlier_indices) << outliers;
      EXPECT_TRUE(a.T_origin_candidate.isApprox(b.T_origin_candidate, 1e-12)) << outliers;
      EXPECT_LT((a.T_origin_candidate.translation() - known_transform().translation()).norm(), 0.01) << outliers;
    }
}

TEST(Ransac, DeterministicForAGivenSeed) {
  const Correspondences c = synthetic(known_transform(), 300, 0.6, 0.01, 11);
  RansacSvdEstimator a, b;
  const RigidResult ra = a.estimate(c), rb = b.estimate(c), ra2 = a.estimate(c);
  EXPECT_EQ(ra.inlier_indices, rb.inlier_indices);
  EXPECT_EQ(ra.inlier_indices, ra2.inlier_indices);
  EXPECT_TRUE(ra.T_origin_candidate.isApprox(rb.T_origin_candidate, 0.0));
  EXPECT_EQ(ra.iterations, rb.iterations);
}

TEST(Ransac, MinimalSamplesOfThreeWork) {
  const Pose T = known_transform();
  RansacSettings s;
  s.sample_size = 3;
  const RigidResult r = RansacSvdEstimator(s).estimate(synthetic(T, 200, 0.4, 0.003, 3));
  ASSERT_TRUE(r.valid);
  EXPECT_LT((r.T_origin_candidate.translation() - T.translation()).norm(), 0.005);
}

TEST(Ransac, TooFewCorrespondencesIsInvalidNotAnException) {
  const Correspondences c = synthetic(known_transform(), 8, 0.0, 0.0, 5);
  const RigidResult r = RansacSvdEstimator().estimate(c);
  EXPECT_FALSE(r.valid);
  EXPECT_STREQ(r.failure, "too few correspondences");
  EXPECT_FALSE(RansacSvdEstimator().estimate(Correspondences{}).valid);
}

TEST(Ransac, PureOutliersAreInvalid) {
  const Correspondences c = synthetic(known_transform(), 200, 1.0, 0.0, 9);
  const RigidResult r = RansacSvdEstimator().estimate(c);
  EXPECT_FALSE(r.valid);
  EXPECT_LT(r.inliers, 12);
}

TEST(Ransac, DegenerateCollinearDataIsRejected) {
  // All matches on one line: no sample fixes the rotation about it.
  Correspondences c;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d p(0.01 * i, 0.02 * i, 2.0);
    c.candidate.push_back(p);
    c.origin.push_back(p + Eigen::Vector3d(0.1, 0, 0));
  }
  const RigidResult r = RansacSvdEstimator().estimate(c);
  EXPECT_FALSE(r.valid);
  EXPECT_STREQ(r.failure, "no non-degenerate hypothesis");
}

TEST(Ransac, RejectsBadSettings) {
  RansacSettings s;
  s.sample_size = 2;
  const Correspondences c = synthetic(known_transform(), 50, 0.0, 0.0, 5);
  EXPECT_THROW(RansacSvdEstimator(s).estimate(c), InvalidArgument);
  s = {};
  s.inlier_threshold_m = 0.0;
  EXPECT_THROW(RansacSvdEstimator(s).estimate(c), InvalidArgument);
}

}  // namespace
}  // namespace ifs
