// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/registration/icp.hpp>
#include <ifs/registration/point_cloud.hpp>
#include "test_util.hpp"

namespace ifs {
namespace {

using test::kPi;
using test::rotation_error_deg;
using test::translation_error_m;



Pose motion(double angle_deg, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  return make_pose(t, Eigen::Quaterniond(Eigen::AngleAxisd(angle_deg * kPi / 180.0, axis.normalized())));
}

// ---- synthetic scenes ---------------------------------------------------------------------

// A room corner in the origin camera frame: back wall z = 2.5, floor y = 0.8, left wall
// x = -1.0, and a box on the floor (so that no plane pair leaves a slide free). Points sampled
// uniformly per face with Gaussian noise.
std::vector<Eigen::Vector3d> room_corner(int n, double noise_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, noise_m > 0.0 ? noise_m : 1.0);
  std::vector<Eigen::Vector3d> pts;
  auto lerp = [&](double a, double b) { return a + (b - a) * u01(rng); };
  for (int i = 0; i < n; ++i) {
    const double pick = u01(rng);
    Eigen::Vector3d p;
    if (pick < 0.35)
      p = {lerp(-1.0, 1.2), lerp(-0.8, 0.8), 2.5};  // back wall
    else if (pick < 0.6)
      p = {lerp(-1.0, 1.2), 0.8, lerp(1.0, 2.5)};  // floor
    else if (pick < 0.8)
      p = {-1.0, lerp(-0.8, 0.8), lerp(1.0, 2.5)};  // left wall
    else {  // box [0.2, 0.6] x [0.5, 0.8] x [1.6, 2.0]: top and two faces towards the camera
      const double f = u01(rng);
      if (f < 0.4)
        p = {lerp(0.2, 0.6), 0.5, lerp(1.6, 2.0)};
      else if (f < 0.7)
        p = {lerp(0.2, 0.6), lerp(0.5, 0.8), 1.6};
      else
        p = {0.2, lerp(0.5, 0.8), lerp(1.6, 2.0)};
    }
    if (noise_m > 0.0) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    pts.push_back(p);
  }
  return pts;
}

PointCloud with_attributes(std::vector<Eigen::Vector3d> pts, const Eigen::Vector3d& viewpoint = Eigen::Vector3d::Zero()) {
  PointCloud c;
  c.points = std::move(pts);
  estimate_normals_knn(c, 15, viewpoint);
  estimate_covariances(c, 20, 1e-3);
  return c;
}

PointCloud transformed(const PointCloud& c, const Pose& T) {
  PointCloud out;
  for (const auto& p : c.points) out.points.push_back(T * p);
  for (const auto& n : c.normals) out.normals.push_back(T.linear() * n);
  for (const auto& C : c.covariances) out.covariances.push_back(T.linear() * C * T.linear().transpose());
  return out;
}

// Candidate cloud of the same scene, sampled independently, seen from T_origin_candidate.
PointCloud candidate_of(const Pose& T_origin_candidate, int n, double noise_m, std::uint64_t seed) {
  std::vector<Eigen::Vector3d> pts = room_corner(n, noise_m, seed);
  const Pose T_c_o = T_origin_candidate.inverse();
  for (auto& p : pts) p = T_c_o * p;
  return with_attributes(std::move(pts));
}

// A depth image of the inside of the box [lo, hi] (metres, float) seen from T_room_camera.
Frame render_room(const Pose& T_room_camera, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double noise_m,
                  std::uint64_t seed) {
  const PinholeIntrinsics k = PinholeIntrinsics::from_fov(320, 240, 57.0 * kPi / 180.0, 43.0 * kPi / 180.0);
  FramePixels px;
  px.color = Image<std::uint8_t>(k.width, k.height, 3);
  px.depth_m = Image<float>(k.width, k.height, 1);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m > 0.0 ? noise_m : 1.0);
  const Eigen::Vector3d c = T_room_camera.translation();
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray_cam = k.back_project(u, v, 1.0);  // z = 1
      const Eigen::Vector3d d = T_room_camera.linear() * ray_cam;
      double t = 1e9;
      for (int a = 0; a < 3; ++a) {
        if (d(a) > 1e-12) t = std::min(t, (hi(a) - c(a)) / d(a));
        if (d(a) < -1e-12) t = std::min(t, (lo(a) - c(a)) / d(a));
      }
      double z = t;  // ray_cam has z = 1, so the depth along the optical axis is t
      if (noise_m > 0.0) z += noise(rng);
      px.depth_m.data()[std::size_t(v) * std::size_t(k.width) + std::size_t(u)] = float(z);
    }
  return make_owning_frame(std::move(px), ColorOrder::kRGB, 1.0, k, 0, 0.0);
}

