// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <cstdio>
#include <exception>
#include <iostream>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <CLI/CLI.hpp>

#include <ifs/core/error.hpp>

#include "commands.hpp"

namespace {

using AddCommand = void (*)(CLI::App&);

// The subcommands, in the order `ifs --help` lists them.
constexpr AddCommand kCommands[] = {
    ifs::cli::add_run_command,
    ifs::cli::add_info_command,
    ifs::cli::add_convert_command,
    ifs::cli::add_record_command,
    ifs::cli::add_mesh_command,
    ifs::cli::add_eval_command,
    ifs::cli::add_compare_command,
    ifs::cli::add_demo_command,
    ifs::cli::add_synth_command,
    ifs::cli::add_depth_noise_command,
    ifs::cli::add_pick_command,
};

// The frame buffers (a 640x480 image is 0.3-0.9 MB, its pyramids and clouds more) are freed and
// allocated again every frame. glibc's defaults map each such block afresh, or hand the top of
// the heap back to the kernel when it is freed, so that every frame pays its first-touch page
// faults again (about a third of the kernel time of `ifs run`, more on a virtual machine). The
// tool keeps them instead: blocks below 32 MB come from the heap, and the heap is trimmed only
// beyond 256 MB free. Peak memory is unchanged; it is only not given back before exit.
void keep_freed_memory() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  keep_freed_memory();
  CLI::App app{"ifs: camera trajectories and 3D models from shaky RGB-D recordings "
               "(Intelligent Frame Selector)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ifs 0.1.0");
  for (AddCommand add : kCommands) add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version end the parse with success; every other parse error is a usage
    // error: exit 2 with the message prefixed as the others (not CLI11's own codes, 101-115).
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    std::cerr << "ifs: error: " << e.what() << "\nRun with --help for more information.\n";
    return 2;
  } catch (const ifs::cli::CommandFailed& e) {
    std::cerr << "ifs: error: " << e.what() << '\n';
    return e.code();
  } catch (const ifs::InputError& e) {
    std::cerr << "ifs: error: " << e.what() << '\n';
    return 2;
  } catch (const ifs::InvalidArgument& e) {
    std::cerr << "ifs: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ifs: error: " << e.what() << '\n';
    return 1;
  }
  // What was printed must have reached stdout (a full disk, a closed pipe): else it is a failure.
  if (!(std::cout << std::flush) || std::fflush(stdout) != 0) {
    std::cerr << "ifs: error: stdout: write failed\n";
    return 1;
  }
  return 0;
}
