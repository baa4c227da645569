// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// A synthetic version of the IFS paper's canine hallway benchmark, with exact ground truth:
// a straight, plain interior hallway, a Kinect v1 on a dog's harness looking up and back, a
// gait model that rolls the sensor with the stride, motion blur rendered by averaging
// sub-frame renders over the exposure, and Kinect-like depth (range limits, noise growing
// with z^2, disparity quantisation). Header only, Eigen and the standard library only;
// deterministic for a given seed (own hash-based noise, no <random> distributions).
//
// World frame (the hallway frame): x down the hallway (the dog walks from x = 0 to
// x = length), y to the dog's left, z up; floor z = 0, ceiling z = height, side walls
// y = +-width / 2, end walls x = -start_margin and x = length + end_margin.
// Camera frame: x right, y down, z along the optical axis (OpenCV / TUM).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <ifs/core/camera.hpp>
#include <ifs/core/error.hpp>
#include <ifs/core/image.hpp>
#include <ifs/core/pose.hpp>

namespace ifs::hallway {

constexpr double kPi = 3.14159265358979323846;
inline double deg2rad(double d) { return d * kPi / 180.0; }

// ---- deterministic noise -------------------------------------------------------------------

/// splitmix64 finaliser: a good 64-bit mix of a counter.
inline std::uint64_t mix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
/// Uniform in [0, 1) from a hash.
inline double unit_from_hash(std::uint64_t h) noexcept { return double(h >> 11) * (1.0 / 9007199254740992.0); }
/// A near-Gaussian N(0, 1) draw from one hash: the sum of four 16-bit uniforms (Irwin-Hall),
/// centred and scaled to unit variance. Cheap and identical on every platform.
inline float gauss_from_hash(std::uint64_t h) noexcept {
  const float s = float(h & 0xFFFF) + float((h >> 16) & 0xFFFF) + float((h >> 32) & 0xFFFF) + float(h >> 48);
  return (s * (1.0f / 65536.0f) - 2.0f) * 1.7320508f;  // var of the sum of 4 U(0,1) = 1/3
}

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

// ---- the dog's gait ------------------------------------------------------------------------

/// The trials of the paper's Table 1 (44 m each): name -> speed [m/s].
inline std::optional<double> trial_speed(const std::string& name) {
  static const std::pair<const char*, double> kTrials[] = {{"slow1", 1.00},   {"slow2", 1.08}, {"medium1", 1.60},
                                                           {"medium2", 1.65}, {"fast1", 2.35}, {"fast2", 2.37},
                                                           {"cart", 0.65}};
  for (const auto& t : kTrials)
    if (name == t.first) return t.second;
  return std::nullopt;
}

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
  HallwayRenderer(const HallwaySpec& hall, const KinectModel& sensor, std::uint64_t seed)
      : hall_(hall), sensor_(sensor), seed_(seed), k_(sensor.intrinsics()) {
    if (!(hall.length_m > 0.0) || !(hall.width_m > 0.0) || !(hall.height_m > 0.0))
      throw InvalidArgument("hallway: length, width and height must be positive");
    if (sensor.width <= 0 || sensor.height <= 0 || sensor.subframes < 1)
      throw InvalidArgument("hallway: bad sensor size or sub-frame count");
    rays_x_.resize(std::size_t(sensor.width));
    rays_y_.resize(std::size_t(sensor.height));
    for (int u = 0; u < sensor.width; ++u) rays_x_[std::size_t(u)] = (u - k_.cx) / k_.fx;
    for (int v = 0; v < sensor.height; ++v) rays_y_[std::size_t(v)] = (v - k_.cy) / k_.fy;
    fine_ = make_tile(seed ^ 0xF1ull, 2);
    coarse_ = make_tile(seed ^ 0xC0ull, 3);
    x0_ = -hall.start_margin_m;
    x1_ = hall.length_m + hall.end_margin_m;
    fl0_ = hall.featureless_begin();
    fl1_ = hall.featureless_end();
    bake();
  }

  const HallwaySpec& hall() const noexcept { return hall_; }
  const KinectModel& sensor() const noexcept { return sensor_; }
  const PinholeIntrinsics& intrinsics() const noexcept { return k_; }

