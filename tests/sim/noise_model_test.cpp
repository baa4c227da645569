// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// One depth-noise model: the synthetic hallway's sensor draws its depth noise from the same
// DepthNoiseModel that RANSAC, the ICP family and the TSDF assume, so the registration's
// weights and information matrices describe the frames they are given.
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include <ifs/core/depth_noise_model.hpp>
#include <ifs/mapping/tsdf.hpp>
#include <ifs/registration/icp_settings.hpp>
#include <ifs/registration/ransac.hpp>
#include <ifs/sim/hallway.hpp>

namespace ifs::hallway {
namespace {

// The spread of the renderer's depth at a true depth z, with the quantisation off so that the
// noise alone is measured.
double rendered_sigma(const KinectModel& sensor, double z) {
  const HallwayRenderer r(HallwaySpec{}, sensor, 3);
  double sum = 0.0, sum2 = 0.0;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const double e = r.sensor_z(z, std::uint64_t(i)) - z;
    sum += e, sum2 += e * e;
  }
  const double mean = sum / n;
  return std::sqrt(sum2 / n - mean * mean);
}

TEST(OneDepthNoiseModel, EverySourceOfSigmaIsTheLibrarysModel) {
  const DepthNoiseModel model;
  EXPECT_EQ(KinectModel{}.noise, model);
  EXPECT_EQ(IcpSettings{}.depth_noise, model);
  EXPECT_EQ(RansacSettings{}.noise, model);
  EXPECT_EQ(TsdfSettings{}.noise, model);
}

TEST(OneDepthNoiseModel, TheHallwaySensorDrawsTheModelsSigma) {
  KinectModel sensor;
  sensor.disparity_constant = 0.0;
  for (double z : {1.0, 2.0, 4.0})
    EXPECT_NEAR(rendered_sigma(sensor, z), DepthNoiseModel{}.axial_sigma_m(z), 0.03 * DepthNoiseModel{}.axial_sigma_m(z)) << z;
  // A sensor with other coefficients (the `noisy` variant doubles them) draws its own model's.
  sensor.noise.base_m *= 2.0;
  sensor.noise.m_per_m2 *= 3.0;
  sensor.noise.offset_m = 0.6;
  const DepthNoiseModel m = sensor.noise;
  EXPECT_EQ(m.m_per_m2, 3.0 * DepthNoiseModel{}.m_per_m2);
  for (double z : {1.0, 3.0}) EXPECT_NEAR(rendered_sigma(sensor, z), m.axial_sigma_m(z), 0.03 * m.axial_sigma_m(z)) << z;
}

}  // namespace
}  // namespace ifs::hallway
