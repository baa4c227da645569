// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The hallway's variation knobs and named variants (HallwaySpec / KinectModel fields,
// apply_variant): the defaults keep today's images, the variants change what they claim to, the
// seed moves the layout when asked, bad values are refused by name.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/sim/hallway.hpp>

namespace ifs::hallway {
namespace {

/// FNV-1a over a frame's color and depth bytes.
std::uint64_t checksum(const HallwayFrame& f) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto eat = [&](const unsigned char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  };
  eat(f.color.data(), std::size_t(f.color.width()) * std::size_t(f.color.height()) * 3);
  eat(reinterpret_cast<const unsigned char*>(f.depth.data()), std::size_t(f.depth.width()) * std::size_t(f.depth.height()) * 2);
  return h;
}

/// Mean squared gradient of the gray image (as the sharpness in hallway_test.cpp).
double gradient_energy(const HallwayFrame& f) {
  const auto& c = f.color;
  auto gray = [&](int u, int v) { return 0.299 * c(u, v, 0) + 0.587 * c(u, v, 1) + 0.114 * c(u, v, 2); };
  double s = 0.0;
  for (int v = 0; v < c.height() - 1; ++v)
    for (int u = 0; u < c.width() - 1; ++u) {
      const double gx = gray(u + 1, v) - gray(u, v), gy = gray(u, v + 1) - gray(u, v);
      s += gx * gx + gy * gy;
    }
  return s / double(c.width() * c.height());
}

double mean_gray(const HallwayFrame& f) {
  double s = 0.0;
  const std::size_t n = std::size_t(f.color.width()) * std::size_t(f.color.height()) * 3;
  for (std::size_t i = 0; i < n; ++i) s += f.color.data()[i];
  return s / double(n);
}

/// A smaller sensor keeps the tests quick; the hallway is short.
KinectModel small_sensor() {
  KinectModel s;
  s.width = 320, s.height = 240;
  s.subframes = 2;
  return s;
}

HallwaySpec short_hall() {
  HallwaySpec h;
  h.length_m = 12.0;
  return h;
}

HallwayFrame render(const HallwaySpec& h, const KinectModel& s, std::uint64_t seed, double t = 1.3) {
  const HallwayTrial trial = make_trial("medium1", std::nullopt, h, s, seed);
  const HallwayRenderer r(trial.hall, trial.sensor, trial.seed);
  return r.render(trial.gait, t, 7);
}

TEST(HallwayVariants, DefaultVariantIsTheDefaultSpec) {
  // The default variant and an explicitly written-out spec of today's values give the same bytes
  // as a plain HallwaySpec{}: the knobs' defaults are today's look.
  HallwaySpec explicit_hall = short_hall();
  explicit_hall.wall_contrast = 1.0;
  explicit_hall.scuff_density = 0.125;
  explicit_hall.doors = true;
  explicit_hall.ceiling_lights = true;
  explicit_hall.door_spacing_m = 6.0;
  explicit_hall.poster_spacing_m = 6.0;
  explicit_hall.wall_gray = 0.74, explicit_hall.wall_tint_r = 1.04, explicit_hall.wall_tint_b = 0.90;
  explicit_hall.seeded_layout = false;
  KinectModel explicit_sensor = small_sensor();
  explicit_sensor.brightness = 1.0, explicit_sensor.vignetting = 0.0, explicit_sensor.color_noise = 1.5;
  HallwaySpec variant_hall = short_hall();
  KinectModel variant_sensor = small_sensor();
  apply_variant("default", variant_hall, variant_sensor);
  const std::uint64_t plain = checksum(render(short_hall(), small_sensor(), 5));
  EXPECT_EQ(checksum(render(explicit_hall, explicit_sensor, 5)), plain);
  EXPECT_EQ(checksum(render(variant_hall, variant_sensor, 5)), plain);
  // Pinned: this frame's bytes (640 x 480, 8 sub-frames, seed 5, t 1.3 s of medium1 in a 12 m
  // hallway), the same as before the knobs existed (checked then by cmp of `ifs synth hallway
  // --length 3` images before and after; x86-64, GCC 12, Release). A change here changes every
  // default hallway trial, and the odometry's defaults were tuned on those: change it knowingly.
  const HallwayFrame full = render(short_hall(), KinectModel{}, 5);
  EXPECT_EQ(checksum(full), 0x2dadda4a134fd158ull) << std::hex << checksum(full);
}

TEST(HallwayVariants, PlainHasLessGradientEnergyThanDefault) {
  HallwaySpec hd = short_hall(), hp = short_hall();
  KinectModel sd = small_sensor(), sp = small_sensor();
  sd.color_noise = sp.color_noise = 0.0;  // the texture's gradients, not the noise's
  apply_variant("plain", hp, sp);
  sp.color_noise = 0.0;
  // The same pose (same seed, time) in the first 6 m, where the default has doors and a board.
  double ed = 0.0, ep = 0.0;
  for (double t : {0.4, 1.3, 2.2}) {
    ed += gradient_energy(render(hd, sd, 3, t));
    ep += gradient_energy(render(hp, sp, 3, t));
  }
  EXPECT_LT(ep, 0.75 * ed) << "plain " << ep << " default " << ed;  // measured 0.62 (ceiling and floor unchanged)
  // The wall contrast alone lowers it too.
  HallwaySpec flat = short_hall();
  flat.wall_contrast = 0.0;
  flat.scuff_density = 0.0;
  flat.door_spacing_m = 0.0;
  flat.poster_spacing_m = 0.0;
  EXPECT_LT(gradient_energy(render(flat, sd, 3, 1.3)), gradient_energy(render(hd, sd, 3, 1.3)));
}

TEST(HallwayVariants, DimIsDarkerAndNoisyIsNoisier) {
  HallwaySpec h = short_hall();
  KinectModel s = small_sensor(), dim = small_sensor(), noisy = small_sensor();
  HallwaySpec hdim = h, hnoisy = h;
  apply_variant("dim", hdim, dim);
  apply_variant("noisy", hnoisy, noisy);
  EXPECT_LT(mean_gray(render(hdim, dim, 3)), 0.7 * mean_gray(render(h, s, 3)));
  EXPECT_GT(noisy.noise.base_m, s.noise.base_m);
  EXPECT_GT(noisy.color_noise, s.color_noise);
  // Depth noise: the spread of the reported depth at 3 m doubles with the sigma.
  const HallwayRenderer r0(h, s, 1), r1(hnoisy, noisy, 1);
  double v0 = 0.0, v1 = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const double a = r0.sensor_z(3.0, std::uint64_t(i)) - 3.0, b = r1.sensor_z(3.0, std::uint64_t(i)) - 3.0;
    v0 += a * a, v1 += b * b;
  }
  EXPECT_GT(v1, 2.5 * v0);
  // Lights off: the ceiling loses its bright panels.
  HallwaySpec dark = h;
  dark.ceiling_lights = false;
  const HallwayRenderer lit(h, s, 1), unlit(dark, s, 1);
  float a[3], b[3];
  lit.shade(HallwayRenderer::kCeiling, 3.0, 0.0, h.height_m, a);
  unlit.shade(HallwayRenderer::kCeiling, 3.0, 0.0, h.height_m, b);
  EXPECT_GT(a[1], b[1] + 0.2f);
}

