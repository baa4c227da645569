// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs convert INPUT OUT.oni` and `ifs record OUT.oni`.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <ifs/core/error.hpp>
#ifdef IFS_HAVE_OPENNI2
#include <ifs/openni2/oni.hpp>
#endif

#include "checks.hpp"
#include "commands.hpp"
#include "source_options.hpp"
#include "subprocess.hpp"

namespace ifs::cli {

namespace {

struct ConvertArgs {
  std::string input;
  std::string output;
  SourceOptions source;
  int jpeg_quality = OniWriteOptions{}.jpeg_quality;
  bool raw_depth = false;
};

#ifndef IFS_HAVE_OPENNI2
[[noreturn]] void no_openni2(const std::string& what) {
  throw std::runtime_error(what + ": this ifs was built without OpenNI2 (install libopenni2-dev and rebuild)");
}
#endif

void run_convert(const ConvertArgs& a) {
  if (a.output.size() < 4 || a.output.substr(a.output.size() - 4) != ".oni")
    throw InvalidArgument("output '" + a.output + "' must end in .oni");
#ifdef IFS_HAVE_OPENNI2
  std::unique_ptr<FrameSource> src = open_input(a.input, a.source);
  Progress progress("converting", src->size());
  OniWriteOptions wo;
  wo.jpeg_quality = a.jpeg_quality;
  wo.compress_depth = !a.raw_depth;
  // SIGINT / SIGTERM stop the conversion at the next frame: write_oni removes its .partial files
  // and the target is not touched.
  const InterruptGuard guard;
  std::size_t n = 0, done = 0;
  try {
    n = write_oni(*src, a.output, wo, [&](std::size_t i, std::optional<std::size_t>) {
      done = i;
      InterruptGuard::throw_if_caught();
      progress.update(i);
    });
  } catch (const Interrupted& i) {
    progress.finish();
    throw interrupted_by(i.signal, " after " + std::to_string(done) + " frames: " + a.output + " not written");
  }
  progress.finish();
  std::printf("wrote %zu frames to %s (intrinsics and color registration in %s.json)\n", n, a.output.c_str(),
              a.output.c_str());
#else
  no_openni2("ifs convert");
#endif
}

struct RecordArgs {
  std::string output;
  std::size_t frames = 300;
};

void run_record(const RecordArgs& a) {
#ifdef IFS_HAVE_OPENNI2
  const std::size_t n = record_oni(a.output, a.frames);
  std::printf("recorded %zu frames to %s\n", n, a.output.c_str());
#else
  no_openni2("ifs record");
#endif
}

}  // namespace

void add_convert_command(CLI::App& app) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand("convert", "Convert any readable recording into an .oni file OpenNI2 plays back");
  cmd->add_option("INPUT", args->input, "Data-set folder or .oni file")->required();
  cmd->add_option("OUTPUT", args->output, "The .oni file to write")->required();
  cmd->add_option("--jpeg-quality", args->jpeg_quality, "JPEG quality of the color stream (0: uncompressed RGB)")
      ->check(whole(0, 100));
  cmd->add_flag("--raw-depth", args->raw_depth, "Store depth uncompressed instead of OpenNI's 16zT codec");
  add_source_options(*cmd, args->source);
  cmd->callback([args] { run_convert(*args); });
}

void add_record_command(CLI::App& app) {
  auto args = std::make_shared<RecordArgs>();
  CLI::App* cmd = app.add_subcommand("record", "Record a live OpenNI2 device (Kinect) to an .oni file");
  cmd->add_option("OUTPUT", args->output, "The .oni file to write")->required();
  cmd->add_option("--frames", args->frames, "Frames to record (0: until interrupted)")->check(whole());
  cmd->callback([args] { run_record(*args); });
}

}  // namespace ifs::cli
