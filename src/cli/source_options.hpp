// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The input options every frame-reading subcommand shares, and opening INPUT by what it is.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include <ifs/core/frame_source.hpp>

namespace CLI {
class App;
}

namespace ifs::cli {

struct SourceOptions {
  std::size_t first = 0;
  std::optional<std::size_t> last;
  std::size_t stride = 1;
  std::optional<double> min_depth_m;
  std::optional<double> max_depth_m;
  std::optional<double> fps;
  std::string intrinsics;  ///< "fx,fy,cx,cy", a TUM name (fr1|fr2|fr3) or a file
  std::optional<double> depth_scale;
  std::string color_intrinsics;  ///< "fx,fy,cx,cy" of an unregistered color camera, or "registered"
  std::optional<std::string> gait_blur;
  std::string depth_filter = "none";  ///< none | median | bilateral  ///< set: apply gait blur; "" defaults or "FREQ_HZ,MAX_BLUR_PX"
};

/// Adds --first --last --stride --min-depth --max-depth --fps --intrinsics --depth-scale --gait-blur.
void add_source_options(CLI::App& cmd, SourceOptions& o);

/// Opens INPUT (an .oni file or a data-set folder, recognised by its contents) with the
/// decorators the options ask for. Throws InputError naming INPUT when it is of no known kind.
std::unique_ptr<FrameSource> open_input(const std::string& input, const SourceOptions& o);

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
