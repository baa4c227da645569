// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Running this ifs binary again as a child process (compare and demo give every run a clean
// process of its own).
#pragma once

#include <signal.h>
#include <sys/resource.h>
#include <sys/types.h>

#include <string>
#include <vector>

#include "commands.hpp"

namespace ifs::cli {

struct ChildResult {
  int status = 0;  ///< as waitpid reports it
  rusage usage{};  ///< the child's own resource use (CPU time, peak RSS)
  bool succeeded() const;
};

/// Runs `/proc/self/exe ARGS...` and waits for it. stdout / stderr go to the given files, or
/// stay the parent's when a path is empty. Throws std::runtime_error when fork fails.
ChildResult run_self(const std::vector<std::string>& args, const std::string& stdout_path = "",
                     const std::string& stderr_path = "");

/// Starts `/proc/self/exe ARGS...` as run_self does, without waiting: its process id.
pid_t spawn_self(const std::vector<std::string>& args, const std::string& stdout_path = "",
                 const std::string& stderr_path = "");

/// Waits for any child spawn_self started (pid set), or for `pid`: which one ended, and how.
/// Throws std::runtime_error when there is none to wait for, and Interrupted when a signal an
/// InterruptGuard watches arrives meanwhile.
ChildResult wait_child(pid_t pid, pid_t* which = nullptr);

/// SIGINT or SIGTERM arrived while an InterruptGuard was watching.
struct Interrupted {
  int signal;
};

/// While alive, SIGINT and SIGTERM are caught (and remembered) instead of ending the process,
/// so that the owner can stop its children first; the previous handlers come back after.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  /// The signal caught, 0 for none.
  static int caught();
  /// Throws Interrupted when a signal was caught: for loops that check between steps.
  static void throw_if_caught();

 private:
  struct sigaction old_int_ {}, old_term_{};
};

/// The signal's name ("SIGTERM"), or its number.
std::string signal_name(int signal);

/// Sends `signal` to the child `pid` and waits for it to end.
void stop_child(pid_t pid, int signal);

/// The error a command ends with when `signal` stopped it: exit 128 + the signal, the message
/// "interrupted by SIGNAME" followed by `what` (" after 120 frames: nothing written").
CommandFailed interrupted_by(int signal, const std::string& what);

}  // namespace ifs::cli
