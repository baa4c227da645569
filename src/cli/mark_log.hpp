// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// MarkLog: lines typed on a file descriptor (`ifs record --marks`: stdin) while a recording
// runs, each a mark at the frame current then. Header-only (POSIX poll/read), so that the CLI
// tests can drive it through a pipe.
#pragma once

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <string>
#include <vector>

#include <ifs/eval/waypoints.hpp>

namespace ifs::cli {

class MarkLog {
 public:
  /// Reads lines from `fd` (not owned, never closed here).
  explicit MarkLog(int fd) : fd_(fd) {}

  /// Takes what has been typed since the last call, without waiting (poll with no timeout):
  /// each line ended meanwhile (Enter pressed; its text is ignored) logs a mark at
  /// `frame_index` and `timestamp_s`. At the end of the input (or a read error) it stops
  /// reading. Returns the marks this call logged.
  std::size_t poll(std::size_t frame_index, double timestamp_s) {
    std::size_t logged = 0;
    while (open_) {
      pollfd p{fd_, POLLIN, 0};
      const int ready = ::poll(&p, 1, 0);
      if (ready < 0 && errno == EINTR) continue;
      if (ready <= 0 || !(p.revents & (POLLIN | POLLHUP | POLLERR))) break;
      char buf[256];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        open_ = false;  // end of input: nothing more will be typed
        break;
      }
      for (ssize_t k = 0; k < n; ++k)
        if (buf[k] == '\n') marks_.push_back({frame_index, timestamp_s, std::nullopt}), ++logged;
    }
    return logged;
  }

  const std::vector<Mark>& marks() const noexcept { return marks_; }
  /// False once the input ended.
  bool open() const noexcept { return open_; }

 private:
  int fd_;
  bool open_ = true;
  std::vector<Mark> marks_;
};

}  // namespace ifs::cli