// The room, an empty box: the camera near its origin looking along +z sees the back wall and,
// at its edges, the four others (the back wall is nearer than cloud_from_depth's 4 m cut-off,
// which would otherwise add a view-dependent boundary).
const Eigen::Vector3d kRoomLo(-1.2, -0.9, -1.0), kRoomHi(1.4, 1.0, 3.2);

// ---- KD-tree and clouds -------------------------------------------------------------------

TEST(KdTree3, NearestAndKnnMatchBruteForce) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> pts(2000);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  const KdTree3 tree(pts);
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3d x(u(rng), u(rng), u(rng));
    std::vector<std::pair<double, int>> all;
    for (std::size_t i = 0; i < pts.size(); ++i) all.push_back({(pts[i] - x).squaredNorm(), int(i)});
    std::sort(all.begin(), all.end());
    double d2 = 0.0;
    EXPECT_EQ(tree.nearest(x, 1e9, d2), all[0].second);
    EXPECT_DOUBLE_EQ(d2, all[0].first);
    const std::vector<int> nb = tree.knn(x, 10);
    ASSERT_EQ(nb.size(), 10u);
    for (int i = 0; i < 10; ++i) EXPECT_EQ(nb[std::size_t(i)], all[std::size_t(i)].second);
    // Within a radius smaller than the nearest distance: none.
    EXPECT_EQ(tree.nearest(x, all[0].first * 0.5, d2), -1);
  }
  const KdTree3 empty_tree(std::vector<Eigen::Vector3d>{});
  double d2 = 0.0;
  EXPECT_EQ(empty_tree.nearest(Eigen::Vector3d::Zero(), 1.0, d2), -1);
  EXPECT_TRUE(empty_tree.knn(Eigen::Vector3d::Zero(), 3).empty());
}

TEST(PointCloud, FromDepthHonoursBudgetWithNormalsFacingTheCamera) {
  const Frame f = render_room(Pose::Identity(), kRoomLo, kRoomHi, 0.0, 1);
  for (CloudSampling sampling : {CloudSampling::kRandom, CloudSampling::kVoxel}) {
    CloudSettings cs;
    cs.sampling = sampling;
    cs.voxel_size_m = 0.05;
    const PointCloud c = cloud_from_depth(f, cs);
    EXPECT_GT(c.size(), 2500u);
    EXPECT_LE(c.size(), 3000u);
    ASSERT_TRUE(c.has_normals());
    int on_wall = 0, wall = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      EXPECT_NEAR(c.normals[i].norm(), 1.0, 1e-9);
      EXPECT_LT(c.normals[i].dot(c.points[i]), 0.0);  // faces the camera
      if (c.points[i].z() > 3.19 && std::abs(c.points[i].x()) < 1.0 && std::abs(c.points[i].y()) < 0.7) {
        ++wall;
        on_wall += c.normals[i].z() < -0.999;  // the back wall's normal is -z
      }
    }
    EXPECT_GT(wall, 100);
    EXPECT_EQ(on_wall, wall);
    // Deterministic.
    const PointCloud again = cloud_from_depth(f, cs);
    ASSERT_EQ(again.size(), c.size());
    for (std::size_t i = 0; i < c.size(); ++i) EXPECT_EQ(again.points[i], c.points[i]);
  }
  // No depth: an empty cloud, not an exception.
  EXPECT_TRUE(cloud_from_depth(Frame{}).empty());
}

// The clouds' sampler keeps its permutation sparse; it must draw exactly what the plain partial
// Fisher-Yates over all n indices draws (the clouds, hence every dense result, depend on it).
TEST(PointCloud, SparseSamplerDrawsWhatTheFullFisherYatesDraws) {
  auto dense = [](std::size_t n, std::size_t k, std::uint64_t seed) {
    std::vector<std::size_t> idx(n);
    for (std::size_t i = 0; i < n; ++i) idx[i] = i;
    if (k >= n) return idx;
    std::mt19937_64 rng(seed);
    for (std::size_t i = 0; i < k; ++i) std::swap(idx[i], idx[i + std::size_t(rng() % std::uint64_t(n - i))]);
    idx.resize(k);
    std::sort(idx.begin(), idx.end());
    return idx;
  };
  for (std::size_t n : {0u, 1u, 7u, 100u, 5000u, 307200u})
    for (std::size_t k : {0u, 1u, 3u, 50u, 99u, 3750u, 400000u})
      for (std::uint64_t seed : {0x1c95eedULL, 42ULL}) {
        const std::vector<std::size_t> got = detail::sample_indices(n, k, seed);
        EXPECT_EQ(got, dense(n, k, seed)) << "n " << n << ", k " << k;
        EXPECT_EQ(got.size(), std::min(n, k));
      }
}