  /// Exact (noise-free, unlimited-range) depth along the optical axis of pixel (u, v) from
  /// pose T_world_camera [m]: the analytic distance to the plane the ray meets.
  double exact_depth(const Pose& T_world_camera, double u, double v) const {
    const Eigen::Vector3d r((u - k_.cx) / k_.fx, (v - k_.cy) / k_.fy, 1.0);
    const Eigen::Vector3d d = T_world_camera.linear() * r;
    const Eigen::Vector3d o = T_world_camera.translation();
    int face = 0;
    return intersect(o.x(), o.y(), o.z(), d.x(), d.y(), d.z(), face);
  }

  /// Color of one sharp render (no blur, no noise; the textures baked at texel_m) accumulated into `acc` (3 floats a
  /// pixel, RGB, 0..1), and, when `depth_m` is non-null, the exact z-depth of each pixel.
  void accumulate(const Pose& T_world_camera, float weight, std::vector<float>& acc,
                  std::vector<float>* depth_m) const {
    const int W = sensor_.width, H = sensor_.height;
    acc.resize(std::size_t(W) * std::size_t(H) * 3, 0.0f);
    if (depth_m) depth_m->resize(std::size_t(W) * std::size_t(H));
    const Eigen::Matrix3d R = T_world_camera.linear();
    const Eigen::Vector3d o = T_world_camera.translation();
    const double ox = o.x(), oy = o.y(), oz = o.z();
    for (int v = 0; v < H; ++v) {
      const Eigen::Vector3d base = R.col(1) * rays_y_[std::size_t(v)] + R.col(2);
      float* out = acc.data() + std::size_t(v) * std::size_t(W) * 3;
      float* dep = depth_m ? depth_m->data() + std::size_t(v) * std::size_t(W) : nullptr;
      for (int u = 0; u < W; ++u) {
        const double xr = rays_x_[std::size_t(u)];
        const double dx = base.x() + R(0, 0) * xr, dy = base.y() + R(1, 0) * xr, dz = base.z() + R(2, 0) * xr;
        int face = 0;
        const double t = intersect(ox, oy, oz, dx, dy, dz, face);
        float rgb[3];
        lookup(face, ox + t * dx, oy + t * dy, oz + t * dz, rgb);
        out[3 * u + 0] += weight * rgb[0];
        out[3 * u + 1] += weight * rgb[1];
        out[3 * u + 2] += weight * rgb[2];
        if (dep) dep[u] = float(t);
      }
    }
  }

  /// Renders the frame at time t with the camera motion `gait`: color averaged over K
  /// sub-frame poses spread across the exposure centred on t, depth from the pose at t (with
  /// the sensor's noise, quantisation and range limits). `noise_key` seeds the per-frame noise.
  HallwayFrame render(const GaitModel& gait, double t, std::uint64_t noise_key) const {
    const int W = sensor_.width, H = sensor_.height;
    const std::size_t n = std::size_t(W) * std::size_t(H);
    HallwayFrame f;
    f.timestamp_s = t;
    f.T_world_camera = gait.camera_pose(t);
    std::vector<float> acc(n * 3, 0.0f), depth;
    const int K = sensor_.subframes;
    const float w = 1.0f / float(K);
    for (int k = 0; k < K; ++k) {
      const double tk = K == 1 ? t : t + sensor_.exposure_s * ((k + 0.5) / K - 0.5);
      accumulate(gait.camera_pose(tk), w, acc, nullptr);
    }
    depth_only(f.T_world_camera, depth);
    const std::uint64_t key = mix64(seed_ ^ mix64(noise_key + 0x77ull));
    f.color = Image<std::uint8_t>(W, H, 3);
    std::uint8_t* c = f.color.data();
    for (std::size_t i = 0; i < n * 3; ++i) {
      float val = acc[i] * 255.0f;
      if (sensor_.color_noise > 0.0) val += float(sensor_.color_noise) * gauss_from_hash(mix64(key + i));
      c[i] = std::uint8_t(std::clamp(val + 0.5f, 0.0f, 255.0f));
    }
    f.depth = Image<std::uint16_t>(W, H, 1);
    std::uint16_t* d = f.depth.data();
    const std::uint64_t dkey = mix64(key ^ 0xD3D3D3ull);
    for (std::size_t i = 0; i < n; ++i) d[i] = to_raw(sensor_z(depth[i], dkey + i));
    return f;
  }

