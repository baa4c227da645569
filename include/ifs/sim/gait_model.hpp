// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The sensor's motion on the dog's harness (GaitModel): stride-locked roll, pitch, bounce, sway and yaw.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include <ifs/core/error.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/sim/hallway_spec.hpp>
#include <ifs/sim/hash_noise.hpp>

namespace ifs::hallway {

/// The sensor's motion. The dog walks straight down the hallway at `speed`; its body rolls
/// from side to side once per stride (the sensor rolls farthest from a front leg at that leg's
/// highest point), and pitch, bounce, sway and yaw are locked to the same phase so that all
/// rotation rates vanish together at the roll's inflection points (the sharp frames) and peak
/// midway (the most blurred ones, where the sensor is level):
///   stride frequency f = 1.6 + 0.5 v Hz       roll     A_r sin(w t + p),  A_r = 4 + 3 v deg
///   pitch  A_p cos(2 (w t + p)), A_p = 0.6 + 0.4 v deg   bounce A_b cos(2 (w t + p)), A_b = 0.01 v m
///   sway   A_s sin(w t + p),     A_s = 0.015 v m         yaw    A_y sin(w t + p),      A_y = 0.5 v deg
/// with w = 2 pi f. Fast trials (v >= 2 m/s) run close to the right wall (the sensor 0.25 m from
/// it, the dog's flank a hand from it), the body crabbing 15 deg towards it, so part of the view
/// is inside the minimum range; slower trials keep to the middle with a slow 8 cm meander. The cart has no gait.
/// The sensor sits on the harness at mount_height, looking back along -x and pitched up by
/// mount_pitch. Seeded: the gait phase p, the meander's phase and a +-5 % amplitude factor.
struct GaitModel {
  double speed_mps = 1.0;
  bool gait = true;  ///< false: the smooth cart
  double stride_hz = 0.0;
  double roll_amp_rad = 0.0;
  double pitch_amp_rad = 0.0;
  double bounce_amp_m = 0.0;
  double sway_amp_m = 0.0;
  double yaw_amp_rad = 0.0;
  double phase_rad = 0.0;
  double lateral_m = 0.0;        ///< mean y of the path
  double meander_amp_m = 0.08;   ///< slow lateral meander of the path
  double meander_period_m = 17.0;
  double meander_phase_rad = 0.0;
  double crab_rad = 0.0;         ///< constant body yaw (towards the near wall)
  double mount_height_m = 0.75;
  double mount_pitch_rad = deg2rad(25.0);

  /// The model above for a speed; `cart` turns the gait off.
  static GaitModel for_speed(double v, bool cart, std::uint64_t seed, const HallwaySpec& hall) {
    if (!(v > 0.0) || !std::isfinite(v)) throw InvalidArgument("hallway: speed must be positive");
    GaitModel g;
    g.speed_mps = v;
    g.gait = !cart;
    const double jitter = 0.95 + 0.1 * unit_from_hash(mix64(seed ^ 0xA5A5ull));
    g.phase_rad = 2.0 * kPi * unit_from_hash(mix64(seed ^ 0x1234ull));
    g.meander_phase_rad = 2.0 * kPi * unit_from_hash(mix64(seed ^ 0x5678ull));
    if (g.gait) {
      g.stride_hz = 1.6 + 0.5 * v;
      g.roll_amp_rad = deg2rad(4.0 + 3.0 * v) * jitter;
      g.pitch_amp_rad = deg2rad(0.6 + 0.4 * v) * jitter;
      g.bounce_amp_m = 0.01 * v * jitter;
      g.sway_amp_m = 0.015 * v * jitter;
      g.yaw_amp_rad = deg2rad(0.5 * v) * jitter;
    } else {
      g.meander_amp_m = 0.03;
    }
    if (g.gait && v >= 2.0) {  // close to the right wall (y = -width / 2), crabbing towards it
      g.lateral_m = -(hall.width_m / 2.0 - 0.25);
      g.meander_amp_m = 0.04;
      g.crab_rad = deg2rad(15.0);
    }
    return g;
  }

  double gait_angle(double t) const { return 2.0 * kPi * stride_hz * t + phase_rad; }
  /// Roll of the body [rad] and its rate [rad/s].
  double roll(double t) const { return gait ? roll_amp_rad * std::sin(gait_angle(t)) : 0.0; }
  double roll_rate(double t) const {
    return gait ? roll_amp_rad * 2.0 * kPi * stride_hz * std::cos(gait_angle(t)) : 0.0;
  }
  /// The k-th roll inflection point (roll at an extreme, all rates zero) at or after t = 0.
  double inflection_time(int k) const {
    if (!gait) return 0.0;
    const double w = 2.0 * kPi * stride_hz;
    double t0 = (kPi / 2.0 - phase_rad) / w;
    const double half = kPi / w;
    while (t0 < 0.0) t0 += half;
    while (t0 >= half) t0 -= half;
    return t0 + k * half;
  }
  /// Midway between inflection points k and k + 1: the sensor level, rotating fastest.
  double midway_time(int k) const { return inflection_time(k) + 0.25 / std::max(stride_hz, 1e-9); }

  /// T_world_body at time t (x forward, y left, z up).
  Pose body_pose(double t) const {
    const double x = speed_mps * t;
    const double a = gait_angle(t);
    const double s = gait ? std::sin(a) : 0.0, c2 = gait ? std::cos(2.0 * a) : 0.0;
    const double y = lateral_m + meander_amp_m * std::sin(2.0 * kPi * x / meander_period_m + meander_phase_rad) +
                     sway_amp_m * s;
    const double z = mount_height_m + bounce_amp_m * c2;
    const double roll_a = roll_amp_rad * s, pitch_a = pitch_amp_rad * c2, yaw_a = crab_rad + yaw_amp_rad * s;
    Pose T = Pose::Identity();
    T.linear() = (Eigen::AngleAxisd(yaw_a, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(pitch_a, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll_a, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(x, y, z);
    return T;
  }
  /// T_body_camera: looking back (-x) and up by mount_pitch; image right = the dog's left.
  Pose body_camera() const {
    const double c = std::cos(mount_pitch_rad), s = std::sin(mount_pitch_rad);
    Pose T = Pose::Identity();
    T.linear().col(0) = Eigen::Vector3d(0.0, 1.0, 0.0);
    T.linear().col(1) = Eigen::Vector3d(-s, 0.0, -c);
    T.linear().col(2) = Eigen::Vector3d(-c, 0.0, s);
    return T;
  }
  /// The camera pose T_world_camera at time t.
  Pose camera_pose(double t) const { return body_pose(t) * body_camera(); }
};

}  // namespace ifs::hallway
