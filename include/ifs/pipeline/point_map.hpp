// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// A colored point cloud fused from keyframes, voxel-downsampled, written as PLY.
#pragma once

#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include <ifs/core/error.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/core/pose.hpp>

namespace ifs {

/// Voxel-grid point map: each voxel keeps the mean position and color of the points that fell
/// into it. Memory grows with the mapped volume, not with the number of frames.
class VoxelMap {
 public:
  explicit VoxelMap(double voxel_size_m = 0.02) : voxel_m_(voxel_size_m) {
    if (!(voxel_m_ > 0.0)) throw InvalidArgument("voxel size must be positive");
  }

  /// Adds the frame's valid depth pixels (every `pixel_step`-th in u and v) seen from pose
  /// T_world_camera, colored by the color image (assumed registered to depth).
  void add(const Frame& f, const Pose& T_world_camera, int pixel_step = 2, float max_depth_m = 4.0f) {
    if (f.depth.empty()) return;
    const int w = f.depth.width(), h = f.depth.height();
    const bool has_color = !f.color.empty() && (!f.color_registered() || (f.color.width == w && f.color.height == h));
    const bool bgr = f.color_order == ColorOrder::kBGR;
    for (int v = 0; v < h; v += pixel_step)
      for (int u = 0; u < w; u += pixel_step) {
        const float d = f.depth.at_m(u, v);
        if (d <= 0.0f || d > max_depth_m) continue;
        const Eigen::Vector3d p = T_world_camera * f.intrinsics.back_project(u, v, d);
        Cell& c = cells_[key(p)];
        c.sum += p;
        const Eigen::Vector2d cp = f.depth_to_color_pixel(u, v);
        const int cu = int(std::lround(cp.x())), cv = int(std::lround(cp.y()));
        if (has_color && cu >= 0 && cv >= 0 && cu < f.color.width && cv < f.color.height) {
          const std::uint8_t* px = &f.color(cu, cv);
          c.rgb += Eigen::Vector3d(px[bgr ? 2 : 0], px[1], px[bgr ? 0 : 2]);
        } else {
          c.rgb += Eigen::Vector3d(128, 128, 128);
        }
        ++c.n;
      }
  }

  std::size_t size() const noexcept { return cells_.size(); }

  /// Writes a binary little-endian PLY (x y z float, red green blue uchar).
  void write_ply(const std::string& path) const {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw OutputError(path, "cannot open for writing");
    out << "ply\nformat binary_little_endian 1.0\ncomment written by ifs\nelement vertex " << cells_.size()
        << "\nproperty float x\nproperty float y\nproperty float z\n"
           "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
    for (const auto& [k, c] : cells_) {
      const Eigen::Vector3f p = (c.sum / double(c.n)).cast<float>();
      const Eigen::Vector3d rgb = c.rgb / double(c.n);
      float xyz[3] = {p.x(), p.y(), p.z()};
      std::uint8_t col[3] = {std::uint8_t(std::lround(rgb.x())), std::uint8_t(std::lround(rgb.y())),
                             std::uint8_t(std::lround(rgb.z()))};
      out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);  // x86/ARM little-endian hosts
      out.write(reinterpret_cast<const char*>(col), sizeof col);
    }
    out.flush();
    if (!out) throw OutputError(path, "write failed");
  }

 private:
  struct Cell {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d rgb = Eigen::Vector3d::Zero();
    std::uint32_t n = 0;
  };
  std::uint64_t key(const Eigen::Vector3d& p) const {
    auto q = [&](double x) { return std::uint64_t(std::int64_t(std::floor(x / voxel_m_)) & 0x1fffff); };
    return q(p.x()) | (q(p.y()) << 21) | (q(p.z()) << 42);
  }
  double voxel_m_;
  std::unordered_map<std::uint64_t, Cell> cells_;
};

}  // namespace ifs
