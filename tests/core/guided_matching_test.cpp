// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/registration/guided_matching.hpp>
#include <ifs/registration/ransac.hpp>

namespace {

using namespace ifs;

Pose motion(double angle_deg, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  return make_pose(t, Eigen::Quaterniond(Eigen::AngleAxisd(angle_deg * 3.14159265358979 / 180.0, axis.normalized())));
}

// Origin features on a wall 2-3 m away whose descriptors come in groups of near-identical
// rows (a repeated texture: 8 copies of each of 25 patterns, one bit apart), and the
// candidate's: the same points seen from T_origin_candidate, descriptors with `flips` more bits
// flipped (blur), in reversed order. Exactly known: candidate row n-1-i is origin row i.
struct Pair {
  FrameFeatures origin, candidate;
};
Pair repeated_texture(const Pose& T_origin_candidate, int flips, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 200, bytes = 32;
  std::vector<std::vector<std::uint8_t>> patterns(25, std::vector<std::uint8_t>(bytes));
  for (auto& p : patterns)
    for (auto& b : p) b = std::uint8_t(rng());
  auto flip = [&](std::vector<std::uint8_t>& d, int k) {
    for (int i = 0; i < k; ++i) d[rng() % bytes] ^= std::uint8_t(1u << (rng() % 8));
  };
  Pair out;
  out.origin.descriptors.cols = out.candidate.descriptors.cols = bytes;
  std::vector<std::vector<std::uint8_t>> cand_rows(n);
  std::vector<Eigen::Vector3d> cand_pts(n);
  for (int i = 0; i < n; ++i) {
    // One draw after the other (z, y, x: the order GCC evaluated the constructor's arguments
    // in, which C++ leaves unspecified; clang's left-to-right gave other points).
    const double z = 2.5 + 0.5 * u(rng), y = 1.0 * u(rng), x = 1.5 * u(rng);
    const Eigen::Vector3d p(x, y, z);
    std::vector<std::uint8_t> d = patterns[std::size_t(i % 25)];
    flip(d, 1);
    out.origin.points.push_back(p);
    out.origin.keypoints.emplace_back(0.0f, 0.0f);
    out.origin.descriptors.bytes.insert(out.origin.descriptors.bytes.end(), d.begin(), d.end());
    flip(d, flips);
    cand_rows[std::size_t(n - 1 - i)] = d;
    cand_pts[std::size_t(n - 1 - i)] = T_origin_candidate.inverse() * p;
  }
  for (int j = 0; j < n; ++j) {
    out.candidate.points.push_back(cand_pts[std::size_t(j)]);
    out.candidate.keypoints.emplace_back(0.0f, 0.0f);
    out.candidate.descriptors.bytes.insert(out.candidate.descriptors.bytes.end(), cand_rows[std::size_t(j)].begin(),
                                           cand_rows[std::size_t(j)].end());
  }
  out.origin.descriptors.rows = out.candidate.descriptors.rows = n;
  return out;
}

int correct_pairs(const Correspondences& c, const Pose& T) {
  int ok = 0;
  for (std::size_t i = 0; i < c.size(); ++i) ok += (T * c.candidate[i] - c.origin[i]).norm() < 1e-9 ? 1 : 0;
  return ok;
}

TEST(GuidedMatching, FindsTheMatchesTheRatioTestRejectsOnRepeatedTexture) {
  const Pose T = motion(4.0, {0.2, 1.0, 0.1}, {0.25, -0.05, 0.10});
  const Pair p = repeated_texture(T, 12, 7);
  // Unguided: every row has 7 near-copies as close as its own twin: the ratio test passes few.
  const Correspondences plain = lift_matches(p.origin, p.candidate, BruteForceMatcher().match(p.origin, p.candidate));
  EXPECT_LT(correct_pairs(plain, T), 60);
  // Guided by a prediction 5 cm and 1 degree off: the copies are far apart, the right one wins.
  const Pose predicted = T * motion(1.0, {1.0, 0.0, 0.0}, {0.05, 0.0, 0.0});
  const Correspondences g = guided_correspondences(p.origin, p.candidate, predicted, GuidedSettings{});
  EXPECT_GE(correct_pairs(g, T), 180);
  EXPECT_EQ(correct_pairs(g, T), int(g.size()));  // no wrong pair
  const RigidResult r = RansacSvdEstimator().estimate(g);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_LT((r.T_origin_candidate.translation() - T.translation()).norm(), 1e-6);
}

TEST(GuidedMatching, APredictionFarOutsideTheRadiusFindsNothingRight) {
  const Pose T = motion(4.0, {0.2, 1.0, 0.1}, {0.25, -0.05, 0.10});
  const Pair p = repeated_texture(T, 12, 8);
  const Pose wrong = T * motion(0.0, {1.0, 0.0, 0.0}, {1.5, 0.0, 0.0});  // 1.5 m off
  const Correspondences g = guided_correspondences(p.origin, p.candidate, wrong, GuidedSettings{});
  EXPECT_LT(correct_pairs(g, T), 10);
}

TEST(GuidedMatching, RejectsDescriptorsTooFarApartAndMismatchedKinds) {
  const Pose T = motion(2.0, {0.0, 1.0, 0.0}, {0.1, 0.0, 0.0});
  const Pair p = repeated_texture(T, 110, 9);  // 110 more bits flipped: unrelated descriptors
  GuidedSettings s;
  s.max_hamming = 60.0f;
  EXPECT_LT(guided_correspondences(p.origin, p.candidate, T, s).size(), 5u);
  FrameFeatures f = p.candidate;
  f.descriptors.kind = Descriptors::Kind::kFloat;
  EXPECT_THROW(guided_correspondences(p.origin, f, T, s), InvalidArgument);
}

TEST(ScaleMotion, ScalesAngleAndTranslation) {
  const Pose T = motion(12.0, {0.0, 0.0, 1.0}, {0.3, 0.0, -0.6});
  const Pose h = scale_motion(T, 0.25);
  EXPECT_NEAR(rotation_angle_rad(h.linear()) * 180.0 / 3.14159265358979, 3.0, 1e-9);
  EXPECT_NEAR(h.translation().x(), 0.075, 1e-12);
  EXPECT_TRUE(scale_motion(T, 1.0).isApprox(T, 1e-12));
  EXPECT_TRUE(scale_motion(T, 0.0).isApprox(Pose::Identity(), 1e-12));
}

}  // namespace
