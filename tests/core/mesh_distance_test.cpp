// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Nearest-neighbour distances and the symmetric Chamfer distance on exactly known geometry:
// parallel planes, a subset, brute force on scattered points, the quantile rule; the rigid
// refinement on a room corner moved by a known motion.
#include <ifs/eval/mesh_distance.hpp>  // first: the header is self-contained

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace ifs {
namespace {

/// The points of an n x n grid of spacing h in the plane z = z0, x and y from 0.
std::vector<Eigen::Vector3d> plane(int n, double h, double z0) {
  std::vector<Eigen::Vector3d> p;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) p.emplace_back(i * h, j * h, z0);
  return p;
}

TEST(MeshDistance, ParallelPlanesOneCentimetreApartAreOneCentimetreApart) {
  // Same 2 cm grid on z = 0 and z = 0.01: each point's nearest is the one straight across.
  const auto a = plane(40, 0.02, 0.0), b = plane(40, 0.02, 0.01);
  const ChamferResult r = chamfer_distance(a, b);
  EXPECT_EQ(r.a_to_b.count, a.size());
  EXPECT_EQ(r.b_to_a.count, b.size());
  for (const DistanceStats* s : {&r.a_to_b, &r.b_to_a}) {
    EXPECT_NEAR(s->mean, 0.01, 1e-12);
    EXPECT_NEAR(s->median, 0.01, 1e-12);
    EXPECT_NEAR(s->p90, 0.01, 1e-12);
    EXPECT_NEAR(s->max, 0.01, 1e-12);
  }
  EXPECT_NEAR(r.chamfer, 0.01, 1e-12);
}

TEST(MeshDistance, ASubsetIsZeroOneWayAndMeasuresWhatItMissesTheOther) {
  // B = the columns i < 10 of a 20 x 20 grid (spacing 1 cm). B to A: 0. A to B: a point in
  // column i >= 10 is (i - 9) cm from column 9, so half the points are at 0 and the others at
  // 1 .. 10 cm, 20 of each.
  const int n = 20;
  const double h = 0.01;
  const auto a = plane(n, h, 0.0);
  std::vector<Eigen::Vector3d> b;
  for (const auto& p : a)
    if (p.x() < 9.5 * h) b.push_back(p);
  const ChamferResult r = chamfer_distance(a, b);
  EXPECT_EQ(r.b_to_a.max, 0.0);
  EXPECT_EQ(r.b_to_a.mean, 0.0);
  const double mean = (0.0 * 10 + h * (1 + 2 + 3 + 4 + 5 + 6 + 7 + 8 + 9 + 10)) / 20.0;  // per row
  EXPECT_NEAR(r.a_to_b.mean, mean, 1e-12);
  EXPECT_NEAR(r.a_to_b.max, 10 * h, 1e-12);
  // Sorted: 200 zeros, then 20 each of 1 .. 10 cm; the median sits between the 200th and 201st
  // (positions 199 and 200): (0 + 1 cm) / 2.
  EXPECT_NEAR(r.a_to_b.median, 0.5 * h, 1e-12);
  EXPECT_NEAR(r.chamfer, 0.5 * mean, 1e-12);
}

TEST(MeshDistance, MatchesBruteForceOnScatteredPoints) {
  std::uint64_t s = 12345;
  auto uniform = [&s] {  // deterministic LCG in [0, 1)
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return double(s >> 11) * (1.0 / 9007199254740992.0);
  };
  std::vector<Eigen::Vector3d> a, b;
  for (int i = 0; i < 500; ++i) a.emplace_back(uniform(), uniform(), uniform());
  for (int i = 0; i < 300; ++i) b.emplace_back(uniform(), uniform(), 0.2 * uniform());
  const std::vector<double> d = nearest_distances(a, b);
  ASSERT_EQ(d.size(), a.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& q : b) best = std::min(best, (a[i] - q).norm());
    EXPECT_DOUBLE_EQ(d[i], best) << i;
    sum += best;
  }
  const ChamferResult r = chamfer_distance(a, b);
  EXPECT_NEAR(r.a_to_b.mean, sum / double(a.size()), 1e-12);
  const ChamferResult again = chamfer_distance(a, b);
  EXPECT_EQ(r.chamfer, again.chamfer);  // deterministic
  EXPECT_EQ(r.a_to_b.p90, again.a_to_b.p90);
}

TEST(MeshDistance, QuantilesInterpolateBetweenOrderStatistics) {
  std::vector<double> v = {4.0, 1.0, 3.0, 2.0};
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile(v, 0.9), 3.7);  // position 2.7
  std::vector<double> none;
  EXPECT_TRUE(std::isnan(quantile(none, 0.5)));
  const DistanceStats s = distance_stats({0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0});
  EXPECT_DOUBLE_EQ(s.median, 5.0);
  EXPECT_DOUBLE_EQ(s.p90, 9.0);
  EXPECT_DOUBLE_EQ(s.p95, 9.5);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
}

TEST(MeshDistance, EmptySetsThrowNamingThem) {
  const auto a = plane(3, 0.1, 0.0);
  try {
    chamfer_distance(a, {}, "est.ply", "ref.ply");
    FAIL() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("ref.ply"), std::string::npos) << e.what();
  }
  EXPECT_THROW(chamfer_distance({}, a), InvalidArgument);
  EXPECT_THROW(nearest_distances(a, {}), InvalidArgument);
  EXPECT_TRUE(nearest_distances({}, a).empty());
}

