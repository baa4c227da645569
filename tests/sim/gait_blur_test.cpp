// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <cmath>

#include <gtest/gtest.h>

#include <ifs/sim/gait_blur.hpp>

namespace ifs {
namespace {

Image<std::uint8_t> impulse(int w, int h, int u, int v) {
  Image<std::uint8_t> im(w, h, 3, 0);
  for (int c = 0; c < 3; ++c) im(u, v, c) = 240;
  return im;
}

double mass(const Image<std::uint8_t>& im, int c) {
  double m = 0;
  for (int v = 0; v < im.height(); ++v)
    for (int u = 0; u < im.width(); ++u) m += im(u, v, c);
  return m;
}

TEST(GaitBlur, SharpAtTheRollInflectionPointsMostBlurredMidway) {
  GaitBlurSettings g;  // 1.5 Hz
  const double quarter = 1.0 / (4.0 * g.frequency_hz);  // roll extreme: rate zero
  EXPECT_NEAR(g.blur_px(quarter), 0.0, 1e-9);
  EXPECT_NEAR(g.blur_px(3 * quarter), 0.0, 1e-9);
  EXPECT_NEAR(g.blur_px(0.0), g.max_blur_px, 1e-9);  // level, fastest roll
  EXPECT_NEAR(g.blur_px(2 * quarter), g.max_blur_px, 1e-9);
}

TEST(GaitBlur, HorizontalKernelSpreadsAnImpulseOverItsLength) {
  const Image<std::uint8_t> im = impulse(64, 8, 30, 4);
  const Image<std::uint8_t> out = directional_blur(im.view(), 8.0, 0.0);
  int lit = 0;
  for (int u = 0; u < 64; ++u) lit += out(u, 4, 0) > 0;
  EXPECT_EQ(lit, 8);
  EXPECT_EQ(out(30, 3, 0), 0);  // nothing leaks across rows
  EXPECT_NEAR(mass(out, 1), 240.0, 8.0);  // mass kept up to rounding
}

TEST(GaitBlur, FastHorizontalPathEqualsTheGeneralKernel) {
  Image<std::uint8_t> im(50, 6, 3);
  for (int v = 0; v < 6; ++v)
    for (int u = 0; u < 50; ++u)
      for (int c = 0; c < 3; ++c) im(u, v, c) = std::uint8_t((u * 37 + v * 11 + c * 5) % 251);
  for (double len : {2.0, 5.5, 12.25}) {
    const Image<std::uint8_t> fast = directional_blur(im.view(), len, 0.0);
    const Image<std::uint8_t> general = directional_blur(im.view(), len, 1e-12);  // same taps, slow path
    for (int v = 0; v < 6; ++v)
      for (int u = 0; u < 50; ++u)
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(fast(u, v, c), general(u, v, c), 1) << len << " " << u;
  }
}

TEST(GaitBlur, UniformImagesStayUniformAndRollBlurKeepsTheCentre) {
  Image<std::uint8_t> flat(40, 30, 3, 77);
  const Image<std::uint8_t> a = directional_blur(flat.view(), 9.0, 30.0);
  const Image<std::uint8_t> b = roll_blur(flat.view(), 0.3);
  for (int v = 0; v < 30; ++v)
    for (int u = 0; u < 40; ++u) {
      ASSERT_EQ(a(u, v, 0), 77);
      ASSERT_EQ(b(u, v, 2), 77);
    }
  // Roll blur leaves the centre pixel of an impulse there, and smears a corner impulse.
  const Image<std::uint8_t> centre = roll_blur(impulse(41, 31, 20, 15).view(), 0.2);
  EXPECT_EQ(centre(20, 15, 0), 240);
  const Image<std::uint8_t> corner = roll_blur(impulse(41, 31, 2, 2).view(), 0.2);
  EXPECT_LT(corner(2, 2, 0), 120);
}

// A source of two identical frames, t = 0 (most blurred) and t = quarter period (sharp).
class TwoFrames : public FrameSource {
 public:
  std::optional<Frame> next() override {
    if (i_ >= 2) return std::nullopt;
    FramePixels px;
    px.color = Image<std::uint8_t>(32, 16, 3, 0);
    for (int v = 0; v < 16; ++v) px.color(16, v, 0) = 200;  // a vertical line
    px.depth_raw = Image<std::uint16_t>(32, 16, 1, 1500);
    PinholeIntrinsics k;
    const std::size_t i = i_++;
    return make_owning_frame(std::move(px), ColorOrder::kRGB, 0.001, k, i, i == 0 ? 0.0 : 1.0 / 6.0);
  }
  std::string kind() const override { return "two"; }

 private:
  std::size_t i_ = 0;
};

TEST(GaitBlur, SourceBlursColorOnlyAndIsDeterministic) {
  auto run = [] {
    GaitBlurSource s(std::make_unique<TwoFrames>(), GaitBlurSettings{});
    std::vector<Frame> out;
    while (auto f = s.next()) out.push_back(*f);
    return out;
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), 2u);
  EXPECT_LT(a[0].color(16, 8, 0), 200);   // t = 0: blurred
  EXPECT_GT(a[0].color(10, 8, 0), 0);
  EXPECT_EQ(a[1].color(16, 8, 0), 200);   // 1/6 s = a quarter period at 1.5 Hz: sharp
  EXPECT_EQ(a[0].depth.raw(5, 5), 1500);  // depth untouched
  for (int u = 0; u < 32; ++u) EXPECT_EQ(a[0].color(u, 8, 0), b[0].color(u, 8, 0));
  EXPECT_THROW(GaitBlurSource(std::make_unique<TwoFrames>(), GaitBlurSettings{GaitBlurSettings::Kind::kLinear, 0.0}),
               InvalidArgument);
}

}  // namespace
}  // namespace ifs
