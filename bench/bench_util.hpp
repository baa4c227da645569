// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// What the plain benchmark programs share: a configuration run in a child process of its own
// (its JSON back through a pipe, its peak RSS and CPU time from wait4), the machine's
// description, and small statistics.
#pragma once

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace ifs::bench {

/// CPU time of the whole process (all its threads) [s].
inline double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

/// Runs `fn` (returning nlohmann::json) in a child process. The child's JSON comes back with
/// "peak_rss_mb" and "cpu_s" (user + system of the whole child) added; an exception in the
/// child comes back as a runtime_error naming `what`.
template <class Fn>
nlohmann::json run_in_child(const std::string& what, Fn&& fn) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fds[0]);
    std::string out;
    int code = 0;
    try {
      out = nlohmann::json(fn()).dump();
    } catch (const std::exception& e) {
      out = nlohmann::json{{"error", e.what()}}.dump();
      code = 1;
    }
    for (std::size_t done = 0; done < out.size();) {
      const ssize_t w = write(fds[1], out.data() + done, out.size() - done);
      if (w <= 0) break;
      done += std::size_t(w);
    }
    close(fds[1]);
    _exit(code);
  }
  close(fds[1]);
  std::string text;
  char buf[4096];
  for (ssize_t r; (r = read(fds[0], buf, sizeof buf)) > 0;) text.append(buf, std::size_t(r));
  close(fds[0]);
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  nlohmann::json j = text.empty() ? nlohmann::json{{"error", "child produced no output"}} : nlohmann::json::parse(text);
  if (j.contains("error")) throw std::runtime_error(what + ": " + j["error"].get<std::string>());
  j["peak_rss_mb"] = double(ru.ru_maxrss) / 1024.0;  // kilobytes on Linux
  j["cpu_s"] = double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
               1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  return j;
}

/// The text after the ':' of the first line of `file` that starts with `key` ("" when none).
inline std::string first_line_with(const char* file, const char* key) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) return line.substr(line.find(':') + 1);
  return "";
}

inline std::string loadavg() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

/// Threads, CPU model, memory and the load average now.
inline nlohmann::json machine_description() {
  return {{"hardware_threads", std::thread::hardware_concurrency()},
          {"cpu", first_line_with("/proc/cpuinfo", "model name")},
          {"memory", first_line_with("/proc/meminfo", "MemTotal")},
          {"loadavg_start", loadavg()}};
}

inline double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

/// The q-quantile (0..1) by the nearest rank: the smallest value with at least q of the
/// values at or below it.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t rank = std::size_t(std::ceil(std::clamp(q, 0.0, 1.0) * double(v.size())));
  return v[std::max<std::size_t>(rank, 1) - 1];
}

inline double rms(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / double(v.size()));
}

}  // namespace ifs::bench