TEST(PointCloud, CovariancesArePlaneToPlane) {
  PointCloud c = with_attributes(room_corner(3000, 0.0, 3));
  ASSERT_TRUE(c.has_covariances());
  // A back-wall point far from the edges: its covariance has the small eigenvalue along z.
  for (std::size_t i = 0; i < c.size(); ++i) {
    const auto& p = c.points[i];
    if (p.z() == 2.5 && std::abs(p.x()) < 0.5 && std::abs(p.y()) < 0.4) {
      const Eigen::Vector3d z = c.covariances[i] * Eigen::Vector3d::UnitZ();
      EXPECT_NEAR(z.z(), 1e-3, 1e-6);
      EXPECT_NEAR((c.covariances[i] * Eigen::Vector3d::UnitX()).x(), 1.0, 1e-6);
      break;
    }
  }
}

// ---- each estimator recovers a known transform --------------------------------------------

TEST(IcpPointToPoint, RecoversExactTransformOnTheSamePoints) {
  const Pose T = motion(6.0, {0.2, 1.0, 0.1}, {0.06, -0.03, 0.04});
  const PointCloud origin = with_attributes(room_corner(3000, 0.0, 11));
  const PointCloud cand = transformed(origin, T.inverse());
  const RigidResult r = IcpPointToPoint().register_clouds(origin, cand);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_LT(translation_error_m(r.T_origin_candidate, T), 1e-6);
  EXPECT_LT(rotation_error_deg(r.T_origin_candidate, T), 1e-5);
  EXPECT_LT(r.inlier_rmse_m, 1e-6);
  EXPECT_EQ(r.inliers, 3000);
}

TEST(IcpPointToPoint, RecoversTransformOnNoisyResampledClouds) {
  const Pose T = motion(4.0, {0.2, 1.0, 0.1}, {0.04, -0.02, 0.03});
  const PointCloud origin = with_attributes(room_corner(20000, 0.002, 11));  // dense target
  const PointCloud cand = candidate_of(T, 3000, 0.002, 12);
  const RigidResult r = IcpPointToPoint().register_clouds(origin, cand);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_LT(translation_error_m(r.T_origin_candidate, T), 0.005);
  EXPECT_LT(rotation_error_deg(r.T_origin_candidate, T), 0.3);
}

TEST(IcpPointToPlane, RecoversTransformOnNoisyResampledClouds) {
  const Pose T = motion(6.0, {0.2, 1.0, 0.1}, {0.06, -0.03, 0.04});
  const PointCloud origin = with_attributes(room_corner(3000, 0.002, 11));
  const PointCloud cand = candidate_of(T, 3000, 0.002, 12);
  const RigidResult r = IcpPointToPlane().register_clouds(origin, cand);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_LT(translation_error_m(r.T_origin_candidate, T), 0.003);
  EXPECT_LT(rotation_error_deg(r.T_origin_candidate, T), 0.15);
  EXPECT_LT(r.inlier_rmse_m, 0.007);  // 2 mm noise on both clouds, 3-D: ~6 mm measured
}

TEST(IcpPointToPlane, SinglePlaneIsDegenerate) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) pts.push_back({-1.0 + i * 0.05, -1.0 + j * 0.05, 2.0});
  const PointCloud c = with_attributes(pts);
  const RigidResult r = IcpPointToPlane().register_clouds(c, c);
  EXPECT_FALSE(r.valid);
  EXPECT_STREQ(r.failure, "degenerate geometry");
}

