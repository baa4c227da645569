// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs convert INPUT OUT.oni` and `ifs record OUT.oni`.
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <ifs/core/error.hpp>
#include <ifs/io/marks.hpp>
#ifdef IFS_HAVE_OPENNI2
#include <ifs/openni2/oni.hpp>
#endif

#include "checks.hpp"
#include "commands.hpp"
#include "mark_log.hpp"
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
  std::string marks;
};

// The header of a marks log that `ifs record --marks` writes.
[[maybe_unused]] std::string marks_header(const std::string& recording) {
  return "marks logged while recording " + recording +
         " (Enter pressed): the frame read then, counting depth frames from 0, and its device timestamp [s]\n"
         "positions to add once surveyed: 'frame_index timestamp x y z', or give them to ifs eval waypoints "
         "--positions\nframe_index timestamp";
}

void run_record(const RecordArgs& a) {
#ifdef IFS_HAVE_OPENNI2
  // SIGINT / SIGTERM end the recording at the next frame (the way to end --frames 0): the file
  // is closed and the marks written.
  const InterruptGuard guard;
  MarkLog log(STDIN_FILENO);
  std::function<void(std::size_t, double)> on_frame;
  if (!a.marks.empty()) {
    std::printf("press Enter at each mark passed (%s)\n", a.marks.c_str());
    std::fflush(stdout);
    on_frame = [&log](std::size_t i, double t) {
      if (log.poll(i, t) > 0) std::fprintf(stderr, "mark %zu at frame %zu\n", log.marks().size(), i);
    };
  }
  std::size_t n = 0;
  try {
    n = record_oni(a.output, a.frames, [] { return InterruptGuard::caught() != 0; }, on_frame);
  } catch (...) {
    if (!a.marks.empty() && !log.marks().empty()) write_marks(a.marks, log.marks(), marks_header(a.output));
    throw;
  }
  if (!a.marks.empty()) write_marks(a.marks, log.marks(), marks_header(a.output));
  std::printf("recorded %zu frames to %s%s\n", n, a.output.c_str(),
              InterruptGuard::caught() ? (" (stopped by " + signal_name(InterruptGuard::caught()) + ")").c_str() : "");
  if (!a.marks.empty()) std::printf("logged %zu marks to %s\n", log.marks().size(), a.marks.c_str());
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
  cmd->add_option("--marks", args->marks,
                  "Log marks to this file: each line typed on stdin (Enter pressed) while recording logs the current "
                  "frame index and timestamp ('frame_index timestamp' per line, for ifs eval waypoints once the "
                  "marks' positions are known)");
  cmd->callback([args] { run_record(*args); });
}

}  // namespace ifs::cli
