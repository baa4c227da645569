// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <cstdio>
#include <exception>
#include <iostream>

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

}  // namespace

int main(int argc, char** argv) {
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