// A corridor along the camera's z: floor y = 0.9, ceiling y = -1.1, walls x = -1.0 and x = 1.0,
// 0.5 to 4.5 m deep; no end wall, so nothing fixes the motion along z.
std::vector<Eigen::Vector3d> corridor(int n, double noise_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, noise_m);
  auto lerp = [&](double a, double b) { return a + (b - a) * u01(rng); };
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double pick = u01(rng), z = lerp(0.5, 4.5);
    Eigen::Vector3d p;
    if (pick < 0.25)
      p = {lerp(-1.0, 1.0), 0.9, z};
    else if (pick < 0.5)
      p = {lerp(-1.0, 1.0), -1.1, z};
    else if (pick < 0.75)
      p = {-1.0, lerp(-1.1, 0.9), z};
    else
      p = {1.0, lerp(-1.1, 0.9), z};
    pts.push_back(p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  return pts;
}

TEST(IcpPointToPlane, CorridorAxisKeepsTheInitialEstimateWhenDegenerateDirectionsAreAllowed) {
  const Pose T = motion(3.0, {0.3, 1.0, 0.2}, {0.05, -0.04, 0.30});  // 0.30 m along the corridor
  const PointCloud origin = with_attributes(corridor(4000, 0.002, 21));
  std::vector<Eigen::Vector3d> cpts = corridor(4000, 0.002, 22);
  for (auto& p : cpts) p = T.inverse() * p;
  const PointCloud cand = with_attributes(std::move(cpts));
  // The initial estimate: right along the axis (z 0.30), wrong across it and in rotation.
  Pose init = motion(0.0, {0, 0, 1}, {0.0, 0.0, 0.30});

  IcpPointToPlane strict;  // degenerate geometry is a failure
  EXPECT_FALSE(strict.register_clouds(origin, cand, init).valid);

  IcpPointToPlane icp;
  icp.settings.max_degenerate_dof = 2;
  icp.settings.min_constraint_eigenvalue = 0.005;
  const RigidResult r = icp.register_clouds(origin, cand, init);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_EQ(r.degenerate_dof, 1);
  // The observed directions recovered, the axis kept from the initial estimate.
  EXPECT_LT(rotation_error_deg(r.T_origin_candidate, T), 0.3);
  EXPECT_NEAR(r.T_origin_candidate.translation().x(), T.translation().x(), 0.01);
  EXPECT_NEAR(r.T_origin_candidate.translation().y(), T.translation().y(), 0.01);
  EXPECT_NEAR(r.T_origin_candidate.translation().z(), 0.30, 0.03);

  // From an initial estimate 0.2 m off along the axis, the axis stays where it started: the
  // geometry cannot say (the plain Gauss-Newton step would slide on noise).
  init.translation().z() = 0.10;
  const RigidResult off = icp.register_clouds(origin, cand, init);
  ASSERT_TRUE(off.valid) << off.failure;
  EXPECT_NEAR(off.T_origin_candidate.translation().z(), 0.10, 0.03);
}

TEST(GeneralizedIcp, RecoversTransformOnNoisyResampledClouds) {
  const Pose T = motion(6.0, {0.2, 1.0, 0.1}, {0.06, -0.03, 0.04});
  const PointCloud origin = with_attributes(room_corner(3000, 0.002, 11));
  const PointCloud cand = candidate_of(T, 3000, 0.002, 12);
  const RigidResult r = GeneralizedIcp().register_clouds(origin, cand);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_LT(translation_error_m(r.T_origin_candidate, T), 0.003);
  EXPECT_LT(rotation_error_deg(r.T_origin_candidate, T), 0.15);
}

TEST(GeneralizedIcp, AddsMissingCovariances) {
  const Pose T = motion(3.0, {0.0, 1.0, 0.0}, {0.03, 0.0, 0.02});
  PointCloud origin, cand;
  origin.points = room_corner(3000, 0.0, 11);
  cand.points = candidate_of(T, 3000, 0.0, 12).points;
  const RigidResult r = GeneralizedIcp().register_clouds(origin, cand);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_LT(translation_error_m(r.T_origin_candidate, T), 0.003);
}

