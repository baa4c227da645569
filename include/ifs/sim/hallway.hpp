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
