// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// open_input: an .oni recording or a data-set folder, with the decorators a SourceConfig asks for.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <sstream>
#include <vector>

#include <ifs/core/error.hpp>
#include <ifs/odometry/odometry.hpp>
#include <ifs/opencv/depth_filters.hpp>
#include <ifs/opencv/folder_sources.hpp>
#include <ifs/pipeline/decorators.hpp>
#include <ifs/sim/gait_blur.hpp>
#ifdef IFS_HAVE_OPENNI2
#include <ifs/openni2/oni.hpp>
#endif

namespace ifs {

namespace fs = std::filesystem;

namespace {

// The value of `option` (--intrinsics, --color-intrinsics): the error names the option given.
std::optional<PinholeIntrinsics> parse_intrinsics(const std::string& s, const char* option) {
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
    throw InvalidArgument(std::string(option) + " '" + excerpt(s) +
                          "': expected fx,fy,cx,cy, a TUM camera name or a file with 4 numbers");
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

std::unique_ptr<FrameSource> open_input(const std::string& input, const SourceConfig& o) {
  std::error_code ec;
  const auto st = fs::status(input, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) throw InputError(input, "cannot access: " + ec.message());
  if (ec || !fs::exists(st)) throw InputError(input, "no such file or folder");

  std::unique_ptr<FrameSource> src;
  if (fs::is_directory(st)) {
    FolderOptions fo;
    fo.intrinsics = parse_intrinsics(o.intrinsics, "--intrinsics");
    fo.fps = o.fps;
    fo.depth_scale = o.depth_scale;
    if (o.color_intrinsics == "registered")
      fo.color_intrinsics = PinholeIntrinsics{};
    else if (!o.color_intrinsics.empty())
      fo.color_intrinsics = parse_intrinsics(o.color_intrinsics, "--color-intrinsics");
    src = open_folder(input, fo);
  } else if (has_extension(input, ".oni")) {
    // (a FIFO or a device would block OpenNI2's reader, or feed it forever)
    if (!fs::is_regular_file(st)) throw InputError(input, "not a regular file (an .oni recording is a file)");
#ifdef IFS_HAVE_OPENNI2
    OniOptions oo;
    oo.intrinsics = parse_intrinsics(o.intrinsics, "--intrinsics");
    if (o.color_intrinsics == "registered")
      oo.color_intrinsics = PinholeIntrinsics{};
    else if (!o.color_intrinsics.empty())
      oo.color_intrinsics = parse_intrinsics(o.color_intrinsics, "--color-intrinsics");
    src = open_oni(input, oo);
#else
    throw InputError(input, "this ifs was built without OpenNI2, so it cannot read .oni files");
#endif
  } else {
    throw InputError(input, "not a data-set folder or an .oni file");
  }

  if (o.first != 0 || o.last || o.stride != 1) {
    // A range that selects nothing is a mistake to name, not an empty run.
    if (const std::optional<std::size_t> n = src->size(); n && o.first >= *n)
      throw InputError(input, "--first " + std::to_string(o.first) + " is past the last frame: it has " + std::to_string(*n) +
                                  " frames (0 to " + std::to_string(*n == 0 ? 0 : *n - 1) + ")");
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
  if (const DepthFilterSettings f = parse_depth_filter_spec(o.depth_filter); f.kind != DepthFilterKind::kNone)
    src = std::make_unique<DepthFilterSource>(std::move(src), f);
  if (o.min_depth_m || o.max_depth_m) {
    src = std::make_unique<DepthRangeSource>(std::move(src), o.min_depth_m.value_or(0.0),
                                             o.max_depth_m.value_or(std::numeric_limits<double>::max()));
  }
  return src;
}

}  // namespace ifs