// GICP's plane-to-plane cost lets surfaces slide along each other, so it converges from an
// initial guess that traps point-to-point ICP in a wrong local minimum.
// Measured (defaults, 100 iterations each): GICP 0.7 mm / 0.03 deg in 30 iterations;
// point-to-point still 14 mm / 1.4 deg off after 100, not converged.
TEST(GeneralizedIcp, ConvergesFromAWorseInitialGuessThanPointToPoint) {
  const Pose T = motion(35.0, {0.3, 1.0, 0.2}, Eigen::Vector3d(0.25, -0.10, 0.15).normalized() * 0.3);
  const PointCloud origin = with_attributes(room_corner(3000, 0.002, 11));
  const PointCloud cand = candidate_of(T, 3000, 0.002, 12);
  GeneralizedIcpSettings gs;
  gs.max_iterations = 100;
  const IcpPointToPointSettings ps;  // 100 iterations by default
  ASSERT_EQ(ps.max_iterations, gs.max_iterations);
  const RigidResult g = GeneralizedIcp(gs).register_clouds(origin, cand);
  const RigidResult p = IcpPointToPoint(ps).register_clouds(origin, cand);
  ASSERT_TRUE(g.valid) << g.failure;
  EXPECT_LT(translation_error_m(g.T_origin_candidate, T), 0.003);
  EXPECT_LT(rotation_error_deg(g.T_origin_candidate, T), 0.15);
  // Point-to-point from the same start: no valid result as accurate as GICP's.
  const bool p_good = p.valid && translation_error_m(p.T_origin_candidate, T) < 0.003 &&
                      rotation_error_deg(p.T_origin_candidate, T) < 0.15;
  EXPECT_FALSE(p_good) << "point-to-point: " << translation_error_m(p.T_origin_candidate, T) << " m, "
                       << rotation_error_deg(p.T_origin_candidate, T) << " deg, " << p.failure;
  // A milder start is within point-to-point's reach too (both estimators work there).
  const Pose mild = motion(10.0, {0.3, 1.0, 0.2}, Eigen::Vector3d(0.25, -0.10, 0.15).normalized() * 0.1);
  const RigidResult pm = IcpPointToPoint(ps).register_clouds(origin, candidate_of(mild, 3000, 0.002, 12));
  ASSERT_TRUE(pm.valid) << pm.failure;
  EXPECT_LT(translation_error_m(pm.T_origin_candidate, mild), 0.006);
}

// ---- conformance over all three estimators ------------------------------------------------

template <class E>
class IcpConformance : public ::testing::Test {};
// Accuracy on the rendered room (1 mm noise, 3000 points each). Point-to-point matches points
// of two independent samplings ~5 cm apart, so it is biased by the sampling: measured 16-18 mm
// / 0.41 deg against <= 1 mm / 0.02 deg for the other two.
template <class E> constexpr double kRenderedTolM = 0.0025;
template <> constexpr double kRenderedTolM<IcpPointToPoint> = 0.03;
template <class E> constexpr double kRenderedTolDeg = 0.06;
template <> constexpr double kRenderedTolDeg<IcpPointToPoint> = 0.7;
using Estimators = ::testing::Types<IcpPointToPoint, IcpPointToPlane, GeneralizedIcp>;
TYPED_TEST_SUITE(IcpConformance, Estimators);

TYPED_TEST(IcpConformance, IdentityOnIdenticalClouds) {
  const PointCloud c = with_attributes(room_corner(3000, 0.002, 31));
  const RigidResult r = TypeParam().register_clouds(c, c);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_LT(r.T_origin_candidate.translation().norm(), 1e-9);
  EXPECT_LT(rotation_error_deg(r.T_origin_candidate, Pose::Identity()), 1e-7);
  EXPECT_EQ(r.inliers, 3000);
  EXPECT_LT(r.inlier_rmse_m, 1e-9);
  EXPECT_STREQ(r.failure, "");
}

TYPED_TEST(IcpConformance, RecoversSmallMotionOnResampledClouds) {
  const Pose T = motion(3.0, {1.0, 0.5, 0.2}, {0.03, 0.02, -0.02});
  const PointCloud origin = with_attributes(room_corner(3000, 0.002, 41));
  const PointCloud cand = candidate_of(T, 3000, 0.002, 42);
  const RigidResult r = TypeParam().register_clouds(origin, cand);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_LT(translation_error_m(r.T_origin_candidate, T), 0.02);
  EXPECT_LT(rotation_error_deg(r.T_origin_candidate, T), 1.0);
  EXPECT_GT(r.iterations, 0);
}

TYPED_TEST(IcpConformance, Deterministic) {
  const Pose T = motion(4.0, {0.0, 1.0, 0.3}, {0.02, 0.0, 0.03});
  const PointCloud origin = with_attributes(room_corner(3000, 0.003, 51));
  const PointCloud cand = candidate_of(T, 3000, 0.003, 52);
  const TypeParam est;
  const RigidResult a = est.register_clouds(origin, cand), b = est.register_clouds(origin, cand);
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.inlier_indices, b.inlier_indices);
  EXPECT_EQ(std::memcmp(a.T_origin_candidate.matrix().data(), b.T_origin_candidate.matrix().data(), 16 * sizeof(double)), 0);
}

