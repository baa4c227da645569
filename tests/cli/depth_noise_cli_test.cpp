// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs depth-noise` on the real Kinect v1 recording (a static view, 12 frames) and on bad input.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.hpp"
#include "test_data.hpp"

namespace ifs::test {
namespace {

namespace fs = std::filesystem;

TEST(DepthNoiseCli, AStaticKinectViewGivesTheSpreadOverTimeAgainstDistance) {
  const fs::path out = scratch("dn");
  const CliResult r = run_ifs("depth-noise " + q(data("oni/kinect-v1-12frames.oni")) + " --out " + q(out), 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"depth_noise.csv", "depth_noise.json", "depth_noise.svg"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "depth_noise.json"));
  EXPECT_EQ(j["frames"], 12);
  // The recording's surface is 3.5-4.5 m away; the Kinect's axial sigma there is 20-35 mm
  // (1.2 mm + 1.9 mm (z - 0.4)^2): the pixels' spread over the 12 frames is of that order.
  int bins = 0;
  for (const auto& b : j["bins"]) {
    if (b["temporal_sigma_m"].is_null() || b["temporal_pixels"].get<int>() < 1000) continue;
    const double z = b["distance_m"], s = b["temporal_sigma_m"];
    EXPECT_GT(s, 0.5 * (0.0012 + 0.0019 * (z - 0.4) * (z - 0.4))) << z;
    EXPECT_LT(s, 2.0 * (0.0012 + 0.0019 * (z - 0.4) * (z - 0.4))) << z;
    ++bins;
  }
  EXPECT_GE(bins, 3);
  EXPECT_NE(slurp(out / "depth_noise.svg").find("<svg"), std::string::npos);
}

TEST(DepthNoiseCli, ARangeThatSelectsNothingIsAnErrorNamingTheInput) {
  const CliResult r =
      run_ifs("depth-noise " + q(data("oni/kinect-v1-12frames.oni")) + " --first 50 --out " + q(scratch("dn")), 60);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("kinect-v1-12frames.oni"), std::string::npos) << r.err;
  EXPECT_EQ(run_ifs("depth-noise --help", 30).exit_code, 0);
}

}  // namespace
}  // namespace ifs::test
