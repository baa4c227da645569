// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The input options every frame-reading subcommand shares, and opening INPUT by what it is.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include <ifs/odometry/odometry.hpp>
#include <ifs/pipeline/config.hpp>

namespace CLI {
class App;
}

namespace ifs::cli {

/// The input options (the library's SourceConfig).
using SourceOptions = SourceConfig;

/// Adds --first --last --stride --min-depth --max-depth --fps --intrinsics --depth-scale --gait-blur.
void add_source_options(CLI::App& cmd, SourceOptions& o);

/// True when stderr is a terminal (progress bars are only drawn there).
bool stderr_is_terminal();

/// A one-line progress bar on stderr, drawn only on a terminal.
class Progress {
 public:
  Progress(std::string label, std::optional<std::size_t> total);
  void update(std::size_t done);
  void finish();
  ~Progress();

 private:
  std::string label_;
  std::optional<std::size_t> total_;
  bool enabled_;
  bool finished_ = false;
  std::size_t last_drawn_ = static_cast<std::size_t>(-1);
};

}  // namespace ifs::cli
