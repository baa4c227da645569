// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// PinholeIntrinsics: the pinhole camera model with Brown-Conrady distortion.
#pragma once

#include <array>
#include <cmath>

#include <Eigen/Core>

namespace ifs {

/// Pinhole camera intrinsics with optional Brown-Conrady distortion (k1, k2, p1, p2, k3).
/// Pixel (u, v) has its origin at the centre of the top-left pixel; depth is along +z in metres.
struct PinholeIntrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  int width = 0;
  int height = 0;
  /// k1, k2, p1, p2, k3 (OpenCV order). All zero means no distortion; back_project and
  /// project below ignore distortion (apply undistortion to pixels before back-projecting).
  std::array<double, 5> distortion{};

  bool valid() const noexcept { return fx != 0.0 && fy != 0.0 && width > 0 && height > 0; }
  bool has_distortion() const noexcept {
    for (double d : distortion)
      if (d != 0.0) return true;
    return false;
  }

  /// The 3D point in the camera frame seen at pixel (u, v) with depth `depth_m` [m].
  Eigen::Vector3d back_project(double u, double v, double depth_m) const noexcept {
    return {(u - cx) * depth_m / fx, (v - cy) * depth_m / fy, depth_m};
  }

  /// Pixel coordinates of a camera-frame point. Precondition: p.z() > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p) const noexcept {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
  }

  bool contains(double u, double v) const noexcept {
    return u >= 0.0 && v >= 0.0 && u <= width - 1.0 && v <= height - 1.0;
  }

  /// Intrinsics of a Kinect v1 class depth camera from its field of view (57 x 43 deg default).
  static PinholeIntrinsics from_fov(int width, int height, double hfov_rad, double vfov_rad);
};

inline PinholeIntrinsics PinholeIntrinsics::from_fov(int w, int h, double hfov_rad,
                                                     double vfov_rad) {
  PinholeIntrinsics k;
  k.width = w;
  k.height = h;
  k.fx = w / (2.0 * std::tan(hfov_rad / 2.0));
  k.fy = h / (2.0 * std::tan(vfov_rad / 2.0));
  k.cx = (w - 1) / 2.0;
  k.cy = (h - 1) / 2.0;
  return k;
}

}  // namespace ifs
