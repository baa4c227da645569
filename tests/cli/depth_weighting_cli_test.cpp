// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `--depth-filter SPEC` and `--depth-weighted` from the command line: the spec reaches the
// filter (run.json records the parameters applied, and other parameters give other poses),
// a bad spec is a usage error naming the option and the ranges, and the weighting reaches the
// dense estimators.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_json.hpp"
#include "cli/cli_runner.hpp"

namespace ifs::test {
namespace {

namespace fs = std::filesystem;


// Five 7-Scenes frames, consecutive keyframes, point-to-point ICP: each step is the dense
// registration of two filtered depth frames, so the filter's parameters show in the poses.
CliResult run_icp(const std::string& extra, const fs::path& out) {
  return run_ifs("run " + q(data("7scenes-seq")) + " --last 4 --selector consecutive --estimator icp --no-map --threads 1 " +
                     extra + " --out " + q(out),
                 120);
}

TEST(DepthWeightingCli, TheFilterSpecReachesTheFilterAndTheRecord) {
  const fs::path a = scratch("dw-bilateral-a"), b = scratch("dw-bilateral-b"), m = scratch("dw-median");
  CliResult r = run_icp("--depth-filter bilateral:5,0.02,1.5", a);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(run_json(a)["parameters"]["depth_filter"], "bilateral:5,0.02,1.5");
  r = run_icp("--depth-filter bilateral:5,0.002,1.5", b);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(run_json(b)["parameters"]["depth_filter"], "bilateral:5,0.002,1.5");
  // Another depth sigma filters the depth otherwise, and ICP registers other clouds.
  EXPECT_NE(slurp(a / "trajectory.tum"), slurp(b / "trajectory.tum"));
  // A bare name is recorded with the defaults it stands for.
  r = run_icp("--depth-filter median", m);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(run_json(m)["parameters"]["depth_filter"], "median:5");
}

TEST(DepthWeightingCli, ABadFilterSpecIsAUsageErrorNamingTheOptionAndTheRanges) {
  for (const char* spec : {"median:4", "bilateral:5,0,1.5", "bilateral:5,0.02,1.5,1", "box:3"}) {
    const fs::path out = scratch("dw-bad");
    const CliResult r = run_icp(std::string("--depth-filter ") + spec, out);
    EXPECT_EQ(r.exit_code, 2) << spec << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("ifs: error: --depth-filter", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(std::string("'") + spec + "'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("3..15"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "run.json")) << spec;
  }
}

TEST(DepthWeightingCli, DepthWeightedReachesTheDenseEstimator) {
  const fs::path plain = scratch("dw-plain"), weighted = scratch("dw-weighted");
  ASSERT_EQ(run_icp("", plain).exit_code, 0);
  const CliResult r = run_icp("--depth-weighted", weighted);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(run_json(weighted)["parameters"]["depth_weighted"], true);
  EXPECT_EQ(run_json(plain)["parameters"]["depth_weighted"], false);
  // ICP alone: nothing but the dense estimator's pair weights can move the poses.
  EXPECT_NE(slurp(plain / "trajectory.tum"), slurp(weighted / "trajectory.tum"));
}

}  // namespace
}  // namespace ifs::test
