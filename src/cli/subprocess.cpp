// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "subprocess.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <string>

namespace ifs::cli {

bool ChildResult::succeeded() const { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }

pid_t spawn_self(const std::vector<std::string>& args, const std::string& stdout_path, const std::string& stderr_path) {
  std::vector<std::string> store = args;
  std::string self = "/proc/self/exe";
  std::vector<char*> argv;
  argv.push_back(self.data());
  for (auto& s : store) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("ifs: fork failed");
  if (pid == 0) {
    for (const auto& [path, fd] : {std::pair{&stdout_path, STDOUT_FILENO}, std::pair{&stderr_path, STDERR_FILENO}}) {
      if (path->empty()) continue;
      const int f = ::open(path->c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (f >= 0) ::dup2(f, fd);
    }
    ::execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

namespace {
volatile sig_atomic_t g_caught = 0;
extern "C" void remember_signal(int s) { g_caught = s; }
}  // namespace

InterruptGuard::InterruptGuard() {
  g_caught = 0;
  struct sigaction sa {};
  sa.sa_handler = remember_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a waiting wait4 returns EINTR
  ::sigaction(SIGINT, &sa, &old_int_);
  ::sigaction(SIGTERM, &sa, &old_term_);
}

InterruptGuard::~InterruptGuard() {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
  g_caught = 0;  // (the owner has acted on it)
}

int InterruptGuard::caught() { return g_caught; }

void InterruptGuard::throw_if_caught() {
  if (const int s = g_caught) throw Interrupted{s};
}

void stop_child(pid_t pid, int signal) {
  ::kill(pid, signal);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
}

CommandFailed interrupted_by(int signal, const std::string& what) {
  return CommandFailed(128 + signal, "interrupted by " + signal_name(signal) + what);
}

std::string signal_name(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(signal);
}

ChildResult wait_child(pid_t pid, pid_t* which) {
  ChildResult r;
  pid_t got = -1;
  for (;;) {
    InterruptGuard::throw_if_caught();
    got = ::wait4(pid, &r.status, 0, &r.usage);
    if (got >= 0 || errno != EINTR) break;
  }
  if (got < 0) throw std::runtime_error("ifs: no child process to wait for");
  if (which) *which = got;
  return r;
}

ChildResult run_self(const std::vector<std::string>& args, const std::string& stdout_path,
                     const std::string& stderr_path) {
  return wait_child(spawn_self(args, stdout_path, stderr_path));
}

}  // namespace ifs::cli