  /// The depth the sensor reports for a true depth z [m]: noise, quantisation and the range
  /// limits applied; 0 for no depth.
  double sensor_z(double z, std::uint64_t h) const {
    double zn = z;
    if (sensor_.depth_noise) {
      const double dz = z - sensor_.noise_c_m;
      zn += (sensor_.noise_a_m + sensor_.noise_b * dz * dz) * double(gauss_from_hash(mix64(h)));
      if (sensor_.disparity_constant > 0.0 && zn > 0.0) {
        const double c = sensor_.disparity_constant;
        zn = c / std::max(1.0, std::round(c / zn));
      }
    }
    return (zn >= sensor_.min_depth_m && zn <= sensor_.max_depth_m) ? zn : 0.0;
  }

  /// Exact z-depth of every pixel from a pose (no blur, no noise, no range limits).
  void depth_only(const Pose& T_world_camera, std::vector<float>& depth_m) const {
    const int W = sensor_.width, H = sensor_.height;
    depth_m.resize(std::size_t(W) * std::size_t(H));
    const Eigen::Matrix3d R = T_world_camera.linear();
    const Eigen::Vector3d o = T_world_camera.translation();
    for (int v = 0; v < H; ++v) {
      const Eigen::Vector3d base = R.col(1) * rays_y_[std::size_t(v)] + R.col(2);
      for (int u = 0; u < W; ++u) {
        const double xr = rays_x_[std::size_t(u)];
        int face = 0;
        depth_m[std::size_t(v) * std::size_t(W) + std::size_t(u)] = float(intersect(
            o.x(), o.y(), o.z(), base.x() + R(0, 0) * xr, base.y() + R(1, 0) * xr, base.z() + R(2, 0) * xr, face));
      }
    }
  }

  /// Faces of the hallway box.
  enum Face { kEndStart = 0, kEndFar = 1, kRightWall = 2, kLeftWall = 3, kFloor = 4, kCeiling = 5 };

  /// Ray parameter to the box's inside (the ray d is in camera-z units, so t is z-depth) and
  /// the face it meets. The origin must be inside the box.
  double intersect(double ox, double oy, double oz, double dx, double dy, double dz, int& face) const {
    constexpr double kBig = 1e30;
    const double hw = hall_.width_m / 2.0;
    const double tx = dx > 0.0 ? (x1_ - ox) / dx : dx < 0.0 ? (x0_ - ox) / dx : kBig;
    const double ty = dy > 0.0 ? (hw - oy) / dy : dy < 0.0 ? (-hw - oy) / dy : kBig;
    const double tz = dz > 0.0 ? (hall_.height_m - oz) / dz : dz < 0.0 ? (-oz) / dz : kBig;
    if (tx <= ty && tx <= tz) {
      face = dx > 0.0 ? kEndFar : kEndStart;
      return tx;
    }
    if (ty <= tz) {
      face = dy > 0.0 ? kLeftWall : kRightWall;
      return ty;
    }
    face = dz > 0.0 ? kCeiling : kFloor;
    return tz;
  }

  /// RGB albedo times illumination at a point on a face (0..1), the procedural texture itself
  /// (the renderer samples it baked into per-face textures, bilinearly).
  void shade(int face, double x, double y, double z, float rgb[3]) const {
    // Illumination: brighter under the lights, a little darker towards the floor.
    const double lp = x / hall_.light_spacing_m - 0.5;
    const double ld = std::abs(lp - std::floor(lp) - 0.5) * 2.0;  // 0 under a light, 1 midway
    const float illum = float((0.82 + 0.18 * (1.0 - ld)) * (0.88 + 0.12 * z / hall_.height_m));
    const bool plain = x >= fl0_ && x <= fl1_;
    float r = 0.7f, g = 0.7f, b = 0.7f;
    switch (face) {
      case kLeftWall:
      case kRightWall:
        wall(face == kLeftWall, x, z, plain, r, g, b);
        break;
      case kCeiling:
        ceiling(x, y, plain, r, g, b);
        break;
      case kFloor: {
        const float n = 1.0f + 0.08f * sample(fine_, x * 100.0, y * 100.0) + 0.06f * sample(coarse_, x * 20.0, y * 20.0);
        r = 0.46f * n, g = 0.42f * n, b = 0.38f * n;
        break;
      }
      default: {  // end walls: plain, a double door in the middle
        const float n = 1.0f + 0.03f * sample(fine_, y * 100.0, z * 100.0);
        const bool door = std::abs(y) < 0.8 && z < 2.1;
        const bool frame = door && (std::abs(y) > 0.74 || z > 2.04 || std::abs(y) < 0.02);
        const float gray = frame ? 0.30f : door ? 0.52f : 0.74f;
        r = gray * n * 1.04f, g = gray * n, b = gray * n * 0.92f;
        break;
      }
    }
    rgb[0] = std::min(1.0f, r * illum);
    rgb[1] = std::min(1.0f, g * illum);
    rgb[2] = std::min(1.0f, b * illum);
  }

