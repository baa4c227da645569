// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The JSON a CLI test reads: a command's stdout, a run's run.json.
#pragma once

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.hpp"

namespace ifs::test {

/// The JSON `r` printed (expects it to have exited 0).
inline nlohmann::json json_of(const CliResult& r) {
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

/// OUT/run.json of a run.
inline nlohmann::json run_json(const std::filesystem::path& out) { return nlohmann::json::parse(slurp(out / "run.json")); }

}  // namespace ifs::test
