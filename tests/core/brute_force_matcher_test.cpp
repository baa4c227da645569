// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// BruteForceMatcher on synthetic descriptors with exactly known distances.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/core/error.hpp>

namespace ifs {
namespace {

/// Binary descriptors of `cols` bytes, row i given as the bit positions set in it.
Descriptors binary(int cols, const std::vector<std::vector<int>>& set_bits) {
  Descriptors d;
  d.kind = Descriptors::Kind::kBinary;
  d.rows = int(set_bits.size());
  d.cols = cols;
  d.bytes.assign(std::size_t(d.rows) * std::size_t(cols), 0);
  for (int i = 0; i < d.rows; ++i)
    for (int b : set_bits[std::size_t(i)])
      d.bytes[std::size_t(i) * std::size_t(cols) + std::size_t(b / 8)] |= std::uint8_t(1u << (b % 8));
  return d;
}

/// Bits 0 .. n-1 set.
std::vector<int> first_bits(int n, int from = 0) {
  std::vector<int> v;
  for (int b = from; b < from + n; ++b) v.push_back(b);
  return v;
}

Descriptors floats(int cols, const std::vector<std::vector<float>>& rows) {
  Descriptors d;
  d.kind = Descriptors::Kind::kFloat;
  d.rows = int(rows.size());
  d.cols = cols;
  for (const auto& r : rows) d.floats.insert(d.floats.end(), r.begin(), r.end());
  return d;
}

FrameFeatures features(Descriptors d) {
  FrameFeatures f;
  f.descriptors = std::move(d);
  return f;
}

MatcherSettings with_ratio(float ratio, bool mutual = false) {
  MatcherSettings s;
  s.ratio = ratio;
  s.mutual = mutual;
  return s;
}

int naive_hamming(const Descriptors& a, int i, const Descriptors& b, int j) {
  int d = 0;
  for (int k = 0; k < a.cols; ++k) {
    unsigned x = unsigned(a.binary_row(i)[k] ^ b.binary_row(j)[k]);
    for (; x; x >>= 1) d += int(x & 1u);
  }
  return d;
}

TEST(BruteForceMatcher, BinaryRatioTest) {
  // Origin row 0 is all zeros. Candidates: 2 bits, 10 bits away -> ratio 0.2.
  // Origin row 1 (bits 100..107 set): candidates at 8 (row 2) and 10 (row 3) bits -> ratio 0.8.
  const Descriptors origin = binary(32, {{}, first_bits(8, 100)});
  const Descriptors cand = binary(32, {first_bits(2), first_bits(10), first_bits(16, 100), first_bits(10, 20)});
  // Distances row 1: to c0 = 8 + 2 = 10, c1 = 18, c2 = 8, c3 = 18.
  ASSERT_EQ(naive_hamming(origin, 1, cand, 2), 8);
  ASSERT_EQ(naive_hamming(origin, 1, cand, 0), 10);

  std::vector<Match> m = BruteForceMatcher(with_ratio(0.8f)).match(origin, cand);
  ASSERT_EQ(m.size(), 1u);  // 8 < 0.8 * 10 is false: row 1 rejected
  EXPECT_EQ(m[0].query, 0);
  EXPECT_EQ(m[0].train, 0);
  EXPECT_EQ(m[0].distance, 2.0f);

  m = BruteForceMatcher(with_ratio(0.85f)).match(origin, cand);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[1].query, 1);
  EXPECT_EQ(m[1].train, 2);
  EXPECT_EQ(m[1].distance, 8.0f);

  m = BruteForceMatcher(with_ratio(0.15f)).match(origin, cand);
  EXPECT_TRUE(m.empty());  // 2 < 0.15 * 10 is false
}

TEST(BruteForceMatcher, TiesGoToLowerIndexAndFailTheRatioTest) {
  // Origin row 0 is 3 bits from candidates 1 and 2 (different bits), 20 from candidate 0.
  const Descriptors origin = binary(32, {{}});
  const Descriptors cand = binary(32, {first_bits(20), first_bits(3, 50), first_bits(3, 60)});
  // A tie between the two nearest is ambiguous: rejected by any ratio < 1 ...
  EXPECT_TRUE(BruteForceMatcher(with_ratio(0.99f)).match(origin, cand).empty());
  // ... and with the test off, the lower index wins.
  const std::vector<Match> m = BruteForceMatcher(with_ratio(1.0f)).match(origin, cand);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].train, 1);
  EXPECT_EQ(m[0].distance, 3.0f);
}

