// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// NeighbourIndexConformance: the NeighbourIndex contract (pipeline/contracts.hpp) checked against exhaustive search.
//
//   INSTANTIATE_TYPED_TEST_SUITE_P(Mine, NeighbourIndexConformance, ::testing::Types<MyIndex>);
//
// The reference, BruteForceNeighbours, states the rules: nearest() is the exact nearest point
// within the squared radius, inclusive, -1 when none; knn() the k nearest, nearest first (all
// points when fewer than k); ties between equidistant points go to the lower index. Checked on
// random points (bounded and unbounded radii, exactly at and just inside the nearest
// distance), on a lattice and duplicate points (ties, exact squared distances), on empty and
// one-point indexes and on an index rebuilt over other points. same_neighbours() compares an
// index with any reference on given points, for tests on real clouds. Setup hook: make() only
// (an index is default constructible by contract).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <ifs/pipeline/contracts.hpp>
#include <ifs/registration/kdtree.hpp>
#include <ifs/testing/setup.hpp>
#include <ifs/testing/synthetic.hpp>

namespace ifs::testing {

/// The NeighbourIndex rules by exhaustive search (a NeighbourIndex itself).
class BruteForceNeighbours {
 public:
  void build(const std::vector<Eigen::Vector3d>& points) { pts_ = &points; }
  std::size_t size() const noexcept { return pts_ ? pts_->size() : 0; }
  int nearest(const Eigen::Vector3d& q, double max_d2, double& d2) const {
    int best = -1;
    double bd = max_d2;
    for (std::size_t i = 0; i < size(); ++i) {
      const double d = ((*pts_)[i] - q).squaredNorm();
      if (d < bd || (d == bd && best < 0)) best = int(i), bd = d;  // ascending i: ties keep the lower index
    }
    d2 = bd;
    return best;
  }
  std::vector<int> knn(const Eigen::Vector3d& q, int k) const {
    std::vector<std::pair<double, int>> all;
    for (std::size_t i = 0; i < size(); ++i) all.emplace_back(((*pts_)[i] - q).squaredNorm(), int(i));
    const std::size_t n = std::min(all.size(), std::size_t(std::max(0, k)));
    std::partial_sort(all.begin(), all.begin() + std::ptrdiff_t(n), all.end());
    std::vector<int> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = all[i].second;
    return out;
  }

 private:
  const std::vector<Eigen::Vector3d>* pts_ = nullptr;
};
static_assert(traits::check_neighbour_index<BruteForceNeighbours>());

/// Whether `index` answers every query as `reference` does (both built on the same points):
/// nearest (index, and squared distance when found) within each squared radius and unbounded,
/// exactly at the nearest distance (inclusive) and just inside it (none), knn for 1 and k.
template <class I, class R>
::testing::AssertionResult same_neighbours(const I& index, const R& reference, const std::vector<Eigen::Vector3d>& queries,
                                           int k, const std::vector<double>& radii2 = {0.25 * 0.25, 0.08 * 0.08, 0.01 * 0.01}) {
  if (index.size() != reference.size())
    return ::testing::AssertionFailure() << "size() " << index.size() << ", expected " << reference.size();
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const Eigen::Vector3d& x = queries[q];
    auto fail = [&](const std::string& what) {
      return ::testing::AssertionFailure() << "query " << q << " (" << x.transpose() << "): " << what;
    };
    double dr = 0.0, di = 0.0;
    std::vector<double> radii = radii2;
    radii.insert(radii.begin(), inf);
    for (double r2 : radii) {
      const int jr = reference.nearest(x, r2, dr), ji = index.nearest(x, r2, di);
      if (ji != jr) return fail("nearest within d2 " + std::to_string(r2) + " is " + std::to_string(ji) + ", expected " + std::to_string(jr));
      if (jr >= 0 && di != dr) return fail("squared distance " + std::to_string(di) + ", expected " + std::to_string(dr));
    }
    const int j = reference.nearest(x, inf, dr);
    if (j < 0) continue;
    if (index.nearest(x, dr, di) != j) return fail("a point exactly at the radius is not found (the radius is inclusive)");
    if (dr > 0.0 && index.nearest(x, std::nextafter(dr, 0.0), di) != -1) return fail("a point beyond the radius is found");
    if (index.knn(x, 1) != std::vector<int>{j}) return fail("knn(1) is not nearest()");
    if (index.knn(x, k) != reference.knn(x, k)) return fail("knn(" + std::to_string(k) + ") differs");
  }
  return ::testing::AssertionSuccess();
}

