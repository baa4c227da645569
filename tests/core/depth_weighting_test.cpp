// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The Kinect depth-noise weighting of the ICP family (IcpSettings::depth_weighted) on exactly
// known data: a room whose points are measured with noise along each camera's viewing rays
// that grows with depth as the library's DepthNoiseModel says (1.9 mm at 1 m, 2 cm at 3.6 m).
// A fit that trusts every point alike lets the far, noisy wall pull the motion; the weighted
// one leans on the near surfaces, so over several draws it lands closer to the true motion.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/core/depth_noise_model.hpp>
#include <ifs/registration/icp.hpp>
#include <ifs/registration/point_cloud.hpp>

namespace ifs {
namespace {

// One plane patch of the room in the origin camera's frame: p = corner + a * u + b * v for
// a, b in [0, 1), with its unit normal.
struct Patch {
  Eigen::Vector3d corner, u, v, n;
};

// A near box's two faces (0.9-1.4 m), the floor and a side wall running out to the far wall,
// and the far wall at 3.6 m: six directions of motion pinned, noise from 2 mm to 2 cm.
std::vector<Patch> room() {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  return {
      {{-0.3, -0.3, 0.9}, 0.6 * X, 0.6 * Y, -Z},         // box front
      {{0.3, -0.3, 0.9}, 0.5 * Z, 0.6 * Y, X},           // box side
      {{-1.2, 0.8, 1.0}, 2.4 * X, 2.6 * Z, -Y},          // floor
      {{-1.2, -0.8, 1.0}, 1.6 * Y, 2.6 * Z, X},          // left wall
      {{-1.2, -0.8, 3.6}, 2.4 * X, 1.6 * Y, -Z},         // far wall
  };
}

// `per_patch` points on each patch of the room, in the origin camera's frame.
std::vector<Eigen::Vector3d> surface_points(int per_patch, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> pts;
  for (const Patch& p : room())
    for (int i = 0; i < per_patch; ++i) {
      const double a = unit(rng), b = unit(rng);
      pts.push_back(p.corner + a * p.u + b * p.v);
    }
  return pts;
}

// The surface points as a camera at T_origin_camera measures them, in its frame: each moved
// along its viewing ray by scale * sigma(z) * N(0, 1); the patches' exact normals.
PointCloud measure(const std::vector<Eigen::Vector3d>& surface, int per_patch, const Pose& T_origin_camera,
                   const DepthNoiseModel& noise, double scale, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const Pose T_camera_origin = T_origin_camera.inverse();
  const std::vector<Patch> patches = room();
  PointCloud c;
  for (std::size_t i = 0; i < surface.size(); ++i) {
    Eigen::Vector3d x = T_camera_origin * surface[i];
    x += x.normalized() * (scale * noise.axial_sigma_m(x.z()) * gauss(rng));
    c.points.push_back(x);
    c.normals.push_back(T_camera_origin.linear() * patches[i / std::size_t(per_patch)].n);
  }
  return c;
}

Pose true_motion() {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d(0.3, 1.0, 0.1).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.04, -0.02, 0.03);
  return T;
}

double error_m(const Pose& estimate, const Pose& truth) {
  // Translation error plus the rotation error's displacement at 2 m (both matter to a step).
  const double angle = Eigen::AngleAxisd(estimate.linear().transpose() * truth.linear()).angle();
  return (estimate.translation() - truth.translation()).norm() + 2.0 * angle;
}

template <class Estimator>
class DepthWeighting : public ::testing::Test {};
using Estimators = ::testing::Types<IcpPointToPoint, IcpPointToPlane, GeneralizedIcp>;
TYPED_TEST_SUITE(DepthWeighting, Estimators);

TYPED_TEST(DepthWeighting, WeightedIsCloserToTheTruthUnderDepthGrowingNoise) {
  const DepthNoiseModel noise;
  const Pose T = true_motion();
  constexpr int kSeeds = 6, kPerPatch = 1000;
  double sum_plain = 0.0, sum_weighted = 0.0;
  int weighted_better = 0;
  for (int s = 0; s < kSeeds; ++s) {
    // The same surface points in both frames (so that the pairs are the same points and the
    // depth noise, not the sampling, is what the fit has to average out).
    const std::vector<Eigen::Vector3d> surface = surface_points(kPerPatch, 100 + 3 * std::uint64_t(s));
    const PointCloud origin = measure(surface, kPerPatch, Pose::Identity(), noise, 1.0, 101 + 3 * std::uint64_t(s));
    const PointCloud cand = measure(surface, kPerPatch, T, noise, 1.0, 102 + 3 * std::uint64_t(s));
    TypeParam plain;
    plain.settings.max_rmse_m = 0.05;  // the far wall's noise is 2 cm in each frame
    plain.settings.max_correspondence_distance_m = 0.1;
    TypeParam weighted = plain;
    weighted.settings.depth_weighted = true;
    ASSERT_EQ(weighted.settings.depth_noise, noise);
    const RigidResult a = plain.register_clouds(origin, cand);
    const RigidResult b = weighted.register_clouds(origin, cand);
    ASSERT_TRUE(a.valid) << a.failure;
    ASSERT_TRUE(b.valid) << b.failure;
    const double ea = error_m(a.T_origin_candidate, T), eb = error_m(b.T_origin_candidate, T);
    sum_plain += ea, sum_weighted += eb;
    weighted_better += eb < ea ? 1 : 0;
    std::printf("[ weighting ] %s seed %d: unweighted %.2f mm, weighted %.2f mm\n", TypeParam::name(), s, ea * 1e3,
                eb * 1e3);
  }
  EXPECT_LT(sum_weighted, 0.8 * sum_plain) << "mean error weighted " << sum_weighted / kSeeds * 1e3 << " mm, unweighted "
                                           << sum_plain / kSeeds * 1e3 << " mm";
  EXPECT_GE(weighted_better, kSeeds - 1);
}

TYPED_TEST(DepthWeighting, ChangesNothingWhereEveryPointHasTheSameDepthNoise) {
  // A noise model without a depth term weights every pair alike: the same pose, to rounding.
  DepthNoiseModel flat;
  flat.m_per_m2 = 0.0;
  const Pose T = true_motion();
  const std::vector<Eigen::Vector3d> surface = surface_points(500, 6);
  const PointCloud origin = measure(surface, 500, Pose::Identity(), DepthNoiseModel{}, 1.0, 7);
  const PointCloud cand = measure(surface, 500, T, DepthNoiseModel{}, 1.0, 8);
  TypeParam plain;
  plain.settings.max_rmse_m = 0.05;
  TypeParam weighted = plain;
  weighted.settings.depth_weighted = true;
  weighted.settings.depth_noise = flat;
  const RigidResult a = plain.register_clouds(origin, cand), b = weighted.register_clouds(origin, cand);
  ASSERT_TRUE(a.valid && b.valid) << a.failure << " / " << b.failure;
  EXPECT_LT((a.T_origin_candidate.matrix() - b.T_origin_candidate.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(DepthNoiseModelWeights, PairWeightIsTheInverseSumOfVariancesScaledToTheBestRange) {
  const DepthNoiseModel m;
  EXPECT_DOUBLE_EQ(m.relative_variance(m.offset_m), 1.0);
  EXPECT_DOUBLE_EQ(m.pair_weight(m.offset_m, m.offset_m), 1.0);
  const double s1 = m.axial_sigma_m(1.0), s3 = m.axial_sigma_m(3.0), s0 = m.base_m;
  EXPECT_NEAR(m.pair_weight(1.0, 3.0), 2.0 * s0 * s0 / (s1 * s1 + s3 * s3), 1e-15);
  EXPECT_GT(m.pair_weight(1.0, 1.0), m.pair_weight(1.0, 3.0));
  // The point covariance: axial variance along the ray, lateral across it.
  const Eigen::Vector3d p(0.0, 0.0, 2.0);
  const Eigen::Matrix3d C = m.point_covariance(p);
  EXPECT_NEAR(C(2, 2), m.axial_sigma_m(2.0) * m.axial_sigma_m(2.0), 1e-15);
  EXPECT_NEAR(C(0, 0), m.lateral_sigma_m(2.0) * m.lateral_sigma_m(2.0), 1e-15);
}

}  // namespace
}  // namespace ifs
