// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs run INPUT --out DIR`: IFS visual odometry over a recording.
#include <sys/resource.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include <ifs/core/error.hpp>
#include <ifs/io/atomic_write.hpp>
#include <ifs/io/mesh_ply.hpp>
#include <ifs/io/run_record.hpp>
#include <ifs/odometry/odometry.hpp>

#include "checks.hpp"
#include "commands.hpp"
#include "source_options.hpp"
#include "subprocess.hpp"

namespace ifs::cli {

namespace fs = std::filesystem;

namespace {

struct RunArgs {
  std::string input;
  std::string out_dir;
  PipelineConfig config;
  bool quiet = false;
};

// The run's record (io/run_record: trajectory.tum, keyframes.txt, frames.csv, windows.csv,
// matrix.csv, run.json) and the map.
void write_outputs(const RunArgs& a, const OdometryRun& run, const FrameSource& src) {
  RunRecord rec;
  rec.input = a.input;
  rec.kind = src.kind();
  rec.selector = a.config.selector;
  rec.parameters_json = config_to_json(a.config);
  rec.trajectory = run.trajectory;
  for (const auto& k : run.keyframes) rec.keyframes.push_back(keyframe_row(k));
  rec.frames = run.frames;
  rec.frame_trajectory = run.frame_trajectory;
  rec.windows = run.windows;
  rec.breaks = run.breaks;
  if (a.config.full_matrix) {
    rec.matrix.emplace();
    for (const auto& m : run.matrix) rec.matrix->push_back({m[0], m[1], m[2]});
  }
  rec.frames_read = run.frames_read;
  rec.notes = src.notes();
  if (run.frames_read > 0) {
    rec.depth_intrinsics = run.depth_intrinsics;
    rec.color_intrinsics = run.color_intrinsics;
  }
  rec.map_points = run.map ? run.map->size() : 0;
  rec.stages = run.stages;
  rec.total_s = run.total_s;
  rec.decode_s = run.decode_s;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  rec.peak_rss_mb = double(ru.ru_maxrss) / 1024.0;
  if (run.backend) {
    const BackendRun& b = *run.backend;
    rec.odometry = b.odometry;
    rec.graph = b.graph;
    for (std::size_t i = 0; i < rec.keyframes.size() && i < b.piece_of_keyframe.size(); ++i)
      rec.keyframes[i].piece = b.piece_of_keyframe[i];
    rec.loops.emplace();
    for (const auto& c : b.candidates)
      rec.loops->push_back({c.from_frame_index, c.to_frame_index, c.source, c.score, c.inliers, c.overlap, c.accepted,
                            c.join, c.removed, c.reason});
    const BackendRun::Counts n = b.counts();
    BackendSummary s;
    s.loop_candidates = n.loop_candidates;
    s.loops_accepted = n.loops_accepted;
    s.loops_removed = n.loops_removed;
    s.joins = n.joins;
    s.local_edges = n.local_edges;
    s.pieces = b.pieces;
    s.optimizations = b.optimizations;
    s.optimizer = b.optimizer_available;
    s.seconds = b.seconds;
    s.bytes_per_keyframe = b.bytes_per_keyframe();
    s.graph_bytes = b.graph_bytes;
    rec.backend = s;
  }
  if (const Trajectory* gt = src.ground_truth(); gt && !gt->empty()) evaluate_against_ground_truth(rec, *gt);
  // The models through NAME.partial renamed into place, as the record's files.
  auto write_model = [&](const char* name, const auto& write) {
    write_then_rename(fs::path(a.out_dir) / name, write);
    rec.extra_files.push_back(name);
  };
  if (run.map) write_model("map.ply", [&](const std::string& p) { run.map->write_ply(p); });
  if (run.mesh && run.mesh_stats) {
    write_model("mesh.ply", [&](const std::string& p) { write_mesh_ply(p, *run.mesh); });
    const auto& m = *run.mesh_stats;
    rec.model = ModelSummary{"mesh", m.voxel_m, m.truncation_m, m.keyframes, run.mesh->vertices.size(),
                             run.mesh->triangles.size(), m.blocks, m.memory_bytes, m.integrate_s, m.extract_s};
  }
  write_run_record(a.out_dir, rec);

  if (!a.quiet) {
    const RunSummary sum = summarize_run(rec);
    std::printf("frames %zu, keyframes %zu, segments %zu, breaks %zu, %.1f fps\n", rec.frames_read,
                rec.keyframes.size(), sum.counts.segments, rec.breaks.size(), sum.fps);
    if (rec.backend)
      std::printf("back-end: %zu loop candidates, %zu loops accepted (%zu removed), %zu joins, %zu piece(s)%s\n",
                  rec.backend->loop_candidates, rec.backend->loops_accepted, rec.backend->loops_removed,
                  rec.backend->joins, rec.backend->pieces, rec.backend->optimizer ? "" : " (built without the optimiser)");
    if (rec.ate)
      std::printf("ATE RMSE %.4f m over %zu keyframes (ground truth path %.2f m)\n", rec.ate->rmse_m, rec.ate->pairs,
                  rec.ground_truth_path_m.value_or(0.0));
    else if (rec.ground_truth_path_m)  // said, not left out: the ground truth is there
      std::printf("ATE not computed: fewer than 3 keyframes match the ground truth within 0.02 s, or their positions "
                  "cannot be aligned (%zu keyframes)\n",
                  rec.trajectory.size());
    if (rec.backend && rec.backend->odometry_ate)
      std::printf("odometry alone: ATE RMSE %.4f m\n", rec.backend->odometry_ate->rmse_m);
    std::printf("wrote %s\n", a.out_dir.c_str());
  }
}

void run_run(const RunArgs& a) {
  std::unique_ptr<FrameSource> src = open_input(a.input, a.config.source);
  if (!a.quiet)
    for (const std::string& n : src->notes()) std::fprintf(stderr, "ifs: note: %s\n", n.c_str());
  std::error_code ec;
  fs::create_directories(a.out_dir, ec);
  if (ec || !fs::is_directory(a.out_dir)) throw OutputError(a.out_dir, "cannot create output folder");
  // run.json is written last: it marks a finished run. An earlier run's goes now, so that a run
  // stopped from here on (a signal, an error) leaves a folder that does not look finished.
  const fs::path marker = fs::path(a.out_dir) / "run.json";
  if (fs::is_regular_file(fs::symlink_status(marker, ec)) && !fs::remove(marker, ec))
    throw OutputError(marker.string(), "cannot remove the run.json of an earlier run");
  // SIGINT / SIGTERM stop the odometry at the next frame; nothing is written then (every output
  // goes through NAME.partial renamed into place, so none is ever half-written).
  const InterruptGuard guard;
  Progress progress("odometry", src->size());
  OdometryCallbacks cb;
  std::size_t frames = 0;
  cb.progress = [&](std::size_t done, std::optional<std::size_t>) {
    frames = done;
    InterruptGuard::throw_if_caught();
    progress.update(done);
  };
  std::optional<OdometryRun> rec;
  try {
    rec.emplace(run_odometry(*src, a.config, cb));
  } catch (const Interrupted& i) {
    progress.finish();
    throw interrupted_by(i.signal, " after " + std::to_string(frames) + " frames: nothing written to " + a.out_dir);
  }
  progress.finish();
  write_outputs(a, *rec, *src);
  if (const int s = InterruptGuard::caught())
    throw CommandFailed(128 + s, signal_name(s) + " arrived while the outputs were written: they were finished first");
  if (rec->keyframes.empty()) throw InputError(a.input, "no frame could start a trajectory (too few features with depth)");
}

// Options given that the run would not use: an error (a silently ignored option is a run the
// user did not ask for).
void reject_options_that_do_not_apply(const CLI::App& cmd, const PipelineConfig& c) {
  struct Rule {
    const char* option;
    bool applies;
    const char* needs;
  };
  const Rule rules[] = {
      {"--keyframes", c.selector == "manual", "--selector manual"},
      {"--selector-stride", c.selector == "stride", "--selector stride"},
      {"--sharpness-level", c.selector == "sharpness", "--selector sharpness"},
      {"--klt-mode", c.correspondence == "klt", "--correspondence klt"},
      {"--dense", c.estimator == "hybrid", "--estimator hybrid"},
      {"--refine-below", c.estimator == "auto", "--estimator auto (the default)"},
      {"--dense-override-dof", c.estimator == "auto", "--estimator auto (the default)"},
  };
  for (const Rule& r : rules)
    if (cmd.count(r.option) > 0 && !r.applies)
      throw InvalidArgument(std::string(r.option) + " applies only with " + r.needs);
}

// The run subcommand on `app`; `dry`: its callback checks the arguments and runs nothing.
void add_run(CLI::App& app, bool dry);

}  // namespace

void add_run_command(CLI::App& app) { add_run(app, false); }

void check_run_arguments(const std::vector<std::string>& args) {
  CLI::App app;
  add_run(app, true);
  std::vector<std::string> reversed = {args.rbegin(), args.rend()};  // CLI11 takes them last first
  reversed.push_back("run");
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw InvalidArgument(e.what());
  }
}