/// `n` random points in a flat box and `m` queries around and beyond it.
inline std::pair<std::vector<Eigen::Vector3d>, std::vector<Eigen::Vector3d>> random_points_and_queries(std::size_t n, std::size_t m,
                                                                                                   std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::Vector3d> pts(n), queries(m);
  for (auto& p : pts) p = {rng.uniform(-1, 1), rng.uniform(-1, 1), 0.3 * rng.uniform(-1, 1)};
  for (auto& q : queries) q = {1.2 * rng.uniform(-1, 1), 1.2 * rng.uniform(-1, 1), rng.uniform(-1, 1)};
  return {pts, queries};
}

/// A 10x10x6 lattice (spacing 0.125, exact in binary; index order unlike any split order) with
/// three duplicated points, and queries at cell centres, edge midpoints and lattice points.
inline std::pair<std::vector<Eigen::Vector3d>, std::vector<Eigen::Vector3d>> lattice_points_and_queries() {
  std::vector<Eigen::Vector3d> lattice, queries;
  const double s = 0.125;
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y)
      for (int z = 0; z < 6; ++z) lattice.emplace_back(s * y, s * z, s * x);
  for (int i : {17, 250, 431}) lattice.push_back(lattice[std::size_t(i)]);  // duplicates: the lower index wins
  for (int x = 0; x < 9; ++x)
    for (int y = 0; y < 9; ++y) {
      queries.emplace_back(s * x + s / 2, s * y + s / 2, 2.5 * s);
      queries.emplace_back(s * x, s * y + s / 2, 3.0 * s);
      queries.emplace_back(s * x, s * y, 2.0 * s);
    }
  for (int i : {17, 250, 431}) queries.push_back(lattice[std::size_t(i)]);
  return {lattice, queries};
}

template <class I>
void build_index(I& index, const std::vector<Eigen::Vector3d>& points) {
  index.build(points);
}

}  // namespace ifs::testing

template <class P>
class NeighbourIndexConformance : public ::testing::Test {
 public:
  using Policy = ifs::testing::policy_t<P>;
  static_assert(ifs::traits::check_neighbour_index<Policy>());
};
TYPED_TEST_SUITE_P(NeighbourIndexConformance);

TYPED_TEST_P(NeighbourIndexConformance, AgreesWithExhaustiveSearchOnRandomPoints) {
  using Index = typename TestFixture::Policy;
  for (std::uint64_t seed : {5u, 6u}) {
    const auto [pts, queries] = ifs::testing::random_points_and_queries(seed == 5 ? 3000 : 40, 300, seed);
    Index index;
    ifs::testing::build_index(index, pts);
    ifs::testing::BruteForceNeighbours ref;
    ref.build(pts);
    EXPECT_TRUE(ifs::testing::same_neighbours(index, ref, queries, 10)) << pts.size() << " points";
  }
}

TYPED_TEST_P(NeighbourIndexConformance, TiesGoToTheLowerIndex) {
  using Index = typename TestFixture::Policy;
  const auto [pts, queries] = ifs::testing::lattice_points_and_queries();
  Index index;
  ifs::testing::build_index(index, pts);
  ifs::testing::BruteForceNeighbours ref;
  ref.build(pts);
  for (int k : {1, 2, 5, 9, 30}) EXPECT_TRUE(ifs::testing::same_neighbours(index, ref, queries, k, {0.01, 0.0625})) << "k " << k;
  double d2 = 0.0;
  for (int i : {17, 250, 431}) {
    EXPECT_EQ(index.nearest(pts[std::size_t(i)], 0.0, d2), i) << "a duplicated point";
    EXPECT_EQ(d2, 0.0);
  }
}

TYPED_TEST_P(NeighbourIndexConformance, KnnGivesAtMostThePointsIndexed) {
  using Index = typename TestFixture::Policy;
  const auto [pts, queries] = ifs::testing::random_points_and_queries(25, 5, 9);
  Index index;
  ifs::testing::build_index(index, pts);
  ifs::testing::BruteForceNeighbours ref;
  ref.build(pts);
  for (const auto& q : queries) {
    EXPECT_TRUE(index.knn(q, 0).empty());
    EXPECT_EQ(index.knn(q, 100), ref.knn(q, 100));
    EXPECT_EQ(index.knn(q, 100).size(), pts.size());
  }
}

