// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// A synthetic version of the IFS paper's canine hallway benchmark, with exact ground truth:
// a straight, plain interior hallway, a Kinect v1 on a dog's harness looking up and back, a
// gait model that rolls the sensor with the stride, motion blur rendered by averaging
// sub-frame renders over the exposure, and Kinect-like depth (range limits, noise growing
// with z^2, disparity quantisation). Eigen and the standard library only (ifs::sim);
// deterministic for a given seed (own hash-based noise, no <random> distributions).
//
// This header gives the whole model: the hallway and the sensor (hallway_spec.hpp), the gait
// (gait_model.hpp), the renderer (hallway_renderer.hpp, compiled into ifs::sim), and here the
// trials of the paper's Table 1 and make_trial.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <ifs/core/error.hpp>
#include <ifs/sim/gait_model.hpp>
#include <ifs/sim/hallway_renderer.hpp>
#include <ifs/sim/hallway_spec.hpp>
#include <ifs/sim/hash_noise.hpp>

namespace ifs::hallway {

/// The trials of the paper's Table 1 (44 m each): name -> speed [m/s].
inline std::optional<double> trial_speed(const std::string& name) {
  static const std::pair<const char*, double> kTrials[] = {{"slow1", 1.00},   {"slow2", 1.08}, {"medium1", 1.60},
                                                           {"medium2", 1.65}, {"fast1", 2.35}, {"fast2", 2.37},
                                                           {"cart", 0.65}};
  for (const auto& t : kTrials)
    if (name == t.first) return t.second;
  return std::nullopt;
}

/// The named hallway variants (`ifs synth hallway --variant`), so that the odometry's defaults
/// are not tuned on one world only. Each sets fields of the spec and the sensor on top of
/// whatever they hold (start from the defaults); options given after override them.
///   default  today's hallway (nothing changes)
///   plain    very low wall contrast (0.2), few scuffs (0.03), no notice boards, doors every 12 m,
///            a 14 m bare stretch, cooler off-white paint, seeded layout
///   dim      brightness 0.6, vignetting 0.35, color noise 3 levels, seeded layout
///   sparse   notice boards every 18 m, doors every 15 m, scuffs 0.06, seeded layout
///   noisy    depth noise x2 (a, b), color noise 4 levels, seeded layout
inline const char* variant_names() { return "default|plain|dim|sparse|noisy"; }

/// Applies variant `name` (see above); throws InvalidArgument naming it for an unknown one.
inline void apply_variant(const std::string& name, HallwaySpec& hall, KinectModel& sensor) {
  if (name == "default") return;
  if (name == "plain") {
    hall.wall_contrast = 0.2;
    hall.scuff_density = 0.03;
    hall.poster_spacing_m = 0.0;
    hall.door_spacing_m = 12.0;
    hall.featureless_length_m = 14.0;
    hall.wall_gray = 0.78, hall.wall_tint_r = 1.0, hall.wall_tint_b = 0.97;
  } else if (name == "dim") {
    sensor.brightness = 0.6;
    sensor.vignetting = 0.35;
    sensor.color_noise = 3.0;
  } else if (name == "sparse") {
    hall.poster_spacing_m = 18.0;
    hall.door_spacing_m = 15.0;
    hall.scuff_density = 0.06;
  } else if (name == "noisy") {
    sensor.noise.base_m *= 2.0;
    sensor.noise.m_per_m2 *= 2.0;
    sensor.color_noise = 4.0;
  } else {
    throw InvalidArgument("hallway: unknown variant '" + name + "' (" + variant_names() + ")");
  }
  hall.seeded_layout = true;
}

/// A whole trial: the hallway, the sensor, the gait and the frame times. Frame i is at
/// t_i = i / fps (mid-exposure); frame_count = lround(length / speed * fps).
struct HallwayTrial {
  std::string name;  ///< trial name, or "custom" for --speed
  HallwaySpec hall;
  KinectModel sensor;
  GaitModel gait;
  std::uint64_t seed = 1;

  std::size_t frame_count() const {
    return std::size_t(std::max(1L, std::lround(hall.length_m / gait.speed_mps * sensor.fps)));
  }
  double frame_time(std::size_t i) const { return double(i) / sensor.fps; }
  /// Tape marks on the floor every `spacing_m` along the walk, at x = 0, spacing, 2 spacing, ...
  /// (the first at the start): for each, the first frame at which the camera is at or past it
  /// (the camera's x is speed * t: the mount adds no offset along the hallway). Marks the walk
  /// passes after its last frame are left out. Throws InvalidArgument for spacing <= 0.
  std::vector<std::size_t> mark_frames(double spacing_m) const {
    if (!(spacing_m > 0.0) || !std::isfinite(spacing_m)) throw InvalidArgument("hallway: mark spacing must be > 0");
    std::vector<std::size_t> frames;
    for (std::size_t k = 0;; ++k) {
      const double t = double(k) * spacing_m / gait.speed_mps;  // when the camera reaches the mark
      const double i = std::ceil(t * sensor.fps - 1e-9);
      if (i >= double(frame_count())) return frames;
      frames.push_back(std::size_t(i));
    }
  }
};

/// The trial of Table 1 by name (slow1 ... fast2, cart), or a custom speed when `speed` is set.
inline HallwayTrial make_trial(const std::string& name, std::optional<double> speed, const HallwaySpec& hall,
                               const KinectModel& sensor, std::uint64_t seed) {
  HallwayTrial t;
  t.hall = hall;
  t.sensor = sensor;
  t.seed = seed;
  double v = 0.0;
  if (speed) {
    v = *speed;
    t.name = name.empty() ? "custom" : name;
  } else {
    const auto s = trial_speed(name);
    if (!s) throw InvalidArgument("hallway: unknown trial '" + name + "' (slow1|slow2|medium1|medium2|fast1|fast2|cart)");
    v = *s;
    t.name = name;
  }
  t.gait = GaitModel::for_speed(v, t.name == "cart", seed, hall);
  return t;
}

}  // namespace ifs::hallway