std::string run_option_type(const std::string& name) {
  CLI::App app;
  add_run(app, true);
  const CLI::Option* o = nullptr;
  try {
    o = app.get_subcommand("run")->get_option(name);
  } catch (const CLI::OptionNotFound&) {
    throw InvalidArgument("ifs run has no option " + name);
  }
  if (o->get_expected_min() == 0) return "";  // a flag
  const std::string t = o->get_type_name();
  return t.substr(0, t.find(':'));
}

namespace {

void add_run(CLI::App& app, bool dry) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Visual odometry with the Intelligent Frame Selector: trajectory, keyframes, map");
  cmd->add_option("INPUT", a->input, "Data-set folder (7-Scenes, TUM, pose list) or .oni file")->required();
  cmd->add_option("--out", a->out_dir, "Output folder (trajectory.tum, odometry.tum, keyframes.txt, frames.csv, frames.tum (a pose for every frame), windows.csv, loops.csv, graph.g2o, map.ply, run.json)")
      ->required();
  cmd->add_option_function<std::string>(
         "--preset", [a](const std::string& name) { a->config = apply_preset(a->config, name); },
         "Start from a preset: default | paper (the papers' configuration: OpenCV ORB, RANSAC alone, no guided "
         "matching, no dense fallback); the other options given override it")
      ->trigger_on_parse();
  cmd->add_option("--selector", a->config.selector, "ifs | consecutive | stride | manual | sharpness")->capture_default_str();
  cmd->add_option("--window", a->config.window, "Window N: frames after the origin it may be registered to")->capture_default_str()
      ->check(whole(1, 100000));
  cmd->add_option("--features", a->config.features, "orb | sift | akaze | brisk | surf (built with IFS_ENABLE_NONFREE, or where OpenCV has it)")->capture_default_str();
  cmd->add_option("--max-features", a->config.max_features, "Keypoints per frame")->capture_default_str()
      ->check(whole(1, 1e6));
  cmd->add_option("--max-depth-step", a->config.max_depth_step,
                 "Drop keypoints on depth edges: 3x3 depth spread above this fraction of z (0: off)")
      ->capture_default_str()
      ->check(in_range(0.0, 1.0));
  cmd->add_option("--orb-fast-threshold", a->config.orb_fast_threshold,
                 "ORB's FAST corner threshold [gray levels]; with --orb-detector grid the first pass per cell")
      ->capture_default_str()
      ->check(whole(0, 255));
  cmd->add_option("--orb-detector", a->config.orb_detector,
                 "grid (FAST per grid cell, retried at --orb-fast-min-threshold where a cell has none; spread by a "
                 "quadtree) | opencv (cv::ORB as is)")
      ->capture_default_str()
      ->check(CLI::IsMember({"grid", "opencv"}));
  cmd->add_option("--orb-fast-min-threshold", a->config.orb_fast_min_threshold,
                 "The grid detector's FAST threshold in cells where --orb-fast-threshold finds no corner "
                 "(<= --orb-fast-threshold)")
      ->capture_default_str()
      ->check(whole(0, 255));
  cmd->add_option("--matcher", a->config.matcher, "bf (brute force: fastest for binary descriptors) | flann (LSH / KD-tree)")->capture_default_str();
  cmd->add_option("--ratio", a->config.ratio, "Lowe's ratio test")->capture_default_str()
      ->check(positive(1.0));
  cmd->add_flag("--mutual", a->config.mutual, "Keep only mutual nearest-neighbour matches");
  cmd->add_option("--estimator", a->config.estimator,
                 "auto (RANSAC on features for the selector; the chosen step refined by point-to-plane ICP; "
                 "dense alone from the motion prediction where features fail) | ransac (descriptor matches + "
                 "RANSAC/SVD) | icp | plane-icp | gicp (dense, from identity) | hybrid (RANSAC refined by --dense "
                 "on every registration kept: keyframe steps and the back-end's edges; dense alone when RANSAC fails)")
      ->capture_default_str();
  cmd->add_flag_callback("--no-guided", [a] { a->config.guided.enabled = false; },
                         "No motion-aware matching (registrations with few inliers retried on matches searched "
                         "near the constant-velocity prediction)");
  cmd->add_option("--guided-trigger", a->config.guided.trigger_inliers,
                  "Registrations with fewer inliers than this are retried with guided matching")
      ->capture_default_str()
      ->check(whole(0, 1e6));
  cmd->add_option("--guided-radius", a->config.guided.radius_m,
                  "Guided matching: search radius [m] around the predicted position (plus --guided-radius-per-m x depth)")
      ->capture_default_str()
      ->check(positive(10.0));
  cmd->add_option("--guided-radius-per-m", a->config.guided.radius_per_m, "Guided matching: radius growth per metre of depth")
      ->capture_default_str()
      ->check(non_negative(10.0));
  cmd->add_flag_callback("--no-dense-fallback", [a] { a->config.dense_fallback = false; },
                         "No dense registration where no frame of a window has feature support (a tracking break "
                         "instead)");
  cmd->add_option("--refine-below", a->config.refine_below_inliers,
                  "auto: keyframe steps with fewer RANSAC inliers than this are refined by point-to-plane ICP "
                  "(0: none; more inliers: the features are trusted as they are)")
      ->capture_default_str()
      ->check(whole(0, 1e6));
  cmd->add_option("--dense-override-dof", a->config.dense_override_dof,
                  "auto: ICP's refinement of a keyframe step replaces RANSAC's pose even where the two disagree "
                  "beyond 0.10 m / 5 deg (positions within 0.4 m) when it leaves at most this many directions "
                  "unobserved (-1: never)")
      ->capture_default_str()
      ->check(in_range(PipelineConfig::kDenseOverrideDofMin, PipelineConfig::kDenseOverrideDofMax));
  cmd->add_option("--degenerate-eigenvalue", a->config.degenerate_eigenvalue,
                  "auto: per-pair information eigenvalue below which a motion direction counts as unobserved "
                  "(kept from the features or the prediction)")
      ->capture_default_str()
      ->check(positive());
  cmd->add_option("--max-unobserved-dof", a->config.max_unobserved_dof,
                  "auto: point-to-plane ICP with up to this many unobserved directions is not a failure (they "
                  "keep the features' or the prediction's motion; 0: any is a failure)")
      ->capture_default_str()
      ->check(CLI::Range(0, PipelineConfig::kMaxUnobservedDofLimit));
  cmd->add_option("--correspondence", a->config.correspondence,
                 "descriptors (feature matching) | klt (Shi-Tomasi corners tracked by pyramidal KLT)")
      ->capture_default_str();
  cmd->add_option("--klt-mode", a->config.klt_mode,
                 "With --correspondence klt: chain (frame by frame from the origin through every frame up to "
                 "the candidate, each step forward-backward checked) | direct (origin -> candidate in one step)")
      ->capture_default_str();
  cmd->add_option("--dense", a->config.dense, "The hybrid's refinement: icp | plane-icp | gicp")->capture_default_str();
  cmd->add_option("--dense-points", a->config.dense_points, "Point budget of the dense clouds")
      ->capture_default_str()
      ->check(whole(1, 1e7));
  cmd->add_option("--ransac-threshold", a->config.ransac_threshold_m, "RANSAC inlier distance [m] (published: 0.03-0.065)")
      ->capture_default_str()
      ->check(positive(10.0));
  cmd->add_option("--ransac-iterations", a->config.ransac_iterations, "RANSAC hypotheses at most")->capture_default_str()
      ->check(whole(1, 1e8));
  cmd->add_flag("--prerejection", a->config.ransac_prerejection,
                "RANSAC skips samples whose point distances no rigid motion keeps (faster where few matches are "
                "right; may change a registration where such a sample's hypothesis had the most inliers)");
  cmd->add_option("--min-inliers", a->config.min_inliers, "Inliers for a valid registration")->capture_default_str()
      ->check(whole(3, 1e6));
  cmd->add_flag("--depth-weighted", a->config.depth_weighted,
                "Weight registrations by the Kinect depth-noise model (axial sigma = a + b (z - c)^2): "
                "RANSAC's least-squares refit, ICP and point-to-plane ICP per pair, GICP's covariances per point "
                "(and so the hybrid's and auto's refinement)");
  cmd->add_option("--robust-scale", a->config.robust_scale_m, "Cauchy scale [m] of a reweighted refit on the inliers (0: off)")
      ->capture_default_str()
      ->check(non_negative(10.0));
  cmd->add_option("--max-sigma", a->config.max_sigma_m,
                  "RANSAC results whose inliers fix the candidate's position worse than this one-sigma bound [m] "
                  "under the depth-noise model are invalid (inliers along a line, or few and far; 0: off)")
      ->capture_default_str()
      ->check(non_negative(10.0));
  cmd->add_option("--max-rotation-rate", a->config.max_rotation_rate_dps,
                  "Registrations that turn the camera faster than this [deg/s] over the time between their frames "
                  "are invalid (a half-turn flip between frames a few apart; 0: off)")
      ->capture_default_str()
      ->check(non_negative(1e6));
  cmd->add_option("--motion-gate", a->config.motion_gate_m,
                  "Feature registrations that place the camera further than this [m] plus --motion-gate-fraction "
                  "times the predicted travel from where the track's velocity (its keyframes over the last half "
                  "second) puts it are invalid (repetitive texture matched one period off; 0: off)")
      ->capture_default_str()
      ->check(non_negative(100.0));
  cmd->add_option("--motion-gate-fraction", a->config.motion_gate_fraction,
                  "The motion gate's allowance per metre of predicted travel")
      ->capture_default_str()
      ->check(non_negative(10.0));
  // The mapping back-end.
  BackendSettings& be = a->config.backend;
  cmd->add_flag_callback("--no-backend", [a] {
        a->config.backend.loops = a->config.backend.rejoin = a->config.backend.optimize = false;
        a->config.backend.local_edges = 0;
      },
      "Odometry alone: no local edges, loops, re-joining or optimisation (trajectory.tum is the front-end's)");
  cmd->add_flag_callback("--no-loops", [a] { a->config.backend.loops = false; }, "No loop closure");
  cmd->add_flag_callback("--loops", [a] { a->config.backend.loops = a->config.backend.optimize = true; },
                         "Loop closure and pose-graph optimisation on (after --preset paper, which turns the back-end off: "
                         "the seed's loop-closing rows)");
  cmd->add_flag_callback("--no-rejoin", [a] { a->config.backend.rejoin = false; },
                         "Broken segments are not re-joined (each stays its own piece)");
  cmd->add_flag_callback("--no-optimize", [a] { a->config.backend.optimize = false; },
                         "No pose-graph optimisation (the graph is built and written, the poses stay the odometry's)");
  cmd->add_option("--loop-every", be.loop_every, "Look for loops at every K-th keyframe (the seed: 40)")
      ->capture_default_str()
      ->check(whole(1, 1e6));
  cmd->add_option("--optimize-every", be.optimize_every,
                  "After loops, optimise the graph at most every K keyframes (finish() optimises what waits; 1: after every "
                  "keyframe that closed a loop)")
      ->capture_default_str()
      ->check(whole(1, 1e6));
  cmd->add_option("--local-edges", be.local_edges, "Registrations to the previous K keyframes (besides the odometry step)")
      ->capture_default_str()
      ->check(whole(0, 100));
  cmd->add_option("--loop-min-inliers", be.verify.min_inliers, "Feature inliers a loop or join needs")->capture_default_str()
      ->check(whole(3, 1e6));
  cmd->add_option("--selector-stride", a->config.selector_stride, "k of --selector stride")->capture_default_str()
      ->check(whole(1, 1e6));
  cmd->add_flag_callback("--no-verify", [a] { a->config.verify.enabled = false; },
               "IFS without its verification (the paper's rule alone). By default IFS takes a candidate beyond the window's best-supported frame only when a witness "
               "(a nearer frame above the threshold) registers to it with the same motion");
  cmd->add_flag_callback("--no-backtrack", [a] { a->config.backtrack = false; },
               "Declare a tracking break as soon as no frame of a keyframe's window registers to it. By default "
               "the keyframe before it is tried on the same frames first");
  cmd->add_option("--verify-translation", a->config.verify.translation_m,
                 "IFS verification: largest disagreement of the two routes [m]")
      ->capture_default_str()
      ->check(non_negative(100.0));
  cmd->add_option("--verify-rotation", a->config.verify.rotation_deg,
                 "IFS verification: largest disagreement of the two routes [deg]")
      ->capture_default_str()
      ->check(in_range(0.0, 180.0));
  cmd->add_option("--verify-witnesses", a->config.verify.max_witnesses,
                 "IFS verification: witness frames tried per candidate at most")
      ->capture_default_str()
      ->check(whole(1, 1000));
  cmd->add_option("--keyframes", a->config.keyframes_file,
                  "Frame indices for --selector manual, one per line (ifs pick writes one)");
  cmd->add_option("--sharpness-level", a->config.sharpness_level, "Factor on the window's mean sharpness (--selector sharpness)")
      ->capture_default_str()
      ->check(non_negative(1000.0));
  cmd->add_option("--voxel", a->config.voxel_m, "Map voxel size [m]")->capture_default_str()
      ->check(in_range(0.001, 10.0));
  cmd->add_flag_callback("--no-map", [a] { a->config.map = false; }, "No model (--model none)");
  cmd->add_option_function<std::string>(
         "--model",
         [a](const std::string& m) {
           a->config.map = m != "none";
           if (m != "none") a->config.model = m;
         },
         "mesh (TSDF of the keyframes at their final poses, marching cubes: mesh.ply) | cloud (voxel point cloud: "
         "map.ply) | none")
      ->check(CLI::IsMember({"mesh", "cloud", "none"}))
      ->default_str("mesh");
  cmd->add_option("--mesh-voxel", a->config.mesh_voxel_m,
                  "The mesh's TSDF voxel [m] (0: from the keyframes' depth range, at least 0.02)")
      ->capture_default_str()
      ->check(non_negative(1.0));
  cmd->add_option("--mesh-pixel-step", a->config.mesh_pixel_step,
                  "Every k-th pixel (in u and v) of the keyframes is kept for the model until the final poses")
      ->capture_default_str()
      ->check(whole(1, 16));
  cmd->add_flag("--full-matrix", a->config.full_matrix,
                "Also register every frame to each of the N before it: matrix.csv (slow; for histogram pictures)");
  cmd->add_option("--threads", a->config.threads,
                  "Threads (0: all cores; 1: one). With more, frames are decoded and their features extracted ahead of "
                  "the selector, and the back-end runs beside the front-end; the output is the same for any number")
      ->capture_default_str()
      ->check(whole(0, 256));
  cmd->add_flag("--quiet", a->quiet, "Print nothing on success");
  add_source_options(*cmd, a->config.source);
  cmd->callback([a, cmd, dry] {
    reject_options_that_do_not_apply(*cmd, a->config);
    if (dry) {
      try {
        make_pipeline(a->config);  // the component names (selector, features, matcher, estimator, ...)
      } catch (const InputError&) {
        // A file the pipeline reads (--keyframes): the run itself reports it, as any input.
      }
    } else
      run_run(*a);
  });
}

}  // namespace

}  // namespace ifs::cli