TEST(BruteForceMatcher, MutualCheck) {
  // Origin rows 0 and 1 both have candidate 0 nearest; row 1 is nearer to it (1 bit vs 2).
  // Origin row 2 is nearest to candidate 1 and candidate 1's nearest is row 2.
  const Descriptors origin = binary(32, {first_bits(2), first_bits(1), first_bits(4, 200)});
  const Descriptors cand = binary(32, {{}, first_bits(5, 200)});
  std::vector<Match> plain = BruteForceMatcher(with_ratio(1.0f)).match(origin, cand);
  ASSERT_EQ(plain.size(), 3u);
  EXPECT_EQ(plain[0].train, 0);
  EXPECT_EQ(plain[1].train, 0);
  EXPECT_EQ(plain[2].train, 1);

  std::vector<Match> mutual = BruteForceMatcher(with_ratio(1.0f, true)).match(origin, cand);
  ASSERT_EQ(mutual.size(), 2u);
  EXPECT_EQ(mutual[0].query, 1);
  EXPECT_EQ(mutual[0].train, 0);
  EXPECT_EQ(mutual[1].query, 2);
  EXPECT_EQ(mutual[1].train, 1);

  // A tie on the candidate side goes to the lower origin row.
  const Descriptors twins = binary(32, {first_bits(1), first_bits(1, 7)});  // both 1 bit from cand 0
  mutual = BruteForceMatcher(with_ratio(1.0f, true)).match(twins, cand);
  ASSERT_EQ(mutual.size(), 1u);
  EXPECT_EQ(mutual[0].query, 0);
}

TEST(BruteForceMatcher, MaxDistance) {
  const Descriptors origin = binary(32, {{}, {}});
  const Descriptors cand = binary(32, {first_bits(5), first_bits(40, 100)});
  MatcherSettings s = with_ratio(0.8f);
  EXPECT_EQ(BruteForceMatcher(s).match(origin, cand).size(), 2u);
  s.max_distance = 4.0f;
  EXPECT_TRUE(BruteForceMatcher(s).match(origin, cand).empty());
  s.max_distance = 5.0f;  // inclusive
  EXPECT_EQ(BruteForceMatcher(s).match(origin, cand).size(), 2u);
}

TEST(BruteForceMatcher, SingleCandidatePassesRatioTest) {
  const Descriptors origin = binary(32, {first_bits(3)});
  const Descriptors cand = binary(32, {first_bits(7)});
  const std::vector<Match> m = BruteForceMatcher().match(origin, cand);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].distance, 4.0f);
}

TEST(BruteForceMatcher, EmptyInputs) {
  const Descriptors none = binary(32, {});
  const Descriptors some = binary(32, {{}, first_bits(3)});
  EXPECT_TRUE(BruteForceMatcher().match(none, some).empty());
  EXPECT_TRUE(BruteForceMatcher().match(some, none).empty());
  EXPECT_TRUE(BruteForceMatcher().match(FrameFeatures{}, FrameFeatures{}).empty());
  EXPECT_TRUE(BruteForceMatcher().match(features(some), FrameFeatures{}).empty());
  EXPECT_EQ(BruteForceMatcher().match(features(some), features(some)).size(), 2u);
}

TEST(BruteForceMatcher, FloatL2) {
  // Origin (0,0,0,0); candidates at L2 3 (3,0,0,0)... use a 3-4-5 triangle: (3,4,..) is 5 away.
  const Descriptors origin = floats(4, {{0, 0, 0, 0}, {10, 10, 10, 10}});
  const Descriptors cand = floats(4, {{3, 4, 0, 0}, {0, 0, 6, 8}, {10, 10, 10, 11}});
  std::vector<Match> m = BruteForceMatcher(with_ratio(0.8f)).match(origin, cand);
  // Row 0: 5 vs 10 -> passes (0.5). Row 1: 1 vs next (to (3,4,0,0): sqrt(49+36+100+100)).
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].train, 0);
  EXPECT_FLOAT_EQ(m[0].distance, 5.0f);
  EXPECT_EQ(m[1].train, 2);
  EXPECT_FLOAT_EQ(m[1].distance, 1.0f);
  // The ratio applies to distances, not squared distances: 5 / 10 = 0.5.
  EXPECT_EQ(BruteForceMatcher(with_ratio(0.5f)).match(origin, cand).size(), 1u);   // row 0 out
  EXPECT_EQ(BruteForceMatcher(with_ratio(0.51f)).match(origin, cand).size(), 2u);  // row 0 in
  MatcherSettings s = with_ratio(0.8f);
  s.max_distance = 4.9f;
  m = BruteForceMatcher(s).match(origin, cand);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].query, 1);
}