TYPED_TEST_P(NeighbourIndexConformance, EmptyOnePointAndRebuilt) {
  using Index = typename TestFixture::Policy;
  const std::vector<Eigen::Vector3d> none, one{Eigen::Vector3d(1, 2, 3)}, two{Eigen::Vector3d(5, 5, 5), Eigen::Vector3d(6, 5, 5)};
  double d2 = 0.0;
  {
    Index empty;
    ifs::testing::build_index(empty, none);
    EXPECT_EQ(empty.size(), 0u);
    EXPECT_EQ(empty.nearest(Eigen::Vector3d::Zero(), 1.0, d2), -1);
    EXPECT_TRUE(empty.knn(Eigen::Vector3d::Zero(), 3).empty());
  }
  Index index;
  ifs::testing::build_index(index, one);
  EXPECT_EQ(index.size(), 1u);
  EXPECT_EQ(index.nearest(Eigen::Vector3d(1, 2, 4), 1.0, d2), 0) << "the radius is inclusive";
  EXPECT_EQ(d2, 1.0);
  EXPECT_EQ(index.nearest(Eigen::Vector3d(1, 2, 4), 0.5, d2), -1);
  EXPECT_EQ(index.knn(Eigen::Vector3d::Zero(), 3), std::vector<int>{0});
  ifs::testing::build_index(index, two);  // rebuilt over other points: only those count
  EXPECT_EQ(index.size(), 2u);
  EXPECT_EQ(index.nearest(Eigen::Vector3d(1, 2, 3), 1.0, d2), -1);
  EXPECT_EQ(index.nearest(Eigen::Vector3d(5.5, 5, 5), 1.0, d2), 0) << "a tie: the lower index";
  EXPECT_EQ(index.knn(Eigen::Vector3d(5.5, 5, 5), 2), (std::vector<int>{0, 1}));
  ifs::testing::build_index(index, none);
  EXPECT_EQ(index.size(), 0u);
  EXPECT_EQ(index.nearest(Eigen::Vector3d(5, 5, 5), 1.0, d2), -1);
}

// The optional hinted lookup (has_nearest_hint_v): the answer of the plain one whatever the
// hint: none, out of range, the answer itself, a tied duplicate, another point, a far one.
TYPED_TEST_P(NeighbourIndexConformance, AHintNeverChangesTheNearest) {
  using Index = typename TestFixture::Policy;
  if constexpr (ifs::detail::has_nearest_hint_v<Index>) {
    for (int set = 0; set < 2; ++set) {
      const auto [pts, queries] =
          set == 0 ? ifs::testing::random_points_and_queries(2000, 300, 11) : ifs::testing::lattice_points_and_queries();
      Index index;
      ifs::testing::build_index(index, pts);
      const int n = int(pts.size());
      int checked = 0;
      for (std::size_t q = 0; q < queries.size(); ++q)
        for (double r2 : {std::numeric_limits<double>::infinity(), 0.0625, 0.01, 0.0}) {
          double d_plain = 0.0;
          const int plain = index.nearest(queries[q], r2, d_plain);
          for (int hint : {-1, n, n + 7, plain, 17, 250, 431, int(q % std::size_t(n)), n - 1, 0}) {
            double d_hint = -1.0;
            const int hinted = index.nearest(queries[q], r2, d_hint, hint);
            ASSERT_EQ(hinted, plain) << "query " << q << ", d2 " << r2 << ", hint " << hint;
            ASSERT_EQ(d_hint, d_plain) << "query " << q << ", d2 " << r2 << ", hint " << hint;
            ++checked;
          }
        }
      EXPECT_GT(checked, 1000);
    }
  } else {
    GTEST_SKIP() << "the index has no hinted nearest()";
  }
}

REGISTER_TYPED_TEST_SUITE_P(NeighbourIndexConformance, AgreesWithExhaustiveSearchOnRandomPoints, TiesGoToTheLowerIndex,
                            KnnGivesAtMostThePointsIndexed, EmptyOnePointAndRebuilt, AHintNeverChangesTheNearest);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(NeighbourIndexConformance);
