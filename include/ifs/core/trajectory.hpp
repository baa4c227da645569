// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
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
  double path_length_m() const {
    double len = 0.0;
    for (std::size_t i = 1; i < poses_.size(); ++i)
      len += (poses_[i].T_world_camera.translation() - poses_[i - 1].T_world_camera.translation()).norm();
    return len;
  }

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