/// The material along a wall at notice-board and door height, as the red / green ratio in
/// percent (paint 104, cork 130, paper 100, door 125, frame 115): seed-independent unless the
/// layout is (the cork's and the wood's grain follow the seed, the light the position).
std::vector<int> wall_profile(const HallwaySpec& h, std::uint64_t seed) {
  const HallwayRenderer r(h, small_sensor(), seed);
  std::vector<int> out;
  for (double x = 0.0; x < 12.0; x += 0.01)
    for (double z : {1.3, 1.6}) {
      float rgb[3];
      r.shade(HallwayRenderer::kLeftWall, x, h.width_m / 2.0, z, rgb);
      out.push_back(int(std::lround(100.0 * rgb[0] / rgb[1])));
    }
  return out;
}

TEST(HallwayVariants, SeedsChangeTexturesNoiseAndWithSeededLayoutThePosters) {
  HallwaySpec h = short_hall();
  const KinectModel s = small_sensor();
  // Textures and noise: the rendered frames differ, with the same pose too (the gait is seeded, so
  // compare the shade of one wall point: the paint texture).
  EXPECT_NE(checksum(render(h, s, 1)), checksum(render(h, s, 2)));
  const HallwayRenderer r1(h, s, 1), r2(h, s, 2);
  int differ = 0;
  for (double x = 2.5; x < 7.5; x += 0.05) {  // bare paint below the boards
    float a[3], b[3];
    r1.shade(HallwayRenderer::kRightWall, x, -h.width_m / 2.0, 0.8, a);
    r2.shade(HallwayRenderer::kRightWall, x, -h.width_m / 2.0, 0.8, b);
    differ += a[1] != b[1];
  }
  EXPECT_GT(differ, 50);
  const HallwayFrame n1 = r1.render(make_trial("slow1", std::nullopt, h, s, 1).gait, 1.0, 3);
  const HallwayFrame n2 = r1.render(make_trial("slow1", std::nullopt, h, s, 1).gait, 1.0, 4);
  EXPECT_NE(checksum(n1), checksum(n2));  // per-frame noise key

  // The layout: fixed by default (the flat-paint profile is the same for every seed) ...
  HallwaySpec flat = h;
  flat.wall_contrast = 0.0;
  flat.scuff_density = 0.0;
  EXPECT_EQ(wall_profile(flat, 1), wall_profile(flat, 2));
  // ... seeded with seeded_layout (boards and doors move, papers change).
  flat.seeded_layout = true;
  const std::vector<int> p1 = wall_profile(flat, 1), p2 = wall_profile(flat, 2);
  int moved = 0;
  for (std::size_t i = 0; i < p1.size(); ++i) moved += p1[i] != p2[i];
  EXPECT_GT(moved, 100);
  // No boards, no doors: a flat wall.
  flat.poster_spacing_m = 0.0;
  flat.doors = false;
  for (int v : wall_profile(flat, 1)) ASSERT_EQ(v, 104);
}

