// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs mesh INPUT --trajectory FILE --out mesh.ply`: the TSDF mesh of INPUT's frames at the poses
// of a trajectory (ground truth, another system's estimate, a run's keyframes), made with the
// settings rule of `ifs run`'s own mesh (mapping/mesh_settings.hpp).
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include <ifs/core/error.hpp>
#include <ifs/eval/alignment.hpp>
#include <ifs/eval/metrics.hpp>
#include <ifs/io/mesh_ply.hpp>
#include <ifs/mapping/mesh_settings.hpp>
#include <ifs/mapping/tsdf.hpp>
#include <ifs/odometry/odometry.hpp>

#include "checks.hpp"
#include "commands.hpp"
#include "source_options.hpp"
#include "trajectory_input.hpp"

namespace ifs::cli {

namespace {

struct MeshArgs {
  std::string input, trajectory, align_to, stamps, out;
  std::size_t every = 1;
  double voxel_m = 0.0, truncation_m = 0.0, min_voxel_m = PipelineConfig{}.mesh_min_voxel_m;
  double max_diff_s = 0.02;
  int pixel_step = PipelineConfig{}.mesh_pixel_step;
  bool quiet = false;
  SourceOptions source;
};

/// One frame to fuse: its position in INPUT's sequence and its pose.
struct Pick {
  std::size_t position;
  double timestamp_s;
  Pose T_world_camera;
};

void run_mesh(const MeshArgs& a) {
  if (a.every < 1) throw InvalidArgument("--every must be >= 1");
  if (!(a.max_diff_s > 0.0)) throw InvalidArgument("--max-diff must be > 0");
  const double fps = a.source.fps.value_or(30.0);
  Trajectory traj = read_ground_truth(a.trajectory, fps);
  if (traj.empty()) throw InputError(a.trajectory, "the trajectory has no poses");

  std::optional<double> align_rmse;
  if (!a.align_to.empty()) {
    const Trajectory ref = read_ground_truth(a.align_to, fps);
    EvalOptions o;
    o.align = AlignMode::kSE3;
    o.max_diff_s = a.max_diff_s;
    o.gt_name = a.align_to;
    o.est_name = a.trajectory;
    const AlignedPairs d = associate_and_align(ref, traj, o);
    double sse = 0.0;
    for (std::size_t k = 0; k < d.gt.size(); ++k)
      sse += (d.gt[k].translation() - d.est_aligned[k].translation()).squaredNorm();
    align_rmse = std::sqrt(sse / double(d.gt.size()));
    traj = apply_alignment(traj, d.alignment);
  }
  std::optional<Trajectory> stamps;
  if (!a.stamps.empty()) stamps = read_ground_truth(a.stamps, fps);

  // Pass 1: INPUT's stamps and depth samples. The frames are not kept (a long sequence's pixels
  // would not fit); pass 2 reads them again.
  Trajectory frames;  // INPUT's stamps (identity poses), for the association
  std::vector<std::vector<float>> samples;
  {
    std::unique_ptr<FrameSource> src = open_input(a.input, a.source);
    Progress progress("reading", src->size());
    while (std::optional<Frame> f = src->next()) {
      frames.push_back(f->timestamp_s, Pose::Identity());
      samples.emplace_back();
      add_depth_samples(model_frame(*f, a.pixel_step), samples.back());
      progress.update(frames.size());
    }
  }
  if (frames.empty()) throw InputError(a.input, "no frames");

  // Frames matched to the trajectory by timestamp (TUM associate.py's rule, as `ifs eval`),
  // optionally only those whose stamps are in --stamps, then every --every-th.
  std::unordered_set<std::size_t> allowed;
  if (stamps)
    for (const auto& [i, j] : associate_tum(frames, *stamps, a.max_diff_s)) allowed.insert(i);
  std::vector<Pick> picks;
  std::size_t matched = 0;
  for (const auto& [i, j] : associate_tum(frames, traj, a.max_diff_s)) {
    if (stamps && !allowed.count(i)) continue;
    if (matched++ % a.every == 0) picks.push_back({i, frames[i].timestamp_s, traj[j].T_world_camera});
  }
  if (picks.empty())
    throw InputError(a.trajectory, "no frame of " + a.input + " has a pose within " + std::to_string(a.max_diff_s) +
                                       " s" + (stamps ? " and a stamp in " + a.stamps : std::string()));

  std::vector<float> depths;
  for (const Pick& p : picks) depths.insert(depths.end(), samples[p.position].begin(), samples[p.position].end());
  samples.clear();
  const TsdfSettings ts = mesh_tsdf_settings(depths, a.voxel_m, a.truncation_m, a.min_voxel_m);

  // Pass 2: fuse the picked frames.
  TsdfVolume volume(ts);
  {
    std::unique_ptr<FrameSource> src = open_input(a.input, a.source);
    Progress progress("fusing", picks.size());
    std::size_t position = 0, next = 0;
    while (next < picks.size()) {
      std::optional<Frame> f = src->next();
      if (!f) throw InputError(a.input, "ended before frame " + std::to_string(picks[next].position) + " on the second read");
      if (position++ != picks[next].position) continue;
      if (f->timestamp_s != picks[next].timestamp_s)
        throw InputError(a.input, "frame " + std::to_string(picks[next].position) + " changed between the two reads");
      if (!f->depth.empty()) volume.integrate(model_frame(*f, a.pixel_step), picks[next].T_world_camera);
      progress.update(++next);
    }
  }
  const TriangleMesh mesh = volume.extract_mesh();
  if (mesh.empty()) throw InputError(a.input, "the fused frames give no surface (no depth at the poses?)");
  write_mesh_ply(a.out, mesh);
  if (!a.quiet) {
    std::printf("fused %zu of %zu frames (%zu with a pose), voxel %.4f m, truncation %.4f m\n", picks.size(),
                frames.size(), matched, ts.voxel_m, ts.truncation_m);
    if (align_rmse) std::printf("trajectory SE(3)-aligned to %s: position RMSE %.4f m\n", a.align_to.c_str(), *align_rmse);
    std::printf("wrote %s: %zu vertices, %zu triangles\n", a.out.c_str(), mesh.vertices.size(), mesh.triangles.size());
  }
}

}  // namespace

void add_mesh_command(CLI::App& app) {
  auto a = std::make_shared<MeshArgs>();
  CLI::App* cmd = app.add_subcommand(
      "mesh", "TSDF mesh of INPUT's frames at the poses of a trajectory (ground truth, another system's estimate)");
  cmd->footer(
      "Frames are matched to the trajectory's poses by timestamp (TUM associate.py, as `ifs eval`). The TSDF "
      "settings follow `ifs run`'s rule: voxel and truncation from the fused frames' 2nd-98th percentile depths, "
      "voxel at least --min-voxel, unless --voxel / --truncation are given. INPUT is read twice (its stamps and "
      "depths first, then the frames to fuse).\n"
      "Examples:\n"
      "  ifs mesh SEQ --trajectory SEQ --stamps run/trajectory.tum --out gt.ply      (7-Scenes ground truth at a run's keyframes)\n"
      "  ifs mesh SEQ --trajectory run/trajectory.tum --align-to SEQ --out est.ply   (the run's keyframes, aligned)");
  cmd->add_option("INPUT", a->input, "Data-set folder (7-Scenes, TUM, pose list) or .oni file")->required();
  cmd->add_option("--trajectory", a->trajectory,
                  "Poses T_world_camera: TUM file, 7-Scenes folder (frame-N.pose.txt) or Redwood .log")
      ->required();
  cmd->add_option("--out", a->out, "Output mesh (binary PLY)")->required();
  cmd->add_option("--align-to", a->align_to,
                  "SE(3)-align the trajectory to this reference first (TUM file, 7-Scenes folder or .log; "
                  "positions of the associated poses, Horn/Umeyama): the mesh is then in the reference's frame");
  cmd->add_option("--stamps", a->stamps,
                  "Fuse only the frames whose stamps are in this TUM file (e.g. a run's trajectory.tum: its keyframes)");
  cmd->add_option("--every", a->every, "Fuse every K-th of the frames that have a pose")
      ->capture_default_str()
      ->check(positive());
  cmd->add_option("--voxel", a->voxel_m, "TSDF voxel [m] (0: from the frames' depth range, at least --min-voxel)")
      ->capture_default_str()
      ->check(non_negative());
  cmd->add_option("--truncation", a->truncation_m, "TSDF truncation [m] (0: from the depth range, at least 4 voxels)")
      ->capture_default_str()
      ->check(non_negative());
  cmd->add_option("--min-voxel", a->min_voxel_m, "Smallest voxel the depth-range rule may pick [m] (`ifs run`'s)")
      ->capture_default_str()
      ->check(positive());
  cmd->add_option("--pixel-step", a->pixel_step, "Fuse every k-th pixel in u and v (`ifs run --mesh-pixel-step`)")
      ->capture_default_str()
      ->check(whole(1, 16));
  cmd->add_option("--max-diff", a->max_diff_s, "Timestamp association window [s]")->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "Print nothing on success");
  add_source_options(*cmd, a->source);
  cmd->callback([a] { run_mesh(*a); });
}

}  // namespace ifs::cli
