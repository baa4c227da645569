// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Nearest-neighbour distances and the symmetric Chamfer distance on exactly known geometry:
// parallel planes, a subset, brute force on scattered points, the quantile rule.
#include <ifs/eval/mesh_distance.hpp>  // first: the header is self-contained

#include <cmath>
#include <cstdint>
#include <limits>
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

}  // namespace
}  // namespace ifs