 private:
  static constexpr int kTile = 256;  // texels a side, power of two

  /// A tileable smooth noise texture, unit standard deviation: white noise box-blurred
  /// `passes` times (3x3, wrapping).
  static std::vector<float> make_tile(std::uint64_t seed, int passes) {
    std::vector<float> a(std::size_t(kTile) * kTile), b(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = float(unit_from_hash(mix64(seed * 0x100000001B3ull + i))) - 0.5f;
    for (int p = 0; p < passes; ++p) {
      for (int y = 0; y < kTile; ++y)
        for (int x = 0; x < kTile; ++x) {
          float s = 0.0f;
          for (int j = -1; j <= 1; ++j)
            for (int i = -1; i <= 1; ++i)
              s += a[std::size_t(((y + j) & (kTile - 1)) * kTile + ((x + i) & (kTile - 1)))];
          b[std::size_t(y * kTile + x)] = s / 9.0f;
        }
      a.swap(b);
    }
    double ss = 0.0;
    for (float v : a) ss += double(v) * v;
    const float inv = float(1.0 / std::sqrt(ss / double(a.size())));
    for (float& v : a) v *= inv;
    return a;
  }
  /// Bilinear lookup of a tile at texel coordinates (wrapping).
  static float sample(const std::vector<float>& tile, double s, double t) {
    const double fs = std::floor(s), ft = std::floor(t);
    const int i = int(std::int64_t(fs) & (kTile - 1)), j = int(std::int64_t(ft) & (kTile - 1));
    const int i1 = (i + 1) & (kTile - 1), j1 = (j + 1) & (kTile - 1);
    const float as = float(s - fs), at = float(t - ft);
    const float* r0 = tile.data() + std::size_t(j) * kTile;
    const float* r1 = tile.data() + std::size_t(j1) * kTile;
    const float top = r0[i] + as * (r0[i1] - r0[i]);
    const float bot = r1[i] + as * (r1[i1] - r1[i]);
    return top + at * (bot - top);
  }
  /// Position within a repeating pattern: the period index and the offset in it.
  static double local(double x, double offset, double period, long& k) {
    const double p = (x - offset) / period;
    const double fk = std::floor(p);
    k = long(fk);
    return (p - fk) * period;
  }

  /// Side walls: pale paint with faint noise and scuffs, a skirting board, doors with frames,
  /// handles and room plates, notice boards with papers; only paint (and scuffs) in the plain
  /// stretch.
  void wall(bool left, double x, double z, bool plain, float& r, float& g, float& b) const {
    const double side = left ? 0.0 : 37.0;  // decorrelates the two walls' noise
    const float n = 0.02f * sample(fine_, x * 100.0 + side, z * 100.0) + 0.03f * sample(coarse_, x * 23.0 + side, z * 23.0);
    float gray = 0.74f * (1.0f + n);
    float tint_r = 1.04f, tint_b = 0.90f;
    // Scuffs and marks: sparse small darker blotches everywhere (the plain stretch's only texture).
    {
      const double cell = 0.35;
      long ci = 0, cj = 0;
      const double lx = local(x + side, 0.0, cell, ci), lz = local(z, 0.0, cell, cj);
      const std::uint64_t h = mix64(seed_ ^ (std::uint64_t(ci) * 0x9E37ull + std::uint64_t(cj) * 0x85EBCA6Bull + (left ? 1u : 2u)));
      if ((h & 7) == 0) {  // one cell in eight has a mark
        const double mx = 0.05 + 0.25 * unit_from_hash(h >> 3), mz = 0.05 + 0.25 * unit_from_hash(mix64(h));
        const double rad = 0.012 + 0.02 * unit_from_hash(mix64(h + 1));
        const double ddx = lx - mx, ddz = (lz - mz) * 1.6;
        if (ddx * ddx + ddz * ddz < rad * rad) gray *= 0.80f;
      }
    }
    if (z < 0.12) {  // skirting board
      gray = 0.28f * (1.0f + n);
      tint_r = 1.1f, tint_b = 0.85f;
    } else if (!plain) {
      long k = 0;
      const double half = hall_.door_spacing_m / 2.0;
      const double dx = local(x, left ? 1.0 : 1.0 + half, hall_.door_spacing_m, k);
      constexpr double kDoorW = 0.9, kDoorH = 2.05, kFrame = 0.06;
      if (dx < kDoorW + 2 * kFrame && z < kDoorH + kFrame) {
        const bool in_frame = dx < kFrame || dx > kDoorW + kFrame || z > kDoorH;
        if (in_frame) {
          gray = 0.30f, tint_r = 1.15f, tint_b = 0.80f;
        } else {
          const double px = dx - kFrame;
          gray = 0.52f * (1.0f + 0.06f * sample(coarse_, x * 8.0 + 90.0, z * 60.0));  // wood grain
          tint_r = 1.25f, tint_b = 0.7f;
          if (px > kDoorW - 0.16 && px < kDoorW - 0.05 && std::abs(z - 1.0) < 0.025) gray = 0.15f, tint_r = 1.f, tint_b = 1.f;
        }
      } else if (dx > kDoorW + 2 * kFrame + 0.12 && dx < kDoorW + 2 * kFrame + 0.30 && std::abs(z - 1.55) < 0.09) {
        // Room plate: white with two dark bars, three variants repeating along the wall.
        const double px = dx - (kDoorW + 2 * kFrame + 0.12), pz = z - 1.46;
        gray = 0.95f, tint_r = 1.f, tint_b = 1.f;
        const int variant = int(((k % 3) + 3) % 3);
        if (pz > 0.05 && pz < 0.08 && px > 0.03 && px < 0.15 - 0.03 * variant) gray = 0.2f;
        if (pz > 0.11 && pz < 0.14 && px > 0.03 + 0.03 * variant && px < 0.15) gray = 0.2f;
      } else {
        // Notice board between the doors: cork with a few white papers (three layouts).
        long kp = 0;
        const double bx = local(x, (left ? 1.0 : 1.0 + half) + 2.6, hall_.poster_spacing_m, kp);
        if (bx < 0.9 && z > 1.1 && z < 1.9) {
          const bool edge = bx < 0.03 || bx > 0.87 || z < 1.13 || z > 1.87;
          gray = edge ? 0.35f : 0.50f * (1.0f + 0.08f * sample(fine_, x * 150.0, z * 150.0));
          tint_r = 1.3f, tint_b = 0.65f;
          const int layout = int(((kp % 3) + 3) % 3);
          const double papers[3][2][4] = {{{0.10, 1.25, 0.30, 1.55}, {0.45, 1.40, 0.75, 1.80}},
                                          {{0.12, 1.50, 0.40, 1.80}, {0.50, 1.20, 0.78, 1.52}},
                                          {{0.08, 1.20, 0.38, 1.50}, {0.30, 1.58, 0.62, 1.82}}};
          for (const auto& p : papers[layout])
            if (!edge && bx > p[0] && bx < p[2] && z > p[1] && z < p[3]) {
              gray = 0.92f, tint_r = 1.0f, tint_b = 0.98f;
              // A few lines of "text".
              const double row = (z - p[1]) / 0.04;
              if (row - std::floor(row) < 0.35 && bx > p[0] + 0.03 && bx < p[2] - 0.03 && z < p[3] - 0.04) gray = 0.45f;
            }
        }
      }
    }
    r = gray * tint_r, g = gray, b = gray * tint_b;
  }

  /// Ceiling: acoustic tiles on a grid with lights; the plain stretch has only the tiles.
  void ceiling(double x, double y, bool plain, float& r, float& g, float& b) const {
    const float n = sample(fine_, x * 120.0 + 11.0, y * 120.0 + 5.0);
    float gray;
    long k = 0;
    const double lx = local(x, 0.0, hall_.light_spacing_m, k);  // a light centred on each multiple
    const double ldx = std::min(lx, hall_.light_spacing_m - lx);
    if (!plain && ldx < 0.3 && std::abs(y) < 0.6) {
      gray = (ldx > 0.27 || std::abs(y) > 0.57) ? 0.6f : 1.0f;
    } else {
      long ti = 0, tj = 0;
      const double tx = local(x, 0.0, hall_.tile_m, ti), ty = local(y, 0.0, hall_.tile_m, tj);
      const bool line = tx < 0.015 || ty < 0.015;
      gray = line ? 0.58f : 0.84f * (1.0f + 0.05f * n);
    }
    r = gray, g = gray, b = gray * 0.98f;
  }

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
  static void face_st(int face, double x, double y, double z, double& s, double& t) {
    switch (face) {
      case kLeftWall: case kRightWall: s = x, t = z; break;
      case kCeiling: case kFloor: s = x, t = y; break;
      default: s = y, t = z; break;
    }
  }
  void bake() {
    const double hw = hall_.width_m / 2.0, H = hall_.height_m;
    for (int face = 0; face < 6; ++face) {
      Texture& tex = tex_[face];
      const double res = face == kFloor ? kFloorTexel : kTexel;
      double s0 = x0_, s1 = x1_, t0 = 0.0, t1 = H;
      if (face == kCeiling || face == kFloor) t0 = -hw, t1 = hw;
      if (face == kEndStart || face == kEndFar) s0 = -hw, s1 = hw;
      tex.s0 = s0, tex.t0 = t0, tex.inv_res = 1.0 / res;
      tex.w = std::max(2, int(std::ceil((s1 - s0) / res)));
      tex.h = std::max(2, int(std::ceil((t1 - t0) / res)));
      tex.px.resize(std::size_t(tex.w) * std::size_t(tex.h));
      const double fixed = face == kLeftWall ? hw : face == kRightWall ? -hw : face == kCeiling ? H
                         : face == kFloor ? 0.0 : face == kEndStart ? x0_ : x1_;
      for (int j = 0; j < tex.h; ++j) {
        const double t = t0 + (j + 0.5) * res;
        for (int i = 0; i < tex.w; ++i) {
          const double s = s0 + (i + 0.5) * res;
          double x = s, y = t, z = t;
          if (face == kLeftWall || face == kRightWall) y = fixed;
          else if (face == kCeiling || face == kFloor) z = fixed;
          else x = fixed, y = s;
          float rgb[3];
          shade(face, x, y, z, rgb);
          std::uint32_t p = 0;
          for (int c = 0; c < 3; ++c) p |= std::uint32_t(std::lround(std::clamp(rgb[c], 0.0f, 1.0f) * 255.0f)) << (8 * c);
          tex.px[std::size_t(j) * std::size_t(tex.w) + std::size_t(i)] = p;
        }
      }
    }
  }
  /// Bilinear lookup of the baked shade at a point on a face (0..1 RGB).
  void lookup(int face, double x, double y, double z, float rgb[3]) const {
    const Texture& tex = tex_[face];
    double s = 0.0, t = 0.0;
    face_st(face, x, y, z, s, t);
    const float fs = std::clamp(float((s - tex.s0) * tex.inv_res) - 0.5f, 0.0f, float(tex.w - 1) - 1e-3f);
    const float ft = std::clamp(float((t - tex.t0) * tex.inv_res) - 0.5f, 0.0f, float(tex.h - 1) - 1e-3f);
    const int i = int(fs), j = int(ft);
    const float as = fs - float(i), at = ft - float(j);
    const std::uint32_t* r0 = tex.px.data() + std::size_t(j) * std::size_t(tex.w) + std::size_t(i);
    const std::uint32_t* r1 = r0 + tex.w;
    const std::uint32_t p00 = r0[0], p10 = r0[1], p01 = r1[0], p11 = r1[1];
    const float w00 = (1 - as) * (1 - at), w10 = as * (1 - at), w01 = (1 - as) * at, w11 = as * at;
    for (int c = 0; c < 3; ++c) {
      const int sh = 8 * c;
      rgb[c] = (w00 * float((p00 >> sh) & 255u) + w10 * float((p10 >> sh) & 255u) + w01 * float((p01 >> sh) & 255u) +
                w11 * float((p11 >> sh) & 255u)) * (1.0f / 255.0f);
    }
  }

  std::uint16_t to_raw(double z) const {
    if (!(z > 0.0)) return 0;
    const double raw = std::round(z * sensor_.depth_scale);
    return raw >= 65535.0 ? std::uint16_t(0) : std::uint16_t(raw);
  }

  HallwaySpec hall_;
  KinectModel sensor_;
  std::uint64_t seed_;
  PinholeIntrinsics k_;
  std::vector<double> rays_x_, rays_y_;
  std::vector<float> fine_, coarse_;
  double x0_ = 0.0, x1_ = 0.0, fl0_ = 0.0, fl1_ = 0.0;
  Texture tex_[6];
};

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
