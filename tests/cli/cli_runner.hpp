// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Runs the ifs binary for CLI tests and captures its exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_data.hpp"

namespace ifs::test {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `ifs ARGS` (ARGS is shell-quoted by the caller) with a timeout so a hang fails the test;
/// `env` (e.g. "NAME=value", shell-quoted by the caller) is set for it.
inline CliResult run_ifs(const std::string& args, int timeout_s = 600, const std::string& env = "") {
  static int counter = 0;
  const auto dir = std::filesystem::path(IFS_TEST_BINARY_DIR) / "cli-output";
  std::filesystem::create_directories(dir);
  const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const auto out = dir / (tag + ".out"), err = dir / (tag + ".err");
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") + "timeout " + std::to_string(timeout_s) + " '" +
                          std::string(IFS_CLI_PATH) + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// Single-quotes a path for the shell.
inline std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

}  // namespace ifs::test
