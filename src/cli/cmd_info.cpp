// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs info INPUT`: what a recording holds.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <ifs/opencv/folder_sources.hpp>
#include <ifs/pipeline/frame_source.hpp>

#include "commands.hpp"
#include "source_options.hpp"

namespace ifs::cli {

namespace {

struct InfoArgs {
  std::string input;
  SourceOptions source;
  bool json = false;
};

void run_info(const InfoArgs& a) {
  std::unique_ptr<FrameSource> src = open_input(a.input, a.source);
  Progress progress("reading", src->size());

  std::size_t frames = 0, valid_px = 0, total_px = 0;
  int width = 0, height = 0, depth_w = 0, depth_h = 0;
  double first_t = 0.0, last_t = 0.0, sum_m = 0.0;
  PinholeIntrinsics depth_k, color_k;
  bool registered = true;
  float min_m = std::numeric_limits<float>::max(), max_m = 0.0f;
  while (auto f = src->next()) {
    if (frames == 0) {
      width = f->color.width;
      height = f->color.height;
      depth_w = f->depth.width();
      depth_h = f->depth.height();
      first_t = f->timestamp_s;
      depth_k = f->intrinsics;
      registered = f->color_registered();
      color_k = registered ? f->intrinsics : f->color_intrinsics;
    }
    last_t = f->timestamp_s;
    for (int v = 0; v < f->depth.height(); ++v)
      for (int u = 0; u < f->depth.width(); ++u) {
        const float d = f->depth.at_m(u, v);
        ++total_px;
        if (d <= 0.0f) continue;
        ++valid_px;
        sum_m += d;
        min_m = std::min(min_m, d);
        max_m = std::max(max_m, d);
      }
    progress.update(++frames);
  }
  progress.finish();

  const Trajectory* gt = src->ground_truth();
  double fps = src->fps();
  if (fps <= 0.0 && frames > 1 && last_t > first_t) fps = double(frames - 1) / (last_t - first_t);
  nlohmann::json j;
  j["input"] = a.input;
  j["kind"] = src->kind();
  j["frames"] = frames;
  j["color_size"] = {width, height};
  j["depth_size"] = {depth_w, depth_h};
  j["fps"] = fps;
  j["duration_s"] = last_t - first_t;
  j["ground_truth"] = gt != nullptr && !gt->empty();
  j["ground_truth_poses"] = gt ? gt->size() : 0;
  j["ground_truth_path_m"] = gt ? gt->path_length_m() : 0.0;
  j["depth_valid_fraction"] = total_px ? double(valid_px) / double(total_px) : 0.0;
  j["depth_min_m"] = valid_px ? min_m : 0.0f;
  j["depth_max_m"] = valid_px ? max_m : 0.0f;
  j["depth_mean_m"] = valid_px ? sum_m / double(valid_px) : 0.0;
  // The intrinsics the frames carry (what ifs run uses) and how the color registration was decided.
  const auto k_json = [](const PinholeIntrinsics& k) {
    return nlohmann::json{{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"width", k.width}, {"height", k.height}};
  };
  const ColorRegistration* reg = find_color_registration(*src);
  const std::string how = reg ? reg->how : std::string("assumed (the source records nothing)");
  if (frames) {
    j["depth_intrinsics"] = k_json(depth_k);
    j["color_intrinsics"] = k_json(color_k);
  }
  j["color_registered"] = registered;
  j["color_registration"] = how;
  if (reg && reg->agreement_registered == reg->agreement_registered) {
    j["edge_agreement_registered"] = reg->agreement_registered;
    j["edge_agreement_unregistered"] = reg->agreement_unregistered;
  }

  j["notes"] = src->notes();

  if (a.json) {
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::printf("input:        %s\n", a.input.c_str());
  std::printf("kind:         %s\n", src->kind().c_str());
  std::printf("frames:       %zu\n", frames);
  std::printf("resolution:   %dx%d color, %dx%d depth\n", width, height, depth_w, depth_h);
  std::printf("fps:          %.2f\n", fps);
  std::printf("duration:     %.3f s\n", last_t - first_t);
  if (valid_px)
    std::printf("depth:        %.3f-%.3f m, mean %.3f m, %.1f%% valid\n", double(min_m), double(max_m),
                sum_m / double(valid_px), 100.0 * double(valid_px) / double(total_px));
  else
    std::printf("depth:        no valid depth\n");
  if (frames) {
    std::printf("depth K:      fx %.2f fy %.2f cx %.2f cy %.2f\n", depth_k.fx, depth_k.fy, depth_k.cx, depth_k.cy);
    std::printf("color K:      fx %.2f fy %.2f cx %.2f cy %.2f%s\n", color_k.fx, color_k.fy, color_k.cx, color_k.cy,
                registered ? " (the depth camera's: registered)" : "");
  }
  std::printf("color:        %s to depth, %s\n", registered ? "registered" : "not registered", how.c_str());
  if (gt && !gt->empty())
    std::printf("ground truth: yes (%zu poses, path %.2f m)\n", gt->size(), gt->path_length_m());
  else
    std::printf("ground truth: no\n");
  for (const std::string& n : src->notes()) std::printf("note:         %s\n", n.c_str());
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand("info", "Describe a recording: kind, frames, resolution, fps, depth, ground truth");
  cmd->add_option("INPUT", args->input, "Data-set folder (7-Scenes, TUM, pose list) or .oni file")->required();
  cmd->add_flag("--json", args->json, "Print the figures as JSON");
  add_source_options(*cmd, args->source);
  cmd->callback([args] { run_info(*args); });
}

}  // namespace ifs::cli
