// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs info` shows the depth and color intrinsics and how color registration was decided;
// `ifs convert` keeps them (the .oni.json sidecar); a malformed sidecar is an error naming it.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.hpp"
#include "test_data.hpp"

namespace ifs::test {
namespace {

namespace fs = std::filesystem;


TEST(ColorRegistrationCli, InfoPrintsBothIntrinsicsAndTheDecision) {
  const CliResult r = run_ifs("info --last 0 " + q(data("7scenes-seq")), 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "depth K:      fx 585.00 fy 585.00 cx 320.00 cy 240.00\n")) << r.out;
  EXPECT_TRUE(has(r.out, "color K:      fx 525.00 fy 525.00 cx 320.00 cy 240.00\n")) << r.out;
  EXPECT_TRUE(has(r.out, "color:        not registered to depth, measured (edge agreement ")) << r.out;
}

TEST(ColorRegistrationCli, InfoJsonAndTheOption) {
  CliResult r = run_ifs("info --json --last 0 " + q(data("7scenes-seq")), 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["color_registered"], false);
  EXPECT_DOUBLE_EQ(j["depth_intrinsics"]["fx"].get<double>(), 585.0);
  EXPECT_DOUBLE_EQ(j["color_intrinsics"]["fx"].get<double>(), 525.0);
  EXPECT_GT(j["edge_agreement_unregistered"].get<double>(), j["edge_agreement_registered"].get<double>());

  r = run_ifs("info --json --last 0 --color-intrinsics registered " + q(data("7scenes-seq")), 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["color_registered"], true);
  EXPECT_EQ(j["color_registration"], "option (--color-intrinsics)");
  EXPECT_DOUBLE_EQ(j["color_intrinsics"]["fx"].get<double>(), 585.0);  // the depth camera's

  r = run_ifs("info --json --intrinsics 518,519,325.5,253.5 " + q(data("kinect-5-wide")), 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["color_registered"], true);
  EXPECT_EQ(j["color_registration"].get<std::string>().rfind("measured (", 0), 0u) << r.out;
}

TEST(ColorRegistrationCli, ConvertKeepsThemAndABadSidecarIsAnError) {
  const std::string oni = (scratch("colreg-convert") / "7s.oni").string();
  CliResult r = run_ifs("convert --last 4 " + q(data("7scenes-seq")) + " " + q(oni), 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(oni + ".json"));
  r = run_ifs("info --json " + q(oni), 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["color_registered"], false);
  EXPECT_DOUBLE_EQ(j["depth_intrinsics"]["cx"].get<double>(), 320.0);
  EXPECT_DOUBLE_EQ(j["color_intrinsics"]["fx"].get<double>(), 525.0);
  EXPECT_TRUE(has(j["color_registration"].get<std::string>(), "recorded in " + oni + ".json (measured (")) << r.out;

  {
    std::ofstream out(oni + ".json", std::ios::trunc);
    out << "{\"format\": \"ifs-oni-sidecar\", \"version\": 1}";
  }
  r = run_ifs("info " + q(oni), 120);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_TRUE(has(r.err, "ifs: error: " + oni + ".json: malformed ifs sidecar")) << r.err;
}

}  // namespace
}  // namespace ifs
