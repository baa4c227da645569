// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// StampedPose and Trajectory: camera poses ordered by time, and path lengths.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <ifs/core/pose.hpp>

namespace ifs {

/// A camera pose at a time.
struct StampedPose {
  double timestamp_s = 0.0;
  Pose T_world_camera = Pose::Identity();
};

namespace detail {
inline Eigen::Vector3d position_of(const Pose& p) { return p.translation(); }
inline Eigen::Vector3d position_of(const StampedPose& p) { return p.T_world_camera.translation(); }
}  // namespace detail

/// Length of the path through the positions of the poses in [first, last) [m] (elements Pose or
/// StampedPose): the sum of the distances between consecutive positions. The one path-length
/// implementation (Trajectory::path_length_m, eval/coverage.hpp and the RPE's metre deltas).
template <class It>
double path_length_m(It first, It last) {
  double len = 0.0;
  if (first == last) return len;
  for (It prev = first++; first != last; prev = first++)
    len += (detail::position_of(*first) - detail::position_of(*prev)).norm();
  return len;
}

/// Camera poses ordered by time.
class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<StampedPose> poses) : poses_(std::move(poses)) {}

  void push_back(double timestamp_s, const Pose& T_world_camera) { poses_.push_back({timestamp_s, T_world_camera}); }
  void push_back(const StampedPose& p) { poses_.push_back(p); }

  std::size_t size() const noexcept { return poses_.size(); }
  bool empty() const noexcept { return poses_.empty(); }
  const StampedPose& operator[](std::size_t i) const noexcept { return poses_[i]; }
  StampedPose& operator[](std::size_t i) noexcept { return poses_[i]; }
  const StampedPose& front() const { return poses_.front(); }
  const StampedPose& back() const { return poses_.back(); }
  auto begin() const noexcept { return poses_.begin(); }
  auto end() const noexcept { return poses_.end(); }
  auto begin() noexcept { return poses_.begin(); }
  auto end() noexcept { return poses_.end(); }
  const std::vector<StampedPose>& poses() const noexcept { return poses_; }

  /// Length of the path through the positions [m].
  double path_length_m() const { return ifs::path_length_m(poses_.begin(), poses_.end()); }

  /// Index of the pose whose timestamp is nearest to t, if within max_diff_s.
  /// Precondition: timestamps non-decreasing.
  std::ptrdiff_t nearest(double t, double max_diff_s) const {
    auto it = std::lower_bound(poses_.begin(), poses_.end(), t,
                               [](const StampedPose& p, double x) { return p.timestamp_s < x; });
    std::ptrdiff_t best = -1;
    double best_d = max_diff_s;
    for (auto c : {it, it == poses_.begin() ? it : it - 1}) {
      if (c == poses_.end()) continue;
      const double d = std::abs(c->timestamp_s - t);
      if (d <= best_d) {
        best_d = d;
        best = c - poses_.begin();
      }
    }
    return best;
  }

 private:
  std::vector<StampedPose> poses_;
};

}  // namespace ifs
