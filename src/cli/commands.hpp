// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The ifs subcommands. Each add_*_command adds one subcommand to the app; main.cpp lists them
// in an explicit table (no self-registration: static registrars are dropped by linkers).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace ifs::cli {

/// A command that finished its work but must not report success (`ifs compare` with failed
/// runs): main prints "ifs: error: " and the message and exits with `code`.
class CommandFailed : public std::runtime_error {
 public:
  CommandFailed(int code, const std::string& message) : std::runtime_error(message), code_(code) {}
  int code() const noexcept { return code_; }

 private:
  int code_;
};

/// Checks `ifs run` arguments (as after "run": INPUT, options) without running anything: the
/// parser's checks, options that do not apply, the component names. Throws InvalidArgument.
void check_run_arguments(const std::vector<std::string>& args);

/// INPUT's name as `ifs compare` puts it for `{input_name}` in a method's arguments: its last
/// path component ("out/demo/hallway/slow1-20m/" gives "slow1-20m").
std::string input_name(const std::string& input);

/// The value type `ifs run` gives option `name` ("--ransac-threshold"): FLOAT, INT, UINT,
/// TEXT...; "" for a flag. Throws InvalidArgument for an option `ifs run` does not have.
std::string run_option_type(const std::string& name);

void add_info_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_record_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_mesh_command(CLI::App& app);
void add_depth_noise_command(CLI::App& app);
void add_pick_command(CLI::App& app);

}  // namespace ifs::cli
