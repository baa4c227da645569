// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "source_options.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include <CLI/CLI.hpp>

#include <ifs/core/decorators.hpp>
#include <ifs/core/error.hpp>
#include <ifs/core/gait_blur.hpp>
#include <ifs/opencv/depth_filters.hpp>
#include <ifs/opencv/folder_sources.hpp>
#ifdef IFS_HAVE_OPENNI2
#include <ifs/openni2/oni.hpp>
#endif

namespace ifs::cli {

namespace fs = std::filesystem;

void add_source_options(CLI::App& cmd, SourceOptions& o) {
  cmd.add_option("--first", o.first, "First frame to use (0-based position in the sequence)")
      ->group("Input");
  cmd.add_option("--last", o.last, "Last frame to use (0-based position, inclusive)")->group("Input");
  cmd.add_option("--stride", o.stride, "Use every k-th frame (imitates a faster-moving sensor)")
      ->check(CLI::PositiveNumber)
      ->group("Input");
  cmd.add_option("--min-depth", o.min_depth_m, "Ignore depth nearer than this [m]")
      ->check(CLI::NonNegativeNumber)
      ->group("Input");
  cmd.add_option("--max-depth", o.max_depth_m, "Ignore depth farther than this [m]")
      ->check(CLI::PositiveNumber)
      ->group("Input");
  cmd.add_option("--fps", o.fps, "Frame rate for data sets without timestamps (7-Scenes: 30)")
      ->check(CLI::PositiveNumber)
      ->group("Input");
  cmd.add_option("--intrinsics", o.intrinsics,
                 "Camera intrinsics: 'fx,fy,cx,cy', a TUM camera name (fr1, fr2, fr3) or a file "
                 "holding fx fy cx cy")
      ->group("Input");
  cmd.add_option("--color-intrinsics", o.color_intrinsics,
                 "Color camera 'fx,fy,cx,cy' when color is not registered to depth (7-Scenes default: "
                 "525,525,320,240), or 'registered'")
      ->group("Input");
  cmd.add_option("--depth-scale", o.depth_scale, "Raw depth units per metre (TUM: 5000, mm: 1000)")
      ->check(CLI::PositiveNumber)
      ->group("Input");
  cmd.add_option("--depth-filter", o.depth_filter, "Depth filter: none | median | bilateral (holes stay holes)")
      ->capture_default_str()
      ->group("Input");
  cmd.add_option("--gait-blur", o.gait_blur,
                 "Synthetic gait motion blur on color: sharp at the roll inflection points, most blurred "
                 "midway. Without a value: 1.5 Hz, 40 px; or FREQ_HZ,MAX_BLUR_PX")
      ->expected(0, 1)
      ->group("Input");
}

namespace {

std::optional<PinholeIntrinsics> parse_intrinsics(const std::string& s) {
  if (s.empty()) return std::nullopt;
  if (auto k = tum_intrinsics(s)) return k;
  std::string text = s;
  if (fs::is_regular_file(s)) {
    std::ifstream in(s);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  for (char& c : text)
    if (c == ',') c = ' ';
  std::istringstream in(text);
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  if (!in.eof() || v.size() != 4)
    throw InvalidArgument("--intrinsics '" + s + "': expected fx,fy,cx,cy, a TUM camera name or a file with 4 numbers");
  PinholeIntrinsics k;
  k.fx = v[0];
  k.fy = v[1];
  k.cx = v[2];
  k.cy = v[3];
  return k;  // width and height come from the images
}

bool has_extension(const std::string& path, const std::string& ext) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e == ext;
}

}  // namespace

std::unique_ptr<FrameSource> open_input(const std::string& input, const SourceOptions& o) {
  std::error_code ec;
  const auto st = fs::status(input, ec);
  if (ec || !fs::exists(st)) throw InputError(input, "no such file or folder");

  std::unique_ptr<FrameSource> src;
  if (fs::is_directory(st)) {
    FolderOptions fo;
    fo.intrinsics = parse_intrinsics(o.intrinsics);
    fo.fps = o.fps;
    fo.depth_scale = o.depth_scale;
    if (o.color_intrinsics == "registered")
      fo.color_intrinsics = PinholeIntrinsics{};
    else if (!o.color_intrinsics.empty())
      fo.color_intrinsics = parse_intrinsics(o.color_intrinsics);
    src = open_folder(input, fo);
  } else if (has_extension(input, ".oni")) {
#ifdef IFS_HAVE_OPENNI2
    OniOptions oo;
    oo.intrinsics = parse_intrinsics(o.intrinsics);
    src = open_oni(input, oo);
#else
    throw InputError(input, "this ifs was built without OpenNI2, so it cannot read .oni files");
#endif
  } else {
    throw InputError(input, "not a data-set folder or an .oni file");
  }

  if (o.first != 0 || o.last || o.stride != 1) {
    RangeOptions r;
    r.first = o.first;
    r.last = o.last.value_or(std::numeric_limits<std::size_t>::max());
    r.stride = o.stride;
    src = std::make_unique<RangeSource>(std::move(src), r);
  }
  if (o.gait_blur) {
    GaitBlurSettings g;
    if (!o.gait_blur->empty()) {
      std::string t = *o.gait_blur;
      for (char& c : t)
        if (c == ',') c = ' ';
      std::istringstream in(t);
      if (!(in >> g.frequency_hz >> g.max_blur_px) || !(in >> std::ws).eof())
        throw InvalidArgument("--gait-blur '" + *o.gait_blur + "': expected FREQ_HZ,MAX_BLUR_PX (e.g. 1,24)");
    }
    src = std::make_unique<GaitBlurSource>(std::move(src), g);
  }
  if (o.depth_filter != "none") {
    DepthFilterSettings f;
    f.kind = parse_depth_filter(o.depth_filter);
    src = std::make_unique<DepthFilterSource>(std::move(src), f);
  }
  if (o.min_depth_m || o.max_depth_m) {
    src = std::make_unique<DepthRangeSource>(std::move(src), o.min_depth_m.value_or(0.0),
                                             o.max_depth_m.value_or(std::numeric_limits<double>::max()));
  }
  return src;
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
