// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// HallwayRenderer: ray casting of the hallway box, the procedural textures baked per face, the
// exposure-averaged color and the Kinect-like depth (see ifs/sim/hallway.hpp for the model).
#include <ifs/sim/hallway_renderer.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include <ifs/core/error.hpp>
#include <ifs/sim/hash_noise.hpp>

namespace ifs::hallway {

namespace {

constexpr int kTile = 256;  // texels a side, power of two

/// A tileable smooth noise texture, unit standard deviation: white noise box-blurred
/// `passes` times (3x3, wrapping).
std::vector<float> make_tile(std::uint64_t seed, int passes) {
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
float sample(const std::vector<float>& tile, double s, double t) {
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

/// The low 16 bits of h in reverse order: below 8192 exactly when h's three lowest bits are 0
/// (so a density threshold of 1/8 keeps the original "h & 7 == 0" cells).
std::uint32_t reverse16(std::uint64_t h) {
  std::uint32_t v = std::uint32_t(h & 0xFFFFu), r = 0;
  for (int b = 0; b < 16; ++b, v >>= 1) r = (r << 1) | (v & 1u);
  return r;
}

/// A hash of the seed, a tag, a pattern index and the wall (the seeded layout's draws).
std::uint64_t layout_hash(std::uint64_t seed, std::uint64_t tag, long k, bool left) {
  return mix64(seed ^ mix64(tag * 0x100000001B3ull + std::uint64_t(k) * 0x9E3779B97F4A7C15ull + (left ? 1u : 2u)));
}

/// Position within a repeating pattern: the period index and the offset in it.
double local(double x, double offset, double period, long& k) {
  const double p = (x - offset) / period;
  const double fk = std::floor(p);
  k = long(fk);
  return (p - fk) * period;
}

}  // namespace

HallwayRenderer::HallwayRenderer(const HallwaySpec& hall, const KinectModel& sensor, std::uint64_t seed)
    : hall_(hall), sensor_(sensor), seed_(seed), k_(sensor.intrinsics()) {
  if (!(hall.length_m > 0.0) || !(hall.width_m > 0.0) || !(hall.height_m > 0.0))
    throw InvalidArgument("hallway: length, width and height must be positive");
  if (sensor.width <= 0 || sensor.height <= 0 || sensor.subframes < 1)
    throw InvalidArgument("hallway: bad sensor size or sub-frame count");
  validate(hall, sensor);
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

double HallwayRenderer::exact_depth(const Pose& T_world_camera, double u, double v) const {
  const Eigen::Vector3d r((u - k_.cx) / k_.fx, (v - k_.cy) / k_.fy, 1.0);
  const Eigen::Vector3d d = T_world_camera.linear() * r;
  const Eigen::Vector3d o = T_world_camera.translation();
  int face = 0;
  return intersect(o.x(), o.y(), o.z(), d.x(), d.y(), d.z(), face);
}

void HallwayRenderer::accumulate(const Pose& T_world_camera, float weight, std::vector<float>& acc,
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

HallwayFrame HallwayRenderer::render(const GaitModel& gait, double t, std::uint64_t noise_key) const {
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
  // Brightness and vignetting: a gain per pixel, applied only when either is set (today's bytes otherwise).
  std::vector<float> gain;
  if (sensor_.vignetting > 0.0 || sensor_.brightness != 1.0) {
    const double r2max = std::max(k_.cx * k_.cx, (W - k_.cx) * (W - k_.cx)) + std::max(k_.cy * k_.cy, (H - k_.cy) * (H - k_.cy));
    gain.resize(n);
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const double du = u - k_.cx, dv = v - k_.cy;
        gain[std::size_t(v) * std::size_t(W) + std::size_t(u)] =
            float(sensor_.brightness * (1.0 - sensor_.vignetting * (du * du + dv * dv) / r2max));
      }
  }
  for (std::size_t i = 0; i < n * 3; ++i) {
    float val = acc[i] * 255.0f;
    if (!gain.empty()) val *= gain[i / 3];
    if (sensor_.color_noise > 0.0) val += float(sensor_.color_noise) * gauss_from_hash(mix64(key + i));
    c[i] = std::uint8_t(std::clamp(val + 0.5f, 0.0f, 255.0f));
  }
  f.depth = Image<std::uint16_t>(W, H, 1);
  std::uint16_t* d = f.depth.data();
  const std::uint64_t dkey = mix64(key ^ 0xD3D3D3ull);
  for (std::size_t i = 0; i < n; ++i) d[i] = to_raw(sensor_z(depth[i], dkey + i));
  return f;
}

double HallwayRenderer::sensor_z(double z, std::uint64_t h) const {
  double zn = z;
  if (sensor_.depth_noise) {
    zn += sensor_.noise.axial_sigma_m(z) * double(gauss_from_hash(mix64(h)));
    if (sensor_.disparity_constant > 0.0 && zn > 0.0) {
      const double c = sensor_.disparity_constant;
      zn = c / std::max(1.0, std::round(c / zn));
    }
  }
  return (zn >= sensor_.min_depth_m && zn <= sensor_.max_depth_m) ? zn : 0.0;
}

void HallwayRenderer::depth_only(const Pose& T_world_camera, std::vector<float>& depth_m) const {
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

double HallwayRenderer::intersect(double ox, double oy, double oz, double dx, double dy, double dz, int& face) const {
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

void HallwayRenderer::shade(int face, double x, double y, double z, float rgb[3]) const {
  // Illumination: brighter under the lights, a little darker towards the floor.
  const double lp = x / hall_.light_spacing_m - 0.5;
  const double ld = std::abs(lp - std::floor(lp) - 0.5) * 2.0;  // 0 under a light, 1 midway
  const double pool = hall_.ceiling_lights ? 0.82 + 0.18 * (1.0 - ld) : 0.91;  // lights off: even light
  const float illum = float(pool * (0.88 + 0.12 * z / hall_.height_m));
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

void HallwayRenderer::wall(bool left, double x, double z, bool plain, float& r, float& g, float& b) const {
  const double side = left ? 0.0 : 37.0;  // decorrelates the two walls' noise
  const float n = float(hall_.wall_contrast) *
                  (0.02f * sample(fine_, x * 100.0 + side, z * 100.0) + 0.03f * sample(coarse_, x * 23.0 + side, z * 23.0));
  float gray = float(hall_.wall_gray) * (1.0f + n);
  float tint_r = float(hall_.wall_tint_r), tint_b = float(hall_.wall_tint_b);
  // Scuffs and marks: sparse small darker blotches everywhere (the plain stretch's only texture).
  const std::uint32_t scuff_threshold = std::uint32_t(std::lround(std::clamp(hall_.scuff_density, 0.0, 1.0) * 65536.0));
  const float scuff_gain = hall_.wall_contrast == 1.0 ? 0.80f : float(std::max(0.0, 1.0 - 0.2 * hall_.wall_contrast));
  if (scuff_threshold > 0) {
    const double cell = 0.35;
    long ci = 0, cj = 0;
    const double lx = local(x + side, 0.0, cell, ci), lz = local(z, 0.0, cell, cj);
    const std::uint64_t h = mix64(seed_ ^ (std::uint64_t(ci) * 0x9E37ull + std::uint64_t(cj) * 0x85EBCA6Bull + (left ? 1u : 2u)));
    if (reverse16(h) < scuff_threshold) {  // scuff_density of the cells have a mark (1/8: h & 7 == 0)
      const double mx = 0.05 + 0.25 * unit_from_hash(h >> 3), mz = 0.05 + 0.25 * unit_from_hash(mix64(h));
      const double rad = 0.012 + 0.02 * unit_from_hash(mix64(h + 1));
      const double ddx = lx - mx, ddz = (lz - mz) * 1.6;
      if (ddx * ddx + ddz * ddz < rad * rad) gray *= scuff_gain;
    }
  }
  const bool seeded = hall_.seeded_layout;
  if (z < 0.12) {  // skirting board
    gray = 0.28f * (1.0f + n);
    tint_r = 1.1f, tint_b = 0.85f;
  } else if (!plain) {
    bool drawn = false;
    const double half = hall_.door_spacing_m / 2.0;
    if (hall_.has_doors()) {
      long k = 0;
      double dx = local(x, left ? 1.0 : 1.0 + half, hall_.door_spacing_m, k);
      constexpr double kDoorW = 0.9, kDoorH = 2.05, kFrame = 0.06;
      if (seeded) {  // each door up to 0.8 m further along its slot (its plate stays in the slot)
        const double jmax = std::clamp(hall_.door_spacing_m - 2.2, 0.0, 0.8);
        dx -= jmax * unit_from_hash(layout_hash(seed_, 0xD0, k, left));
      }
      if (dx >= 0.0 && dx < kDoorW + 2 * kFrame && z < kDoorH + kFrame) {
        drawn = true;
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
        // Room plate: white with two dark bars, three variants repeating along the wall (seeded: drawn).
        drawn = true;
        const double px = dx - (kDoorW + 2 * kFrame + 0.12), pz = z - 1.46;
        gray = 0.95f, tint_r = 1.f, tint_b = 1.f;
        const std::uint64_t hp = seeded ? layout_hash(seed_, 0x91, k, left) : 0;
        const int variant = seeded ? int(hp % 3) : int(((k % 3) + 3) % 3);
        const double cut = seeded ? 0.09 * unit_from_hash(mix64(hp)) : 0.03 * variant;
        if (pz > 0.05 && pz < 0.08 && px > 0.03 && px < 0.15 - (seeded ? cut : 0.03 * variant)) gray = 0.2f;
        if (pz > 0.11 && pz < 0.14 && px > 0.03 + (seeded ? 0.09 - cut : 0.03 * variant) && px < 0.15) gray = 0.2f;
      }
    }
    if (!drawn && hall_.has_posters()) {
      // Notice board between the doors: cork with a few white papers (three layouts; seeded:
      // each board shifted along the wall and up or down, with its own papers).
      long kp = 0;
      const double base = (left ? 1.0 : 1.0 + half) + 2.6;
      double bx = local(x, base, hall_.poster_spacing_m, kp), zj = 0.0;
      std::uint64_t hb = 0;
      if (seeded) {
        const double jmax = std::clamp(hall_.poster_spacing_m - 0.9, 0.0, 1.2);
        long kk = 0;
        bx = local(x + jmax / 2.0, base, hall_.poster_spacing_m, kk) - jmax / 2.0;  // the slot whose board reaches x
        kp = kk;
        hb = layout_hash(seed_, 0xB0, kp, left);
        bx -= jmax / 2.0 - jmax * unit_from_hash(hb);  // the board shifted by -jmax/2 .. +jmax/2
        zj = -0.1 + 0.25 * unit_from_hash(mix64(hb ^ 0x2u));
      }
      const double bz = z - zj;
      if (bx >= 0.0 && bx < 0.9 && bz > 1.1 && bz < 1.9) {
        const bool edge = bx < 0.03 || bx > 0.87 || bz < 1.13 || bz > 1.87;
        gray = edge ? 0.35f : 0.50f * (1.0f + 0.08f * sample(fine_, x * 150.0, z * 150.0));
        tint_r = 1.3f, tint_b = 0.65f;
        const int layout = int(((kp % 3) + 3) % 3);
        double papers[3][4] = {};
        int count = 2;
        static const double kLayouts[3][2][4] = {{{0.10, 1.25, 0.30, 1.55}, {0.45, 1.40, 0.75, 1.80}},
                                                 {{0.12, 1.50, 0.40, 1.80}, {0.50, 1.20, 0.78, 1.52}},
                                                 {{0.08, 1.20, 0.38, 1.50}, {0.30, 1.58, 0.62, 1.82}}};
        if (!seeded) {
          for (int p = 0; p < 2; ++p)
            for (int c = 0; c < 4; ++c) papers[p][c] = kLayouts[layout][p][c];
        } else {  // 1-3 papers, sizes and places drawn (they may overlap, like real notices)
          count = 1 + int(mix64(hb ^ 0x3u) % 3);
          for (int p = 0; p < count; ++p) {
            const std::uint64_t hq = mix64(hb ^ (0x10u + std::uint64_t(p)));
            const double w = 0.18 + 0.17 * unit_from_hash(hq), h = 0.22 + 0.2 * unit_from_hash(mix64(hq));
            const double px0 = 0.06 + (0.78 - w) * unit_from_hash(mix64(hq + 1));
            const double pz0 = 1.16 + (0.68 - h) * unit_from_hash(mix64(hq + 2));
            papers[p][0] = px0, papers[p][1] = pz0, papers[p][2] = px0 + w, papers[p][3] = pz0 + h;
          }
        }
        for (int i = 0; i < count; ++i) {
          const double* p = papers[i];
          if (!edge && bx > p[0] && bx < p[2] && bz > p[1] && bz < p[3]) {
            gray = 0.92f, tint_r = 1.0f, tint_b = 0.98f;
            // A few lines of "text".
            const double row = (bz - p[1]) / 0.04;
            if (row - std::floor(row) < 0.35 && bx > p[0] + 0.03 && bx < p[2] - 0.03 && bz < p[3] - 0.04) gray = 0.45f;
          }
        }
      }
    }
  }
  r = gray * tint_r, g = gray, b = gray * tint_b;
}

void HallwayRenderer::ceiling(double x, double y, bool plain, float& r, float& g, float& b) const {
  const float n = sample(fine_, x * 120.0 + 11.0, y * 120.0 + 5.0);
  float gray;
  long k = 0;
  const double lx = local(x, 0.0, hall_.light_spacing_m, k);  // a light centred on each multiple
  const double ldx = std::min(lx, hall_.light_spacing_m - lx);
  if (!plain && ldx < 0.3 && std::abs(y) < 0.6) {  // a fixture: lit, or an unlit panel
    gray = (ldx > 0.27 || std::abs(y) > 0.57) ? 0.6f : hall_.ceiling_lights ? 1.0f : 0.74f;
  } else {
    long ti = 0, tj = 0;
    const double tx = local(x, 0.0, hall_.tile_m, ti), ty = local(y, 0.0, hall_.tile_m, tj);
    const bool line = tx < 0.015 || ty < 0.015;
    gray = line ? 0.58f : 0.84f * (1.0f + 0.05f * n);
  }
  r = gray, g = gray, b = gray * 0.98f;
}

void HallwayRenderer::face_st(int face, double x, double y, double z, double& s, double& t) {
  switch (face) {
    case kLeftWall: case kRightWall: s = x, t = z; break;
    case kCeiling: case kFloor: s = x, t = y; break;
    default: s = y, t = z; break;
  }
}

void HallwayRenderer::bake() {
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

void HallwayRenderer::lookup(int face, double x, double y, double z, float rgb[3]) const {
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

std::uint16_t HallwayRenderer::to_raw(double z) const {
  if (!(z > 0.0)) return 0;
  const double raw = std::round(z * sensor_.depth_scale);
  return raw >= 65535.0 ? std::uint16_t(0) : std::uint16_t(raw);
}

}  // namespace ifs::hallway
