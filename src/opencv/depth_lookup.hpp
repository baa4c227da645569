// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Internal to ifs::opencv (not installed): the one rule by which an image-space feature (a
// descriptor keypoint, a KLT corner) gets its depth. FeatureExtractor and KLT both use it.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Core>

#include <ifs/core/frame.hpp>

namespace ifs::detail {

/// The depth rules of FeatureSettings / KltSettings.
struct DepthRules {
  float min_depth_m = 0.1f;
  float max_depth_m = 8.0f;
  float max_depth_step = 0.05f;  ///< 0: nearest depth pixel, no edge check
};

/// The 3D point (depth camera frame) seen at pixel (x, y) of a color image of color_w x color_h,
/// or nullopt. The depth-image pixel is found along the ray when color is not registered to
/// depth, else it is the same pixel (pixel centres map onto pixel centres across sizes); the
/// nearest depth pixel must lie inside the image and have a depth in [min, max]. With
/// max_depth_step > 0, corners on depth edges (where the nearest depth pixel may lie on either
/// side) are dropped: a 3x3 neighbourhood with a hole, or spanning more than
/// max_depth_step * z, rejects; otherwise the neighbourhood's median is the depth.
inline std::optional<Eigen::Vector3d> lift_color_pixel(const Frame& f, double x, double y, int color_w, int color_h,
                                                       const DepthRules& r) {
  const DepthView& depth = f.depth;
  if (depth.empty()) return std::nullopt;
  const int dw = depth.width(), dh = depth.height();
  double ud, vd;
  if (!f.color_registered()) {
    const Eigen::Vector2d d = f.color_to_depth_pixel(x, y);
    ud = d.x();
    vd = d.y();
  } else if (dw == color_w && dh == color_h) {
    ud = x;
    vd = y;
  } else {
    ud = (x + 0.5) * (double(dw) / color_w) - 0.5;
    vd = (y + 0.5) * (double(dh) / color_h) - 0.5;
  }
  // Rounds into [0, dw - 1] x [0, dh - 1]; also rejects NaN before it reaches lround.
  if (!(ud > -0.5 && vd > -0.5 && ud < dw - 0.5 && vd < dh - 0.5)) return std::nullopt;
  const int u = int(std::lround(ud)), v = int(std::lround(vd));
  if (u < 0 || v < 0 || u >= dw || v >= dh) return std::nullopt;
  float z = depth.at_m(u, v);
  if (!(z >= r.min_depth_m && z <= r.max_depth_m)) return std::nullopt;
  if (r.max_depth_step > 0.0f) {
    if (u < 1 || v < 1 || u + 1 >= dw || v + 1 >= dh) return std::nullopt;
    float nb[9];
    int n = 0;
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du) nb[n++] = depth.at_m(u + du, v + dv);
    std::sort(nb, nb + 9);
    if (!(nb[0] > 0.0f) || nb[8] - nb[0] > r.max_depth_step * z) return std::nullopt;
    z = nb[4];
    if (!(z >= r.min_depth_m && z <= r.max_depth_m)) return std::nullopt;
  }
  return f.intrinsics.back_project(ud, vd, z);
}

}  // namespace ifs::detail
