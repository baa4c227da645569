// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Features of one frame as the pipeline keeps them: keypoints with valid depth, their
// descriptors and their back-projected 3D points. Library-neutral (no OpenCV types).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace ifs {

/// A row-major descriptor matrix: one row per keypoint. Binary descriptors (ORB, BRISK,
/// AKAZE) are rows of bytes compared by Hamming distance; float descriptors (SIFT, SURF)
/// rows of float compared by L2 distance.
struct Descriptors {
  enum class Kind { kBinary, kFloat };
  Kind kind = Kind::kBinary;
  int rows = 0;
  int cols = 0;                ///< bytes per row (binary) or floats per row (float)
  std::vector<std::uint8_t> bytes;   ///< rows * cols when binary
  std::vector<float> floats;         ///< rows * cols when float

  bool empty() const noexcept { return rows == 0; }
  const std::uint8_t* binary_row(int i) const noexcept { return bytes.data() + std::size_t(i) * cols; }
  const float* float_row(int i) const noexcept { return floats.data() + std::size_t(i) * cols; }
};

/// Everything the pipeline keeps of a frame while its window passes.
/// Invariant: keypoints, points and descriptor rows have the same count; every point has
/// valid depth (keypoints without depth are dropped at extraction).
struct FrameFeatures {
  std::size_t frame_index = 0;
  double timestamp_s = 0.0;
  std::vector<Eigen::Vector2f> keypoints;  ///< pixel coordinates in the color image
  std::vector<Eigen::Vector3d> points;     ///< back-projected, camera frame [m]
  Descriptors descriptors;
  double sharpness = 0.0;                  ///< image sharpness (higher: sharper); 0 when not computed
  std::size_t detected = 0;                ///< keypoints detected before the depth check
  std::size_t size() const noexcept { return points.size(); }
};

/// Bytes `f` holds in its keypoints, points and descriptors (their capacities).
inline std::size_t feature_bytes(const FrameFeatures& f) noexcept {
  return f.keypoints.capacity() * sizeof(Eigen::Vector2f) + f.points.capacity() * sizeof(Eigen::Vector3d) +
         f.descriptors.bytes.capacity() + f.descriptors.floats.capacity() * sizeof(float);
}

/// A descriptor match: row `query` of the origin's descriptors to row `train` of the candidate's.
struct Match {
  int query = 0;
  int train = 0;
  float distance = 0.0f;
};

}  // namespace ifs
