// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The synthetic hallway's geometry (HallwaySpec) and the Kinect v1 model (KinectModel).
//
// World frame (the hallway frame): x down the hallway (the dog walks from x = 0 to
// x = length), y to the dog's left, z up; floor z = 0, ceiling z = height, side walls
// y = +-width / 2, end walls x = -start_margin and x = length + end_margin.
// Camera frame: x right, y down, z along the optical axis (OpenCV / TUM).
#pragma once

#include <algorithm>

#include <ifs/core/camera.hpp>

namespace ifs::hallway {

constexpr double kPi = 3.14159265358979323846;
inline double deg2rad(double d) { return d * kPi / 180.0; }

// ---- the hallway ---------------------------------------------------------------------------

struct HallwaySpec {
  double length_m = 44.0;       ///< distance the dog walks (x = 0 .. length)
  double width_m = 2.0;
  double height_m = 2.5;
  double start_margin_m = 2.5;  ///< hallway behind the start (the sensor looks back at it)
  double end_margin_m = 1.5;
  /// The long plain stretch: walls without doors, posters or plates (paint and scuffs only),
  /// and no ceiling lights (the tile grid goes on). Negative start: 0.55 * length; length clipped to the hallway.
  double featureless_start_m = -1.0;
  double featureless_length_m = 7.0;
  double door_spacing_m = 6.0;   ///< doors on each wall (the right wall's offset by half)
  double poster_spacing_m = 6.0; ///< notice boards between the doors
  double light_spacing_m = 3.0;  ///< ceiling lights
  double tile_m = 0.6;           ///< ceiling tile grid

  double featureless_begin() const {
    const double s = featureless_start_m >= 0.0 ? featureless_start_m : 0.55 * length_m;
    return std::clamp(s, 0.0, length_m);
  }
  double featureless_end() const { return std::min(featureless_begin() + featureless_length_m, length_m); }
};

// ---- the sensor ----------------------------------------------------------------------------

struct KinectModel {
  int width = 640;
  int height = 480;
  double hfov_deg = 57.0;
  double vfov_deg = 43.0;
  double fps = 30.0;
  double min_depth_m = 0.5;  ///< no depth closer than this
  double max_depth_m = 4.5;  ///< nor further
  bool depth_noise = true;   ///< sigma(z) = a + b (z - c)^2, then disparity quantisation
  double noise_a_m = 0.0012;
  double noise_b = 0.0019;
  double noise_c_m = 0.4;
  /// Disparity-like quantisation: z is rounded to c / round(c / z), steps z^2 / c (1/8 px
  /// disparity, f 580 px, baseline 7.5 cm: c = 348 -> 2.9 mm at 1 m, 5.8 cm at 4.5 m). 0: off.
  double disparity_constant = 348.0;
  double depth_scale = 5000.0;  ///< raw units per metre of the written depth (TUM)
  double exposure_s = 0.030;    ///< color exposure; blur integrates over it
  int subframes = 8;            ///< renders averaged over the exposure (1: no blur)
  double color_noise = 1.5;     ///< sensor noise, 8-bit levels (sigma); 0: off

  PinholeIntrinsics intrinsics() const {
    return PinholeIntrinsics::from_fov(width, height, deg2rad(hfov_deg), deg2rad(vfov_deg));
  }
};

}  // namespace ifs::hallway
