// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs demo`: the canine hallway trials (or the user's recordings), IFS and the baselines on
// each, and the report.
#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <ifs/core/error.hpp>
#include <ifs/io/atomic_write.hpp>

#include "checks.hpp"
#include "commands.hpp"
#include "subprocess.hpp"

namespace ifs::cli {

namespace fs = std::filesystem;

namespace {

struct DemoArgs {
  std::vector<std::string> inputs;
  std::string out_dir = "out/demo";
  std::vector<std::string> trials = {"slow1", "medium1", "fast1"};
  double length_m = 20.0;
  std::vector<std::string> selectors = {"ifs", "consecutive", "sharpness"};
  bool human_assisted = true;
};

// The human-assisted row's label: the list is made by a rule, not by a person (ifs pick).
constexpr const char* kHumanAssisted = "human-assisted (imitated: sharpest frame per gait half-cycle)";

// Runs this ifs with `args` (stdout and stderr go through); a failure stops the demo, and so
// does SIGINT / SIGTERM, passed on to the step (a compare stops its runs in turn).
void run_step(const std::vector<std::string>& args) {
  std::string cmd = "ifs";
  for (const auto& a : args) cmd += " " + a;
  const InterruptGuard guard;
  const pid_t pid = spawn_self(args);
  try {
    if (!wait_child(pid).succeeded()) throw std::runtime_error("ifs demo: '" + cmd + "' failed");
  } catch (const Interrupted& i) {
    stop_child(pid, i.signal);
    throw interrupted_by(i.signal, " during '" + cmd + "'");
  }
}

void run_demo(const DemoArgs& a) {
  const fs::path dir(a.out_dir);
  fs::create_directories(dir);
  std::vector<std::string> inputs = a.inputs;
  // Every method runs at the library's defaults: no option is tuned to the hallway.
  if (inputs.empty()) {
    std::vector<std::string> trials = a.trials;
    if (trials.size() == 1 && trials[0] == "all")
      trials = {"slow1", "slow2", "medium1", "medium2", "fast1", "fast2", "cart"};
    char len[32];
    std::snprintf(len, sizeof len, "%g", a.length_m);
    for (const auto& t : trials) {
      const fs::path data = dir / "hallway" / (t + "-" + len + "m");
      if (!fs::exists(data / "rgb.txt")) {
        std::printf("generating the %s hallway trial (%s m) in %s\n", t.c_str(), len, data.string().c_str());
        std::fflush(stdout);
        run_step({"synth", "hallway", "--trial", t, "--length", len, "--out", data.string()});
      }
      inputs.push_back(data.string());
    }
  }
  std::string sel;
  for (const auto& s : a.selectors) sel += (sel.empty() ? "" : ",") + s;
  std::vector<std::string> args = {"compare"};
  for (const auto& i : inputs) args.push_back(i);
  // The first paper's human-assisted baseline, imitated: `ifs pick` on each input, and its list
  // (the sharpest frame of each gait half-cycle) run by --selector manual. One plan serves every
  // input: `ifs compare` puts each input's name for {input_name} in the methods' arguments.
  std::set<std::string> names;
  for (const auto& i : inputs) names.insert(input_name(i));
  const bool human = a.human_assisted && names.size() == inputs.size();
  if (a.human_assisted && !human)
    std::fprintf(stderr, "ifs: note: two inputs share a folder name: no human-assisted row\n");
  if (human) {
    for (const auto& i : inputs) {
      std::printf("picking keyframes on %s (ifs pick: the sharpest frame of each gait half-cycle)\n", i.c_str());
      std::fflush(stdout);
      run_step({"pick", i, "--out", (dir / "picks" / input_name(i)).string()});
    }
    nlohmann::json methods = nlohmann::json::array();
    for (const auto& s : a.selectors) methods.push_back({{"name", s}, {"args", {"--selector", s}}});
    const std::string list = (dir / "picks" / "{input_name}" / "picked.txt").string();
    methods.push_back({{"name", kHumanAssisted}, {"args", {"--selector", "manual", "--keyframes", list}}});
    write_file(dir / "plan.json", [&](std::ostream& o) { o << nlohmann::json{{"methods", methods}}.dump(2) << '\n'; });
    args.insert(args.end(), {"--plan", (dir / "plan.json").string()});
    sel += std::string(sel.empty() ? "" : ",") + kHumanAssisted;
  } else {
    args.insert(args.end(), {"--selectors", sel});
  }
  std::printf("running %s on %zu input(s)\n", sel.c_str(), inputs.size());
  std::fflush(stdout);
  args.insert(args.end(), {"--out", (dir / "report").string()});
  run_step(args);
  std::printf("report: %s\ntables: %s\n", fs::absolute(dir / "report" / "report.html").string().c_str(),
              fs::absolute(dir / "report" / "results.md").string().c_str());
  // The models compare had the IFS runs fuse (the report shows them: pictures and a viewer).
  std::vector<fs::path> models;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir / "report" / "runs", ec); !ec && it != fs::end(it);
       it.increment(ec))
    if (it->path().filename() == "mesh.ply" || it->path().filename() == "map.ply") models.push_back(it->path());
  std::sort(models.begin(), models.end());
  for (const auto& m : models) std::printf("model: %s\n", fs::absolute(m).string().c_str());
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto a = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "demo", "Generate the canine hallway trials (or take your recordings), run IFS and the baselines, write the report "
      "(tables, plots, the IFS runs' models)");
  cmd->add_option("INPUT", a->inputs, "Your data-set folders or .oni files (default: generated hallway trials)");
  cmd->add_option("--out", a->out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--trials", a->trials, "Hallway trials: slow1 slow2 medium1 medium2 fast1 fast2 cart, or all")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--length", a->length_m, "Hallway length walked [m] (the paper: 44)")
      ->check(positive())
      ->capture_default_str();
  cmd->add_option("--selectors", a->selectors, "Selectors to compare")->delimiter(',')->capture_default_str();
  cmd->add_flag("!--no-human-assisted", a->human_assisted,
                "Leave out the human-assisted row (by default each input's `ifs pick` list, the imitated pick: "
                "the sharpest frame of each gait half-cycle, run with --selector manual)");
  cmd->callback([a] { run_demo(*a); });
}

}  // namespace ifs::cli
