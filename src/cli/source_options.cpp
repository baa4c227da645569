// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "source_options.hpp"

#include <unistd.h>

#include <cstdio>

#include <CLI/CLI.hpp>

#include <ifs/core/error.hpp>
#include <ifs/opencv/depth_filters.hpp>

#include "checks.hpp"


namespace ifs::cli {

void add_source_options(CLI::App& cmd, SourceOptions& o) {
  cmd.add_option("--first", o.first, "First frame to use (0-based position in the sequence)")
      ->check(whole())
      ->group("Input");
  cmd.add_option("--last", o.last, "Last frame to use (0-based position, inclusive)")->check(whole())->group("Input");
  cmd.add_option("--stride", o.stride, "Use every k-th frame (imitates a faster-moving sensor)")
      ->check(whole(1, 1e9))
      ->group("Input");
  cmd.add_option("--min-depth", o.min_depth_m, "Ignore depth nearer than this [m]")
      ->check(non_negative(1000.0))
      ->group("Input");
  cmd.add_option("--max-depth", o.max_depth_m, "Ignore depth farther than this [m]")
      ->check(positive(1000.0))
      ->group("Input");
  cmd.add_option("--fps", o.fps, "Frame rate for data sets without timestamps (7-Scenes: 30)")
      ->check(in_range(0.001, 10000.0))
      ->group("Input");
  cmd.add_option("--intrinsics", o.intrinsics,
                 "Camera intrinsics: 'fx,fy,cx,cy', a TUM camera name (fr1, fr2, fr3) or a file "
                 "holding fx fy cx cy")
      ->group("Input");
  cmd.add_option("--color-intrinsics", o.color_intrinsics,
                 "Color camera 'fx,fy,cx,cy' when color is not registered to depth, or 'registered' "
                 "(default: measured on 5 frames of a folder, see ifs info; an .oni: its .oni.json sidecar)")
      ->group("Input");
  cmd.add_option("--depth-scale", o.depth_scale, "Raw depth units per metre (TUM: 5000, mm: 1000)")
      ->check(positive(1e9))
      ->group("Input");
  auto bare = [](DepthFilterKind k) {
    DepthFilterSettings s;
    s.kind = k;
    return depth_filter_spec(s);
  };
  cmd.add_option("--depth-filter", o.depth_filter,
                 "Depth filter (holes stay holes): none | median[:K] | bilateral[:D,SIGMA_DEPTH_M,SIGMA_SPACE_PX]; "
                 "K and D odd 3..15, sigmas > 0 (bare median = " + bare(DepthFilterKind::kMedian) +
                     ", bilateral = " + bare(DepthFilterKind::kBilateral) + ")")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& spec) {
            try {
              parse_depth_filter_spec(spec);
            } catch (const InvalidArgument& e) {
              return std::string(e.what());
            }
            return std::string();
          },
          "SPEC"))
      ->group("Input");
  cmd.add_option("--gait-blur", o.gait_blur,
                 "Synthetic gait motion blur on color: sharp at the roll inflection points, most blurred "
                 "midway. Without a value: 1.5 Hz, 40 px; or FREQ_HZ,MAX_BLUR_PX")
      ->expected(0, 1)
      ->group("Input");
}

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, std::optional<std::size_t> total)
    : label_(std::move(label)), total_(total), enabled_(stderr_is_terminal()) {}

void Progress::update(std::size_t done) {
  if (!enabled_ || done == last_drawn_) return;
  last_drawn_ = done;
  if (total_ && *total_ > 0) {
    const int width = 30;
    const std::size_t t = *total_;
    const int filled = int(width * std::min(done, t) / t);
    std::fprintf(stderr, "\r%s [%.*s%*s] %zu/%zu", label_.c_str(), filled, "==============================",
                 width - filled, "", done, t);
  } else {
    std::fprintf(stderr, "\r%s %zu", label_.c_str(), done);
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (enabled_ && !finished_ && last_drawn_ != static_cast<std::size_t>(-1)) std::fputc('\n', stderr);
  finished_ = true;
}

Progress::~Progress() { finish(); }

}  // namespace ifs::cli