/// A room's corner: floor z = 0, walls x = 0 and y = 0, 2 m x 2 m each on a 2 cm grid, plus a
/// box on the floor (so that no motion within a plane slides the set onto itself); `normals`
/// receives each point's exact surface normal.
std::vector<Eigen::Vector3d> corner(std::vector<Eigen::Vector3d>* normals = nullptr) {
  std::vector<Eigen::Vector3d> p, n;
  auto add = [&](const Eigen::Vector3d& x, const Eigen::Vector3d& nx) { p.push_back(x), n.push_back(nx); };
  const double h = 0.02;
  for (int j = 1; j <= 100; ++j)
    for (int i = 1; i <= 100; ++i) {
      add({i * h, j * h, 0.0}, Eigen::Vector3d::UnitZ());
      add({0.0, i * h, j * h}, Eigen::Vector3d::UnitX());
      add({i * h, 0.0, j * h}, Eigen::Vector3d::UnitY());
    }
  for (int j = 1; j <= 15; ++j)
    for (int i = 1; i <= 15; ++i) {
      add({0.8 + i * h, 0.6 + j * h, 0.3}, Eigen::Vector3d::UnitZ());   // its top
      add({0.8 + i * h, 0.6, j * h * 0.9}, -Eigen::Vector3d::UnitY());  // the side facing the y wall
      add({0.8, 0.6 + i * h, j * h * 0.9}, -Eigen::Vector3d::UnitX());  // the side facing the x wall
    }
  if (normals) *normals = n;
  return p;
}

/// 1.5 deg about a tilted axis and 2-3 cm: the size of what a trajectory alignment leaves.
Pose model_offset() {
  return make_pose(Eigen::Vector3d(0.02, -0.03, 0.015),
                   Eigen::Quaterniond(Eigen::AngleAxisd(1.5 * 3.14159265358979323846 / 180.0,
                                                        Eigen::Vector3d(0.3, -0.5, 1.0).normalized())));
}

TEST(ModelAlignment, PointToPlaneRecoversAKnownRigidOffsetAndTheDistancesVanish) {
  std::vector<Eigen::Vector3d> normals;
  const std::vector<Eigen::Vector3d> ref = corner(&normals);
  const std::vector<Eigen::Vector3d> est = transformed_points(ref, model_offset());
  EXPECT_GT(chamfer_distance(est, ref).chamfer, 0.01);
  const ModelAlignment al = refine_model_alignment(est, ref, normals);
  EXPECT_TRUE(al.converged);
  EXPECT_TRUE(al.point_to_plane);
  const PoseDifference d = pose_difference(al.T_b_a, model_offset().inverse());
  EXPECT_LT(d.translation_m, 1e-6);
  EXPECT_LT(d.rotation_deg, 1e-4);
  EXPECT_LT(chamfer_distance(transformed_points(est, al.T_b_a), ref).chamfer, 1e-6);
  EXPECT_LT(al.pair_rmse_m, 1e-6);
}

TEST(ModelAlignment, PointToPointRecoversItOnScatteredPoints) {
  // Points scattered through a box (no surface to slide along): the nearest neighbours become
  // the true partners and the fit exact.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> ref;
  for (int i = 0; i < 4000; ++i) ref.emplace_back(u(rng), u(rng), 0.5 * u(rng));
  const std::vector<Eigen::Vector3d> est = transformed_points(ref, model_offset());
  const ModelAlignment al = refine_model_alignment(est, ref);
  EXPECT_TRUE(al.converged);
  EXPECT_FALSE(al.point_to_plane);
  const PoseDifference d = pose_difference(al.T_b_a, model_offset().inverse());
  EXPECT_LT(d.translation_m, 1e-9);
  EXPECT_LT(d.rotation_deg, 1e-5);
}

TEST(ModelAlignment, AnAlignedPairStaysPutAndWhatCannotBeAlignedIsRefused) {
  std::vector<Eigen::Vector3d> normals;
  const std::vector<Eigen::Vector3d> ref = corner(&normals);
  const ModelAlignment same = refine_model_alignment(ref, ref, normals);
  EXPECT_TRUE(same.converged);
  EXPECT_LT(pose_difference(same.T_b_a, Pose::Identity()).translation_m, 1e-12);
  // A copy 5 m away has no pair within the 0.10 m bound: no alignment is made up.
  const std::vector<Eigen::Vector3d> far =
      transformed_points(ref, make_pose(Eigen::Vector3d(5.0, 0.0, 0.0), Eigen::Quaterniond::Identity()));
  EXPECT_THROW(refine_model_alignment(far, ref, normals), InvalidArgument);
  EXPECT_THROW(refine_model_alignment(far, ref), InvalidArgument);
  EXPECT_THROW(refine_model_alignment({}, ref), InvalidArgument);
  normals.pop_back();
  EXPECT_THROW(refine_model_alignment(ref, ref, normals), InvalidArgument);
}

TEST(ModelAlignment, VertexNormalsAreTheAreaWeightedTriangleNormals) {
  // A unit square in z = 0 as two triangles, both counter-clockwise seen from +z, and a vertex
  // no triangle uses.
  const std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {5, 5, 5}};
  const std::vector<std::array<std::uint32_t, 3>> t = {{{0, 1, 2}}, {{0, 2, 3}}};
  const std::vector<Eigen::Vector3d> n = vertex_normals(v, t);
  for (int i = 0; i < 4; ++i) EXPECT_LT((n[std::size_t(i)] - Eigen::Vector3d::UnitZ()).norm(), 1e-12) << i;
  EXPECT_TRUE(n[4].isZero(0.0));
  EXPECT_THROW(vertex_normals(v, {{{0, 1, 9}}}), InvalidArgument);
}

}  // namespace
}  // namespace ifs
