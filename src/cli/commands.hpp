// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The ifs subcommands. Each add_*_command adds one subcommand to the app; main.cpp lists them
// in an explicit table (no self-registration: static registrars are dropped by linkers).
#pragma once

namespace CLI {
class App;
}

namespace ifs::cli {

void add_info_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_record_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_mesh_command(CLI::App& app);

}  // namespace ifs::cli
