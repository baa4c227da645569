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
#include <cmath>
#include <string>

#include <Eigen/Core>

#include <ifs/core/camera.hpp>
#include <ifs/core/depth_noise_model.hpp>
#include <ifs/core/error.hpp>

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
  double door_spacing_m = 6.0;   ///< doors on each wall (the right wall's offset by half); 0: none
  double poster_spacing_m = 6.0; ///< notice boards between the doors; 0: none
  double light_spacing_m = 3.0;  ///< ceiling lights
  double tile_m = 0.6;           ///< ceiling tile grid

  // ---- variation knobs (the defaults are the paper-like hallway the odometry was tuned on) ----
  /// Scale on the wall paint's noise amplitude and on the scuffs' darkening (1: today's walls,
  /// 0: flat paint; >= 0). The plain stretch's only texture scales with it.
  double wall_contrast = 1.0;
  /// Share of the 0.35 m wall cells that hold a scuff mark (0 .. 1; 0.125: one in eight).
  double scuff_density = 0.125;
  bool doors = true;           ///< doors (with their room plates); false: none, like door_spacing 0
  bool ceiling_lights = true;  ///< false: the fixtures are unlit panels and the light is even (no pools)
  /// Wall paint: its lightness (green channel, 0 .. 1) and its red / blue relative to green.
  double wall_gray = 0.74;
  double wall_tint_r = 1.04;
  double wall_tint_b = 0.90;
  /// false (default): the doors, plates and notice boards sit on their fixed grid with three
  /// repeating layouts, whatever the seed. true: the seed also jitters each door and board along
  /// the wall and draws each board's papers and each plate's bars (the paint, scuffs and noise
  /// follow the seed either way).
  bool seeded_layout = false;

  bool has_doors() const { return doors && door_spacing_m > 0.0; }
  bool has_posters() const { return poster_spacing_m > 0.0; }

  double featureless_begin() const {
    const double s = featureless_start_m >= 0.0 ? featureless_start_m : 0.55 * length_m;
    return std::clamp(s, 0.0, length_m);
  }
  double featureless_end() const { return std::min(featureless_begin() + featureless_length_m, length_m); }
};

/// Distance [m] from p (hallway frame) to the nearest of the hallway box's six planes: the floor,
/// the ceiling, the side walls and the end walls. The doors, plates and notice boards are texture
/// on the walls (no relief), so this is the exact distance to the rendered surfaces for points
/// inside the box. The mesh-quality measure of `ifs eval mesh --hallway` and the TSDF tests.
inline double surface_distance(const HallwaySpec& h, const Eigen::Vector3d& p) {
  return std::min({std::abs(p.x() + h.start_margin_m), std::abs(p.x() - (h.length_m + h.end_margin_m)),
                   std::abs(p.y() - h.width_m / 2.0), std::abs(p.y() + h.width_m / 2.0), std::abs(p.z()),
                   std::abs(p.z() - h.height_m)});
}

// ---- the sensor ----------------------------------------------------------------------------

struct KinectModel {
  int width = 640;
  int height = 480;
  double hfov_deg = 57.0;
  double vfov_deg = 43.0;
  double fps = 30.0;
  double min_depth_m = 0.5;  ///< no depth closer than this
  double max_depth_m = 4.5;  ///< nor further
  /// Axial depth noise sigma(z) = base + m_per_m2 (z - offset)^2, then disparity quantisation:
  /// the library's DepthNoiseModel at its defaults, so that the frames are as noisy as the
  /// registration and the depth-noise study assume (its lateral term is not drawn: the
  /// keypoints' own localisation error is the lateral noise).
  bool depth_noise = true;
  DepthNoiseModel noise;
  /// Disparity-like quantisation: z is rounded to c / round(c / z), steps z^2 / c (1/8 px
  /// disparity, f 580 px, baseline 7.5 cm: c = 348 -> 2.9 mm at 1 m, 5.8 cm at 4.5 m). 0: off.
  double disparity_constant = 348.0;
  double depth_scale = 5000.0;  ///< raw units per metre of the written depth (TUM)
  double exposure_s = 0.030;    ///< color exposure; blur integrates over it
  int subframes = 8;            ///< renders averaged over the exposure (1: no blur)
  double color_noise = 1.5;     ///< sensor noise, 8-bit levels (sigma); 0: off
  /// Global gain on the exposure-averaged color before the noise (1: as lit; < 1 a dim
  /// hallway or a short exposure, > 1 saturates the pale walls). > 0.
  double brightness = 1.0;
  /// Vignetting: the color falls off as 1 - vignetting (r / r_corner)^2 from the principal
  /// point (0: none; 0 .. 1).
  double vignetting = 0.0;

  PinholeIntrinsics intrinsics() const {
    return PinholeIntrinsics::from_fov(width, height, deg2rad(hfov_deg), deg2rad(vfov_deg));
  }
};

/// Checks the variation knobs (and the other fields a CLI may set): throws InvalidArgument
/// naming the field ("hallway: wall_contrast must be >= 0 (got -1)"). HallwayRenderer calls it.
inline void validate(const HallwaySpec& h, const KinectModel& s) {
  auto bad = [](const char* field, const char* rule, double v) {
    throw InvalidArgument(std::string("hallway: ") + field + " must be " + rule + " (got " + std::to_string(v) + ")");
  };
  auto nonneg = [&](const char* f, double v) { if (!(v >= 0.0) || !std::isfinite(v)) bad(f, ">= 0", v); };
  auto unit = [&](const char* f, double v) { if (!(v >= 0.0 && v <= 1.0)) bad(f, "in [0, 1]", v); };
  nonneg("wall_contrast", h.wall_contrast);
  unit("scuff_density", h.scuff_density);
  nonneg("door_spacing_m", h.door_spacing_m);
  nonneg("poster_spacing_m", h.poster_spacing_m);
  if (!(h.light_spacing_m > 0.0)) bad("light_spacing_m", "> 0", h.light_spacing_m);
  if (!(h.tile_m > 0.0)) bad("tile_m", "> 0", h.tile_m);
  nonneg("featureless_length_m", h.featureless_length_m);
  unit("wall_gray", h.wall_gray);
  if (!(h.wall_tint_r > 0.0 && h.wall_tint_r <= 2.0)) bad("wall_tint_r", "in (0, 2]", h.wall_tint_r);
  if (!(h.wall_tint_b > 0.0 && h.wall_tint_b <= 2.0)) bad("wall_tint_b", "in (0, 2]", h.wall_tint_b);
  if (!(s.brightness > 0.0) || !std::isfinite(s.brightness)) bad("brightness", "> 0", s.brightness);
  unit("vignetting", s.vignetting);
  nonneg("color_noise", s.color_noise);
  nonneg("noise.base_m", s.noise.base_m);
  nonneg("noise.m_per_m2", s.noise.m_per_m2);
}

}  // namespace ifs::hallway
