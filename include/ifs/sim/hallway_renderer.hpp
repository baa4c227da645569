// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The hallway's ray caster (HallwayRenderer): blurred color and Kinect-like depth; implemented in src/sim.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <ifs/core/camera.hpp>
#include <ifs/core/image.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/sim/gait_model.hpp>
#include <ifs/sim/hallway_spec.hpp>

namespace ifs::hallway {

// ---- rendering -----------------------------------------------------------------------------

/// One rendered frame: RGB color (8-bit, 3 channels), raw depth (depth_scale units per metre,
/// 0 = no depth) and the ground-truth pose at mid-exposure.
struct HallwayFrame {
  std::size_t index = 0;
  double timestamp_s = 0.0;
  Image<std::uint8_t> color;
  Image<std::uint16_t> depth;
  Pose T_world_camera = Pose::Identity();
};

/// Ray caster for the hallway's axis-aligned planes with procedural textures. Thread-safe:
/// the render functions are const and may run concurrently on different frames.
class HallwayRenderer {
 public:
  HallwayRenderer(const HallwaySpec& hall, const KinectModel& sensor, std::uint64_t seed);

  const HallwaySpec& hall() const noexcept { return hall_; }
  const KinectModel& sensor() const noexcept { return sensor_; }
  const PinholeIntrinsics& intrinsics() const noexcept { return k_; }

  /// Exact (noise-free, unlimited-range) depth along the optical axis of pixel (u, v) from
  /// pose T_world_camera [m]: the analytic distance to the plane the ray meets.
  double exact_depth(const Pose& T_world_camera, double u, double v) const;

  /// Color of one sharp render (no blur, no noise; the textures baked at texel_m) accumulated into `acc` (3 floats a
  /// pixel, RGB, 0..1), and, when `depth_m` is non-null, the exact z-depth of each pixel.
  void accumulate(const Pose& T_world_camera, float weight, std::vector<float>& acc,
                  std::vector<float>* depth_m) const;

  /// Renders the frame at time t with the camera motion `gait`: color averaged over K
  /// sub-frame poses spread across the exposure centred on t, depth from the pose at t (with
  /// the sensor's noise, quantisation and range limits). `noise_key` seeds the per-frame noise.
  HallwayFrame render(const GaitModel& gait, double t, std::uint64_t noise_key) const;

  /// The depth the sensor reports for a true depth z [m]: noise, quantisation and the range
  /// limits applied; 0 for no depth.
  double sensor_z(double z, std::uint64_t h) const;

  /// Exact z-depth of every pixel from a pose (no blur, no noise, no range limits).
  void depth_only(const Pose& T_world_camera, std::vector<float>& depth_m) const;

  /// Faces of the hallway box.
  enum Face { kEndStart = 0, kEndFar = 1, kRightWall = 2, kLeftWall = 3, kFloor = 4, kCeiling = 5 };

  /// Ray parameter to the box's inside (the ray d is in camera-z units, so t is z-depth) and
  /// the face it meets. The origin must be inside the box.
  double intersect(double ox, double oy, double oz, double dx, double dy, double dz, int& face) const;

  /// RGB albedo times illumination at a point on a face (0..1), the procedural texture itself
  /// (the renderer samples it baked into per-face textures, bilinearly).
  void shade(int face, double x, double y, double z, float rgb[3]) const;

 private:

  /// Side walls: pale paint with faint noise and scuffs, a skirting board, doors with frames,
  /// handles and room plates, notice boards with papers; only paint (and scuffs) in the plain
  /// stretch.
  void wall(bool left, double x, double z, bool plain, float& r, float& g, float& b) const;

  /// Ceiling: acoustic tiles on a grid with lights; the plain stretch has only the tiles.
  void ceiling(double x, double y, bool plain, float& r, float& g, float& b) const;

  /// A face's texture: texel (i, j) holds the shade at (s0 + (i + 0.5) res, t0 + (j + 0.5) res)
  /// of the face's (s, t) coordinates, RGBA8 packed.
  struct Texture {
    int w = 0, h = 0;
    double s0 = 0.0, t0 = 0.0, inv_res = 1.0;
    std::vector<std::uint32_t> px;
  };
  static constexpr double kTexel = 0.005;       // walls, ceiling, end walls [m]
  static constexpr double kFloorTexel = 0.02;   // the floor is seldom seen

  /// The face's texture coordinates of a point: walls (x, z), ceiling / floor (x, y), end walls (y, z).
  static void face_st(int face, double x, double y, double z, double& s, double& t);
  /// Bakes shade() of every face into its texture (kTexel a texel; the floor kFloorTexel).
  void bake();
  /// Bilinear lookup of the baked shade at a point on a face (0..1 RGB).
  void lookup(int face, double x, double y, double z, float rgb[3]) const;

  std::uint16_t to_raw(double z) const;

  HallwaySpec hall_;
  KinectModel sensor_;
  std::uint64_t seed_;
  PinholeIntrinsics k_;
  std::vector<double> rays_x_, rays_y_;
  std::vector<float> fine_, coarse_;
  double x0_ = 0.0, x1_ = 0.0, fl0_ = 0.0, fl1_ = 0.0;
  Texture tex_[6];
};

}  // namespace ifs::hallway