TEST(HallwayVariants, BadValuesAreRefusedByName) {
  HallwaySpec h = short_hall();
  KinectModel s = small_sensor();
  auto message = [&](const HallwaySpec& hh, const KinectModel& ss) -> std::string {
    try {
      const HallwayRenderer r(hh, ss, 1);
    } catch (const InvalidArgument& e) {
      return e.what();
    }
    return "";
  };
  HallwaySpec neg = h;
  neg.wall_contrast = -1.0;
  EXPECT_NE(message(neg, s).find("wall_contrast"), std::string::npos) << message(neg, s);
  HallwaySpec dens = h;
  dens.scuff_density = 1.5;
  EXPECT_NE(message(dens, s).find("scuff_density"), std::string::npos);
  KinectModel dark = s;
  dark.brightness = 0.0;
  EXPECT_NE(message(h, dark).find("brightness"), std::string::npos);
  KinectModel vig = s;
  vig.vignetting = 2.0;
  EXPECT_NE(message(h, vig).find("vignetting"), std::string::npos);
  HallwaySpec doors = h;
  doors.door_spacing_m = -6.0;
  EXPECT_NE(message(doors, s).find("door_spacing_m"), std::string::npos);
  try {
    apply_variant("glossy", h, s);
    ADD_FAILURE() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("glossy"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("plain"), std::string::npos);  // lists the known ones
  }
  for (const char* v : {"default", "plain", "dim", "sparse", "noisy"}) {
    HallwaySpec hh = h;
    KinectModel ss = s;
    EXPECT_NO_THROW(apply_variant(v, hh, ss)) << v;
    EXPECT_EQ(message(hh, ss), "") << v;
  }
}

}  // namespace
}  // namespace ifs::hallway
