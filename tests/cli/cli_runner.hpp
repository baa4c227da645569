// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Runs the ifs binary for CLI tests and captures its exit code, stdout and stderr.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_data.hpp"
#include "test_util.hpp"

namespace ifs::test {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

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

/// Starts `ifs ARGS...` without waiting (stderr to `err`, stdout to /dev/null): its process id.
inline pid_t spawn_ifs(const std::vector<std::string>& args, const std::filesystem::path& err) {
  std::vector<std::string> store = args;
  std::vector<char*> argv;
  std::string cli = IFS_CLI_PATH;
  argv.push_back(cli.data());
  for (auto& s : store) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen(err.c_str(), "w", stderr) || !std::freopen("/dev/null", "w", stdout)) _exit(126);
    ::execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

/// Waits up to `timeout_s` for `pid` to end: its exit status (128 + signal when killed), or -1
/// when it is still running then (it is killed).
inline int wait_for_exit(pid_t pid, double timeout_s) {
  int status = 0;
  for (int i = 0; i < int(timeout_s * 20); ++i) {
    const pid_t got = ::waitpid(pid, &status, WNOHANG);
    if (got == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    ::usleep(50000);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

/// Single-quotes a path for the shell.
inline std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

/// Debian's Chromium (or another Chrome) for rendering reports headless; "" when none is installed.
inline std::string chromium_path() {
  for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (std::filesystem::exists(c)) return c;
  return "";
}

/// `page` rendered by headless Chromium (scripts run): the DOM it ends with, or "" when the
/// browser failed. A profile of its own in `scratch_dir`, no /dev/shm (small in containers).
inline std::string rendered_dom(const std::filesystem::path& page, const std::filesystem::path& scratch_dir) {
  const std::string browser = chromium_path();
  if (browser.empty()) return "";
  const auto dom = scratch_dir / "rendered-dom.html";
  const std::string cmd = "timeout 120 " + browser +
                          " --headless --no-sandbox --disable-gpu --disable-background-networking "
                          "--disable-dev-shm-usage --user-data-dir=" + q(scratch_dir / "chromium-profile") +
                          " --dump-dom " + q("file://" + std::filesystem::absolute(page).string()) + " > " + q(dom) +
                          " 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) return "";
  return slurp(dom);
}

/// How often `what` occurs in `text`.
inline std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

}  // namespace ifs::test
