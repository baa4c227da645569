// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The depth-noise study on synthetic frames of known noise: a slanted wall from 0.8 to 4.5 m,
// depth drawn with the Kinect's axial model sigma(z) = 1.2 mm + 1.9 mm (z - 0.4)^2.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include <ifs/eval/depth_noise.hpp>
#include <ifs/registration/uncertainty.hpp>

namespace ifs {
namespace {

// 640x480, fx = fy = 585; the wall's depth 1/z = 0.736 + 1.254 y (y = (v - cy) / fy): 4.5 m at
// the top row, 0.8 m at the bottom. Noise: Gaussian with the model's sigma at the true depth.
Frame noisy_wall(std::uint64_t seed, const DepthNoiseModel& model, double outlier_share = 0.0) {
  PinholeIntrinsics k;
  k.fx = k.fy = 585.0, k.cx = 320.0, k.cy = 240.0, k.width = 640, k.height = 480;
  FramePixels px;
  px.color = Image<std::uint8_t>(640, 480, 3, 128);
  px.depth_m = Image<float>(640, 480, 1, 0.0f);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int v = 0; v < 480; ++v)
    for (int c = 0; c < 640; ++c) {
      const double z = 1.0 / (0.736 + 1.254 * (v - k.cy) / k.fy);
      double m = z + model.axial_sigma_m(z) * g(rng);
      if (u(rng) < outlier_share) m = 0.3 + 5.0 * u(rng);  // clutter off the wall
      px.depth_m(c, v) = float(m);
    }
  return make_owning_frame(std::move(px), ColorOrder::kRGB, 0.0, k, std::size_t(seed), 0.0);
}

const DepthNoiseBin* bin_at(const std::vector<DepthNoiseBin>& bins, double z) {
  for (const DepthNoiseBin& b : bins)
    if (std::abs(b.distance_m - z) < 1e-9) return &b;
  return nullptr;
}

TEST(DepthNoise, RecoversTheModelsSigmaAtOneTwoAndFourMetresWithinTenPercent) {
  const DepthNoiseModel model;
  DepthNoiseStudy study;
  for (std::uint64_t i = 1; i <= 8; ++i) ASSERT_TRUE(study.add(noisy_wall(i, model, 0.05)));
  EXPECT_EQ(study.planes(), 8u);
  const std::vector<DepthNoiseBin> bins = study.bins();
  for (double z : {1.0, 2.0, 4.0}) {
    const DepthNoiseBin* b = bin_at(bins, z);
    ASSERT_NE(b, nullptr) << z;
    const double truth = model.axial_sigma_m(z);
    std::printf("%.0f m: model %.2f mm, spatial %.2f mm (%zu samples), over time %.2f mm (%zu pixels)\n", z,
                truth * 1e3, b->spatial_sigma_m * 1e3, b->spatial_samples, b->temporal_sigma_m * 1e3, b->temporal_pixels);
    EXPECT_NEAR(b->spatial_sigma_m, truth, 0.10 * truth) << z << " m, " << b->spatial_samples << " samples";
    EXPECT_NEAR(b->temporal_sigma_m, truth, 0.10 * truth) << z << " m, " << b->temporal_pixels << " pixels";
  }
  // The fitted a + b z^2 against the model's 1.2 mm + 1.9 mm (z - 0.4)^2 between 1 and 4 m.
  const QuadraticNoise q = DepthNoiseStudy::fit_quadratic(study.bins());
  ASSERT_TRUE(q.valid());
  for (double z : {1.0, 2.0, 4.0}) EXPECT_NEAR(q.at(z), model.axial_sigma_m(z), 0.10 * model.axial_sigma_m(z)) << z;
}

TEST(DepthNoise, TwiceTheNoiseIsMeasuredTwice) {
  DepthNoiseModel loud;
  loud.base_m *= 2.0;
  loud.m_per_m2 *= 2.0;
  DepthNoiseStudy quiet_study, loud_study;
  for (std::uint64_t i = 1; i <= 4; ++i) {
    quiet_study.add(noisy_wall(i, DepthNoiseModel{}));
    loud_study.add(noisy_wall(i, loud));
  }
  const double a = bin_at(quiet_study.bins(), 2.0)->spatial_sigma_m, b = bin_at(loud_study.bins(), 2.0)->spatial_sigma_m;
  EXPECT_NEAR(b / a, 2.0, 0.2);
}

TEST(DepthNoise, AFrameWithoutAPlaneAddsNothing) {
  FramePixels px;
  px.color = Image<std::uint8_t>(64, 48, 3, 0);
  px.depth_m = Image<float>(64, 48, 1, 0.0f);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.5, 5.0);
  for (int v = 0; v < 48; ++v)
    for (int c = 0; c < 64; ++c) px.depth_m(c, v) = float(u(rng));  // no surface: depth at random
  PinholeIntrinsics k;
  k.fx = k.fy = 60.0, k.cx = 32.0, k.cy = 24.0;
  DepthNoiseStudy study;
  EXPECT_FALSE(study.add(make_owning_frame(std::move(px), ColorOrder::kRGB, 0.0, k, 0, 0.0)));
  EXPECT_EQ(study.frames(), 1u);
  EXPECT_EQ(study.planes(), 0u);
  EXPECT_TRUE(study.bins().empty());
}

}  // namespace
}  // namespace ifs