TEST(BruteForceMatcher, FloatTiesAndMutual) {
  const Descriptors origin = floats(2, {{0, 0}, {0, 1}});
  const Descriptors cand = floats(2, {{1, 0}, {-1, 0}, {0, 1.5f}});
  // Row 0: tie (1 and 1) between candidates 0 and 1.
  std::vector<Match> m = BruteForceMatcher(with_ratio(1.0f)).match(origin, cand);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].train, 0);
  EXPECT_EQ(m[1].train, 2);
  m = BruteForceMatcher(with_ratio(0.9f)).match(origin, cand);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].query, 1);
  // Mutual: candidate 0's nearest origin row is row 0 (1 vs sqrt 2), candidate 2's is row 1.
  m = BruteForceMatcher(with_ratio(1.0f, true)).match(origin, cand);
  ASSERT_EQ(m.size(), 2u);
}

TEST(BruteForceMatcher, MatchesNaiveReferenceOnRandomDescriptors) {
  // Random descriptors of ORB, AKAZE (61 bytes: not a multiple of 8) and BRISK widths against
  // a naive bit-by-bit search; this exercises the word-wise (POPCNT) path.
  std::mt19937 rng(7);
  for (int cols : {32, 61, 64}) {
    SCOPED_TRACE(cols);
    auto make = [&](int rows) {
      Descriptors d;
      d.rows = rows;
      d.cols = cols;
      d.bytes.resize(std::size_t(rows) * std::size_t(cols));
      for (auto& b : d.bytes) b = std::uint8_t(rng());
      return d;
    };
    const Descriptors a = make(60);
    Descriptors b = make(80);
    // Rows 0..49 of b: rows of a with 0..49 random bits flipped (near and far matches);
    // row 50 repeats row 3 (a tie); the rest stay random.
    for (int j = 0; j < 50; ++j) {
      std::uint8_t* row = b.bytes.data() + std::size_t(j) * std::size_t(cols);
      const std::uint8_t* src = a.binary_row((j * 7) % a.rows);
      std::copy(src, src + cols, row);
      for (int k = 0; k < j; ++k) {
        const unsigned bit = unsigned(rng()) % unsigned(cols * 8);
        row[bit / 8] = std::uint8_t(row[bit / 8] ^ (1u << (bit % 8)));
      }
    }
    std::copy(b.binary_row(3), b.binary_row(3) + cols, b.bytes.data() + std::size_t(50) * std::size_t(cols));
    for (bool mutual : {false, true}) {
      const MatcherSettings s = with_ratio(0.9f, mutual);
      std::vector<Match> expected;
      for (int i = 0; i < a.rows; ++i) {
        int best = std::numeric_limits<int>::max(), second = best, bj = -1;
        for (int j = 0; j < b.rows; ++j) {
          const int d = naive_hamming(a, i, b, j);
          if (d < best) {
            second = best;
            best = d;
            bj = j;
          } else if (d < second) {
            second = d;
          }
        }
        if (!(float(best) < 0.9f * float(second))) continue;
        if (mutual) {
          int best_i = -1, best_d = std::numeric_limits<int>::max();
          for (int k = 0; k < a.rows; ++k)
            if (naive_hamming(a, k, b, bj) < best_d) best_d = naive_hamming(a, k, b, bj), best_i = k;
          if (best_i != i) continue;
        }
        expected.push_back({i, bj, float(best)});
      }
      const std::vector<Match> got = BruteForceMatcher(s).match(a, b);
      ASSERT_EQ(got.size(), expected.size());
      for (std::size_t k = 0; k < got.size(); ++k) {
        EXPECT_EQ(got[k].query, expected[k].query);
        EXPECT_EQ(got[k].train, expected[k].train);
        EXPECT_EQ(got[k].distance, expected[k].distance);
      }
      EXPECT_GT(expected.size(), 20u);
    }
  }
}

