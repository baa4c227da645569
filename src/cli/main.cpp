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
    return app.exit(e);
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
  return 0;
}