TYPED_TEST(IcpConformance, InvalidOnFarApartClouds) {
  const PointCloud origin = with_attributes(room_corner(3000, 0.002, 61));
  const PointCloud cand = transformed(origin, motion(0.0, {0, 0, 1}, {10.0, 0.0, 0.0}));
  const RigidResult r = TypeParam().register_clouds(origin, cand);
  EXPECT_FALSE(r.valid);
  EXPECT_STREQ(r.failure, "too few correspondences");
}

TYPED_TEST(IcpConformance, InvalidOnAnUnrelatedCloud) {
  // The candidate: a random blob in the same volume as the room corner (no common surface).
  const PointCloud origin = with_attributes(room_corner(3000, 0.002, 71));
  std::mt19937_64 rng(72);
  std::uniform_real_distribution<double> ux(-1.0, 1.2), uy(-0.8, 0.8), uz(1.0, 2.5);
  std::vector<Eigen::Vector3d> blob(3000);
  for (auto& p : blob) p = {ux(rng), uy(rng), uz(rng)};
  const RigidResult r = TypeParam().register_clouds(origin, with_attributes(blob));
  EXPECT_FALSE(r.valid) << "rmse " << r.inlier_rmse_m << " inliers " << r.inliers;
  EXPECT_STRNE(r.failure, "");
}

TYPED_TEST(IcpConformance, EmptyCloudIsInvalidNotAnException) {
  const PointCloud c = with_attributes(room_corner(500, 0.0, 81));
  const TypeParam est;
  for (const auto& [o, k] : {std::pair<PointCloud, PointCloud>{PointCloud{}, c}, {c, PointCloud{}}, {PointCloud{}, PointCloud{}}}) {
    RigidResult r;
    EXPECT_NO_THROW(r = est.register_clouds(o, k));
    EXPECT_FALSE(r.valid);
    EXPECT_STREQ(r.failure, "empty cloud");
  }
  EXPECT_NO_THROW(est.register_frames(Frame{}, Frame{}));
  EXPECT_FALSE(est.register_frames(Frame{}, Frame{}).valid);
}

TYPED_TEST(IcpConformance, DepthWeightingStillRecoversTheMotion) {
  const Pose T = motion(3.0, {1.0, 0.5, 0.2}, {0.03, 0.02, -0.02});
  const PointCloud origin = with_attributes(room_corner(3000, 0.002, 41));
  const PointCloud cand = candidate_of(T, 3000, 0.002, 42);
  TypeParam est;
  est.settings.depth_weighted = true;
  const RigidResult r = est.register_clouds(origin, cand);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_LT(translation_error_m(r.T_origin_candidate, T), 0.02);
  EXPECT_LT(rotation_error_deg(r.T_origin_candidate, T), 1.0);
}

TYPED_TEST(IcpConformance, RegistersRenderedDepthFrames) {
  // Two depth images of the same room from known poses; the relative pose is recovered.
  const Pose T_room_origin = motion(5.0, {0, 1, 0}, {0.0, 0.0, 0.0});
  const Pose T_room_cand = motion(9.0, {0.2, 1.0, 0.1}, {0.05, -0.02, 0.06});
  const Frame fo = render_room(T_room_origin, kRoomLo, kRoomHi, 0.001, 91);
  const Frame fc = render_room(T_room_cand, kRoomLo, kRoomHi, 0.001, 92);
  const Pose T = T_room_origin.inverse() * T_room_cand;
  const TypeParam est;
  const RigidResult r = est.register_frames(fo, fc);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_LT(translation_error_m(r.T_origin_candidate, T), kRenderedTolM<TypeParam>);
  EXPECT_LT(rotation_error_deg(r.T_origin_candidate, T), kRenderedTolDeg<TypeParam>);
  // The prepared-origin path gives the same answer.
  const PreparedCloud prepared(est.make_cloud(fo));
  const RigidResult p = est.register_prepared(prepared, est.make_cloud(fc));
  EXPECT_EQ(p.T_origin_candidate.matrix(), r.T_origin_candidate.matrix());
}

}  // namespace
}  // namespace ifs
