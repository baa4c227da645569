// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs run --correspondence klt --klt-mode chain|direct` on the real 7-Scenes sequence.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_json.hpp"
#include "cli/cli_runner.hpp"
#include "opencv/folder_fixtures.hpp"

namespace ifs::test {
namespace {

namespace fs = std::filesystem;

// KLT chained through the IFS window on the first 300 frames: one segment, and an ATE bound
// with margin over the measured figure (measured: 0.0305 m, 49 keyframes, 1 segment; direct
// KLT, origin -> candidate across the window, on the same frames: 0.0499 m, 42 keyframes).
TEST(KltCli, ChainUnderIfsOnTheFirst300FramesOf7Scenes) {
  const fs::path out = scratch("klt-chain-ifs-300");
  const CliResult r = run_ifs("run " + q(data("7scenes-seq")) +
                              " --last 299 --no-map --correspondence klt --klt-mode chain --out " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = run_json(out);
  EXPECT_EQ(j["parameters"]["klt_mode"], "chain");
  EXPECT_EQ(j["counts"]["frames"], 300);
  EXPECT_EQ(j["counts"]["segments"], 1);
  ASSERT_TRUE(j.contains("ate"));
  const double ate = j["ate"]["rmse_m"];
  RecordProperty("ate_rmse_m", std::to_string(ate));
  EXPECT_LT(ate, 0.045);
}

TEST(KltCli, ModesAreSelectableAndABadOneIsRejected) {
  // Consecutive: chain length 1, so chain and direct give the same trajectory.
  std::string traj[2];
  const char* modes[2] = {"chain", "direct"};
  for (int i = 0; i < 2; ++i) {
    const fs::path out = scratch(std::string("klt-consecutive-") + modes[i]);
    const CliResult r = run_ifs("run " + q(data("7scenes-seq")) + " --last 29 --no-map --selector consecutive " +
                                "--correspondence klt --klt-mode " + modes[i] + " --out " + q(out));
    ASSERT_EQ(r.exit_code, 0) << modes[i] << ": " << r.err;
    EXPECT_EQ(run_json(out)["parameters"]["klt_mode"], modes[i]);
    traj[i] = slurp(out / "odometry.tum");  // the front-end's (the back-end registers keyframes afresh)
  }
  EXPECT_FALSE(traj[0].empty());
  EXPECT_EQ(traj[0], traj[1]);

  const CliResult bad = run_ifs("run " + q(data("7scenes-seq")) + " --correspondence klt --klt-mode pyramid --out " +
                                q(scratch("klt-bad-mode")));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--klt-mode 'pyramid': expected chain or direct"), std::string::npos) << bad.err;

  const CliResult help = run_ifs("run --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--klt-mode"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace ifs::test
