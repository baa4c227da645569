// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <ifs/registration/ransac.hpp>
#include <ifs/registration/uncertainty.hpp>

namespace ifs {
namespace {

Pose motion() { return make_pose({0.25, -0.05, 0.60}, Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d(0.2, 1, 0.1).normalized()))); }

// Candidate points: n in a box of half-extents (hx, hy, hz) centred at depth z0; origin = T p.
Correspondences box(const Pose& T, int n, double hx, double hy, double hz, double z0, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Correspondences c;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p(hx * u(rng), hy * u(rng), z0 + hz * u(rng));
    c.candidate.push_back(p);
    c.origin.push_back(T * p);
  }
  return c;
}

std::vector<int> all(const Correspondences& c) {
  std::vector<int> v(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) v[i] = int(i);
  return v;
}

// A draw from the model's covariance of point p.
Eigen::Vector3d draw(const DepthNoiseModel& m, const Eigen::Vector3d& p, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Matrix3d L = m.point_covariance(p).llt().matrixL();
  return L * Eigen::Vector3d(g(rng), g(rng), g(rng));
}

TEST(RegistrationSigma, PredictsTheSpreadOfTheFitUnderTheModelsNoise) {
  // Monte Carlo: noisy copies of exact correspondences, each fitted by least squares; the
  // spread of the fitted candidate positions against the information's prediction. The SVD
  // fit is unweighted, hence at best as good as the bound (ratio >= 1, Cramer-Rao) and, with
  // depths of 1.5-2.5 m (axial noise 4-8 mm, similar weights), not much worse.
  const Pose T = motion();
  const DepthNoiseModel model;
  const Correspondences exact = box(T, 40, 1.2, 0.8, 0.5, 2.0, 7);
  const RegistrationSigma predicted = registration_sigma(rigid_fit_information(exact, all(exact), T, model), T);
  ASSERT_TRUE(predicted.finite());
  std::mt19937_64 rng(11);
  const int trials = 400;
  Eigen::Matrix3d cov_t = Eigen::Matrix3d::Zero();
  for (int k = 0; k < trials; ++k) {
    Correspondences c = exact;
    for (std::size_t i = 0; i < c.size(); ++i) {
      c.candidate[i] += draw(model, exact.candidate[i], rng);
      c.origin[i] += draw(model, exact.origin[i], rng);
    }
    const auto fit = fit_rigid(c);
    ASSERT_TRUE(fit);
    const Eigen::Vector3d d = fit->translation() - T.translation();
    cov_t += d * d.transpose() / trials;
  }
  const double empirical = std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov_t).eigenvalues().maxCoeff());
  EXPECT_GT(empirical / predicted.translation_m, 0.85) << empirical << " vs " << predicted.translation_m;
  EXPECT_LT(empirical / predicted.translation_m, 1.5) << empirical << " vs " << predicted.translation_m;
}

TEST(RegistrationSigma, ScalesWithTheSquareRootOfTheCount) {
  // Every correspondence twice: the information doubles, each sigma shrinks by sqrt(2).
  const Pose T = motion();
  const Correspondences c = box(T, 30, 1.0, 0.7, 0.4, 2.5, 3);
  Correspondences twice = c;
  twice.origin.insert(twice.origin.end(), c.origin.begin(), c.origin.end());
  twice.candidate.insert(twice.candidate.end(), c.candidate.begin(), c.candidate.end());
  const RegistrationSigma once = registration_sigma(rigid_fit_information(c, all(c), T), T);
  const RegistrationSigma both = registration_sigma(rigid_fit_information(twice, all(twice), T), T);
  EXPECT_NEAR(once.translation_m / both.translation_m, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(once.rotation_deg / both.rotation_deg, std::sqrt(2.0), 1e-9);
}

TEST(RegistrationSigma, CollinearPointsLeaveARotationFree) {
  const Pose T = motion();
  Correspondences c;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d p(0.3, -0.2 + 0.02 * i, 3.5);  // a vertical line 3.5 m away
    c.candidate.push_back(p);
    c.origin.push_back(T * p);
  }
  const RegistrationSigma s = registration_sigma(rigid_fit_information(c, all(c), T), T);
  EXPECT_FALSE(s.finite());
  EXPECT_FALSE(registration_sigma(Information6::Zero(), T).finite());
}

TEST(RegistrationSigma, FarAndNarrowIsWorseThanNearAndWide) {
  // The door-frame case: a thin strip far away against a spread near set, same count.
  const Pose T = motion();
  const Correspondences strip = box(T, 25, 0.20, 0.025, 0.01, 3.5, 5);
  const Correspondences spread = box(T, 25, 1.0, 0.7, 0.4, 1.5, 5);
  const double narrow = registration_sigma(rigid_fit_information(strip, all(strip), T), T).translation_m;
  const double wide = registration_sigma(rigid_fit_information(spread, all(spread), T), T).translation_m;
  EXPECT_GT(narrow, 0.05);
  EXPECT_LT(wide, 0.01);
}

TEST(RansacSigmaGate, RejectsInliersThatFixThePositionPoorly) {
  const Pose T = motion();
  RansacSvdEstimator gated;
  gated.settings.max_translation_sigma_m = 0.05;
  const Correspondences strip = box(T, 25, 0.20, 0.025, 0.01, 3.5, 9);
  const RigidResult r = gated.estimate(strip);
  EXPECT_FALSE(r.valid);
  EXPECT_STREQ(r.failure, "inliers constrain the motion poorly (collinear or far)");
  EXPECT_EQ(r.inliers, 25);  // the count stays what the threshold gave
  EXPECT_GT(r.sigma.translation_m, 0.05);

  const RigidResult ungated = RansacSvdEstimator{}.estimate(strip);  // the papers' RANSAC
  EXPECT_TRUE(ungated.valid);
  EXPECT_DOUBLE_EQ(ungated.sigma.translation_m, r.sigma.translation_m);

  const RigidResult wide = gated.estimate(box(T, 25, 1.0, 0.7, 0.4, 1.5, 9));
  EXPECT_TRUE(wide.valid);
  EXPECT_LT(wide.sigma.translation_m, 0.01);
  EXPECT_TRUE(wide.T_origin_candidate.isApprox(T, 1e-9));
}

}  // namespace
}  // namespace ifs
