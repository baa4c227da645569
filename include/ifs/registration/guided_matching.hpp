// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Guided matching: descriptor matches searched only near where a motion prediction puts each
// origin feature in the candidate, for frames whose unguided matches give too few inliers
// (motion blur shifts descriptors until the ratio test over the whole image rejects them).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <ifs/core/error.hpp>
#include <ifs/core/features.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/registration/rigid.hpp>

namespace ifs {

/// When and how the pipeline matches guided by a motion prediction (PipelineSettings::guided).
struct GuidedSettings {
  bool enabled = true;
  /// An unguided registration with fewer inliers than this (or an invalid one) is retried with
  /// guided matches; the result with more inliers is kept.
  int trigger_inliers = 30;
  /// The search radius around each origin feature's predicted position in the candidate
  /// camera: radius_m + radius_per_m * its predicted depth (a rotation error moves far points
  /// further).
  double radius_m = 0.10;
  double radius_per_m = 0.10;
  /// Lowe's ratio among the candidate features inside the radius (>= 1: off).
  float ratio = 0.9f;
  /// Binary descriptors: matches farther than this many bits are dropped (ORB: 256 bits).
  float max_hamming = 80.0f;
};

namespace detail {

inline float hamming_distance(const std::uint8_t* a, const std::uint8_t* b, int bytes) noexcept {
  int d = 0;
  int i = 0;
  for (; i + 8 <= bytes; i += 8) {
    std::uint64_t x = 0, y = 0;
    std::memcpy(&x, a + i, 8);
    std::memcpy(&y, b + i, 8);
    d += __builtin_popcountll(x ^ y);
  }
  for (; i < bytes; ++i) d += __builtin_popcount(unsigned(a[i] ^ b[i]));
  return float(d);
}

inline float l2_distance(const float* a, const float* b, int n) noexcept {
  float s = 0.0f;
  for (int i = 0; i < n; ++i) {
    const float d = a[i] - b[i];
    s += d * d;
  }
  return std::sqrt(s);
}

}  // namespace detail

/// Guided descriptor matches of `origin` to `candidate` under the predicted motion
/// T_origin_candidate, lifted to 3D (origin point, candidate point). Each origin feature is
/// moved into the candidate camera (T^-1 p); the candidate features within the radius compete
/// by descriptor distance (ratio test among them); each candidate feature is kept for the
/// origin feature nearest to it in descriptor space (mutual). Cost: origin x candidate point
/// distances plus the descriptor distances inside the radii. Deterministic. Throws
/// InvalidArgument when the descriptor kinds or widths differ.
inline Correspondences guided_correspondences(const FrameFeatures& origin, const FrameFeatures& candidate,
                                              const Pose& predicted_T_origin_candidate, const GuidedSettings& s) {
  const Descriptors& a = origin.descriptors;
  const Descriptors& b = candidate.descriptors;
  Correspondences out;
  if (a.rows == 0 || b.rows == 0) return out;
  if (a.kind != b.kind || a.cols != b.cols)
    throw InvalidArgument("guided matching: the two frames' descriptors differ in kind or width");
  if (int(origin.points.size()) != a.rows || int(candidate.points.size()) != b.rows)
    throw InvalidArgument("guided matching: points and descriptor rows differ in count");
  const bool binary = a.kind == Descriptors::Kind::kBinary;
  const Pose T_candidate_origin = predicted_T_origin_candidate.inverse();
  constexpr float kInf = std::numeric_limits<float>::infinity();

  std::vector<int> best_of(std::size_t(a.rows), -1);
  std::vector<float> best_d(std::size_t(a.rows), kInf);
  std::vector<int> owner(std::size_t(b.rows), -1);  // candidate row -> origin row nearest to it
  std::vector<float> owner_d(std::size_t(b.rows), kInf);
  for (int i = 0; i < a.rows; ++i) {
    const Eigen::Vector3d q = T_candidate_origin * origin.points[std::size_t(i)];
    if (!(q.z() > 0.0)) continue;
    const double r = s.radius_m + s.radius_per_m * q.z();
    const double r2 = r * r;
    float d1 = kInf, d2 = kInf;
    int j1 = -1;
    for (int j = 0; j < b.rows; ++j) {
      if ((candidate.points[std::size_t(j)] - q).squaredNorm() > r2) continue;
      const float d = binary ? detail::hamming_distance(a.binary_row(i), b.binary_row(j), a.cols)
                             : detail::l2_distance(a.float_row(i), b.float_row(j), a.cols);
      if (d < d1) {
        d2 = d1;
        d1 = d;
        j1 = j;
      } else if (d < d2) {
        d2 = d;
      }
    }
    if (j1 < 0 || (binary && d1 > s.max_hamming)) continue;
    if (s.ratio < 1.0f && d2 < kInf && !(d1 < s.ratio * d2)) continue;
    best_of[std::size_t(i)] = j1;
    best_d[std::size_t(i)] = d1;
    if (d1 < owner_d[std::size_t(j1)]) owner_d[std::size_t(j1)] = d1, owner[std::size_t(j1)] = i;
  }
  for (int i = 0; i < a.rows; ++i) {
    const int j = best_of[std::size_t(i)];
    if (j < 0 || owner[std::size_t(j)] != i) continue;
    out.origin.push_back(origin.points[std::size_t(i)]);
    out.candidate.push_back(candidate.points[std::size_t(j)]);
  }
  return out;
}

}  // namespace ifs