TEST(BruteForceMatcher, EveryBinaryKernelGivesTheScalarScanExactly) {
  // The portable, POPCNT and AVX-512 scans (those this CPU runs) on ORB-width rows: candidate
  // counts around the AVX-512 kernel's blocks of 8, and rows of 8 set bits out of 256, so that
  // equal distances (ties) are everywhere; each kernel's nearest, second-nearest and column
  // minima must equal the portable scan's.
  using detail::BinaryKernel;
  std::mt19937 rng(11);
  auto make = [&](int rows) {
    Descriptors d;
    d.rows = rows;
    d.cols = 32;
    d.bytes.assign(std::size_t(rows) * 32u, 0);
    for (int i = 0; i < rows; ++i)
      for (int k = 0; k < 8; ++k) {
        const unsigned bit = unsigned(rng()) % 256u;
        d.bytes[std::size_t(i) * 32u + bit / 8] |= std::uint8_t(1u << (bit % 8));
      }
    return d;
  };
  int compared = 0;
  for (int nb : {1, 7, 8, 9, 16, 61}) {
    const Descriptors a = make(37), b = make(nb);
    for (bool cols : {false, true}) {
      detail::Scan ref;
      ref.resize(a.rows, b.rows);
      detail::scan_binary(a, b, cols, ref, BinaryKernel::kGeneric);
      for (BinaryKernel k : {BinaryKernel::kPopcnt, BinaryKernel::kAvx512, BinaryKernel::kAuto}) {
        if (!detail::binary_kernel_available(k)) continue;
        SCOPED_TRACE(::testing::Message() << "candidates " << nb << " cols " << cols << " kernel " << int(k));
        detail::Scan got;
        got.resize(a.rows, b.rows);
        detail::scan_binary(a, b, cols, got, k);
        EXPECT_EQ(got.best, ref.best);
        EXPECT_EQ(got.second, ref.second);
        EXPECT_EQ(got.best_index, ref.best_index);
        EXPECT_EQ(got.col_bits, ref.col_bits);
        EXPECT_EQ(got.col_best_index, ref.col_best_index);
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 0);
}

TEST(BruteForceMatcher, FloatMatchesNaiveReferenceOnRandomDescriptors) {
  // SIFT-sized random descriptors (half of the candidates near copies of origin rows) against a
  // naive double-precision search; this exercises the vectorized (AVX2 where present) path.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> value(0.0f, 100.0f), noise(-4.0f, 4.0f);
  const int cols = 128;
  Descriptors a, b;
  a.kind = b.kind = Descriptors::Kind::kFloat;
  a.rows = 50;
  b.rows = 70;
  a.cols = b.cols = cols;
  for (int k = 0; k < a.rows * cols; ++k) a.floats.push_back(value(rng));
  for (int j = 0; j < b.rows; ++j)
    for (int k = 0; k < cols; ++k)
      b.floats.push_back(j < 35 ? a.float_row((j * 3) % a.rows)[k] + noise(rng) * float(1 + j % 5) : value(rng));
  auto dist = [&](int i, int j) {
    double d = 0;
    for (int k = 0; k < cols; ++k) d += double(a.float_row(i)[k] - b.float_row(j)[k]) * (a.float_row(i)[k] - b.float_row(j)[k]);
    return std::sqrt(d);
  };
  for (bool mutual : {false, true}) {
    std::vector<Match> expected;
    for (int i = 0; i < a.rows; ++i) {
      double best = 1e300, second = 1e300;
      int bj = -1;
      for (int j = 0; j < b.rows; ++j) {
        const double d = dist(i, j);
        if (d < best) {
          second = best;
          best = d;
          bj = j;
        } else if (d < second) {
          second = d;
        }
      }
      if (!(best < 0.8 * second)) continue;
      if (mutual) {
        int bi = 0;
        for (int k = 1; k < a.rows; ++k)
          if (dist(k, bj) < dist(bi, bj)) bi = k;
        if (bi != i) continue;
      }
      expected.push_back({i, bj, float(best)});
    }
    const std::vector<Match> got = BruteForceMatcher(with_ratio(0.8f, mutual)).match(a, b);
    ASSERT_EQ(got.size(), expected.size());
    EXPECT_GT(expected.size(), 15u);
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].query, expected[k].query);
      EXPECT_EQ(got[k].train, expected[k].train);
      EXPECT_NEAR(got[k].distance, expected[k].distance, 1e-3);
    }
  }
}

TEST(BruteForceMatcher, BadArgumentsThrow) {
  const Descriptors bin = binary(32, {{}});
  const Descriptors bin64 = binary(64, {{}});
  const Descriptors flt = floats(4, {{0, 0, 0, 0}});
  EXPECT_THROW(BruteForceMatcher().match(bin, flt), InvalidArgument);
  EXPECT_THROW(BruteForceMatcher().match(flt, bin), InvalidArgument);
  EXPECT_THROW(BruteForceMatcher().match(bin, bin64), InvalidArgument);
  Descriptors short_storage = bin;
  short_storage.rows = 2;
  EXPECT_THROW(BruteForceMatcher().match(short_storage, bin), InvalidArgument);
  EXPECT_THROW(BruteForceMatcher(with_ratio(0.0f)).match(bin, bin), InvalidArgument);
  EXPECT_THROW(BruteForceMatcher(with_ratio(std::nanf(""))).match(bin, bin), InvalidArgument);
  MatcherSettings s;
  s.max_distance = -1.0f;
  EXPECT_THROW(BruteForceMatcher(s).match(bin, bin), InvalidArgument);
}

}  // namespace
}  // namespace ifs
