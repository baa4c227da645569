// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs synth hallway --out DIR`: the IFS paper's canine hallway benchmark, rendered with exact
// ground truth as a TUM RGB-D folder (see ifs/sim/hallway.hpp for the model).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/core/error.hpp>
#include <ifs/core/threads.hpp>
#include <ifs/opencv/image_codec.hpp>
#include <ifs/sim/hallway.hpp>
#include <ifs/io/atomic_write.hpp>
#include <ifs/io/marks.hpp>
#include <ifs/io/tum_io.hpp>

#include "checks.hpp"
#include "commands.hpp"
#include "source_options.hpp"

namespace ifs::cli {

namespace fs = std::filesystem;

namespace {

struct SynthHallwayArgs {
  std::string out_dir;
  std::string trial = "slow1";
  std::optional<double> speed;
  double length_m = 44.0;
  double mark_spacing_m = 4.0;
  std::uint64_t seed = 1;
  int subframes = hallway::KinectModel{}.subframes;
  double exposure_ms = hallway::KinectModel{}.exposure_s * 1000.0;
  bool no_depth_noise = false;
  std::optional<double> color_noise;
  std::optional<double> featureless_start_m;
  std::optional<double> featureless_length_m;
  // The variation knobs: a variant, then the single options over it.
  std::string variant = "default";
  std::optional<double> wall_contrast, scuff_density, poster_spacing_m, door_spacing_m, brightness, vignetting,
      depth_noise_scale, wall_gray;
  std::vector<double> wall_tint;
  bool no_doors = false, no_lights = false, seeded_layout = false, fixed_layout = false;
  bool print_spec = false;
  unsigned threads = 0;
  bool quiet = false;
};

/// An option's value out of range: InvalidArgument naming the option (the CLI exits 2).
void check_option(bool ok, const char* option, const std::string& rule, double v) {
  if (!ok) {
    std::ostringstream m;
    m << option << " must be " << rule << " (got " << v << ")";
    throw InvalidArgument(m.str());
  }
}

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string stamp(double t) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(6) << t;
  return s.str();
}

void write_text(const fs::path& p, const std::string& text) {
  write_file(p, [&](std::ostream& out) { out << text; });
}

void write_png(const fs::path& p, const cv::Mat& m) {
  const std::vector<unsigned char> buf = encode_png(m, 1);
  write_file(p, [&](std::ostream& out) { out.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(buf.size())); });
}

nlohmann::json describe(const hallway::HallwayTrial& t, std::size_t frames, const std::string& variant) {
  const auto& g = t.gait;
  const auto& h = t.hall;
  const auto& s = t.sensor;
  const double r2d = 180.0 / hallway::kPi;
  nlohmann::json j;
  j["trial"] = t.name;
  j["variant"] = variant;
  j["speed_mps"] = g.speed_mps;
  j["seed"] = t.seed;
  j["frames"] = frames;
  j["fps"] = s.fps;
  j["duration_s"] = double(frames) / s.fps;
  j["world_frame"] = "x down the hallway (the dog walks x = 0 .. length), y left, z up; floor z = 0";
  j["hallway"] = {{"length_m", h.length_m},
                  {"width_m", h.width_m},
                  {"height_m", h.height_m},
                  {"x_min_m", -h.start_margin_m},
                  {"x_max_m", h.length_m + h.end_margin_m},
                  {"featureless_start_m", h.featureless_begin()},
                  {"featureless_end_m", h.featureless_end()},
                  {"door_spacing_m", h.door_spacing_m},
                  {"poster_spacing_m", h.poster_spacing_m},
                  {"light_spacing_m", h.light_spacing_m},
                  {"ceiling_tile_m", h.tile_m},
                  {"featureless_length_m", h.featureless_length_m},
                  {"doors", h.has_doors()},
                  {"posters", h.has_posters()},
                  {"ceiling_lights", h.ceiling_lights},
                  {"wall_contrast", h.wall_contrast},
                  {"scuff_density", h.scuff_density},
                  {"wall_gray", h.wall_gray},
                  {"wall_tint_r", h.wall_tint_r},
                  {"wall_tint_b", h.wall_tint_b},
                  {"seeded_layout", h.seeded_layout}};
  j["gait"] = {{"enabled", g.gait},
               {"stride_hz", g.stride_hz},
               {"roll_amplitude_deg", g.roll_amp_rad * r2d},
               {"pitch_amplitude_deg", g.pitch_amp_rad * r2d},
               {"yaw_amplitude_deg", g.yaw_amp_rad * r2d},
               {"bounce_amplitude_m", g.bounce_amp_m},
               {"sway_amplitude_m", g.sway_amp_m},
               {"phase_rad", g.phase_rad},
               {"first_inflection_s", g.inflection_time(0)},
               {"inflection_interval_s", g.gait ? 0.5 / g.stride_hz : 0.0},
               {"path_lateral_m", g.lateral_m},
               {"meander_amplitude_m", g.meander_amp_m},
               {"meander_period_m", g.meander_period_m},
               {"crab_yaw_deg", g.crab_rad * r2d},
               {"mount_height_m", g.mount_height_m},
               {"mount_pitch_up_deg", g.mount_pitch_rad * r2d},
               {"model",
                "stride f = 1.6 + 0.5 v Hz; roll (4 + 3 v) deg sin(2 pi f t + phase); pitch (0.6 + 0.4 v) deg and "
                "bounce 0.01 v m at 2 f; sway 0.015 v m, yaw 0.5 v deg in phase with roll; v >= 2: 0.25 m from the "
                "right wall, 15 deg crab"}};
  j["sensor"] = {{"width", s.width},
                 {"height", s.height},
                 {"hfov_deg", s.hfov_deg},
                 {"vfov_deg", s.vfov_deg},
                 {"min_depth_m", s.min_depth_m},
                 {"max_depth_m", s.max_depth_m},
                 {"depth_noise", s.depth_noise},
                 {"depth_sigma", format_number(s.noise.base_m) + " + " + format_number(s.noise.m_per_m2) + " (z - " +
                                     format_number(s.noise.offset_m) + ")^2 m"},
                 {"depth_noise_a_m", s.noise.base_m},
                 {"depth_noise_b", s.noise.m_per_m2},
                 {"depth_noise_c_m", s.noise.offset_m},
                 {"brightness", s.brightness},
                 {"vignetting", s.vignetting},
                 {"disparity_constant", s.disparity_constant},
                 {"depth_scale", s.depth_scale},
                 {"exposure_s", s.exposure_s},
                 {"subframes", s.subframes},
                 {"color_noise", s.color_noise}};
  return j;
}

void run_synth_hallway(const SynthHallwayArgs& a) {
  hallway::HallwaySpec hall;
  hallway::KinectModel sensor;
  try {
    hallway::apply_variant(a.variant, hall, sensor);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(std::string("--variant: ") + e.what());
  }
  hall.length_m = a.length_m;
  if (a.featureless_start_m) hall.featureless_start_m = *a.featureless_start_m;
  if (a.featureless_length_m) hall.featureless_length_m = *a.featureless_length_m;
  sensor.subframes = a.subframes;
  sensor.exposure_s = a.exposure_ms / 1000.0;
  sensor.depth_noise = !a.no_depth_noise;
  if (a.color_noise) sensor.color_noise = *a.color_noise;
  // The single knobs override the variant; each checked here so that the error names the option.
  if (a.wall_contrast) {
    check_option(*a.wall_contrast >= 0.0 && std::isfinite(*a.wall_contrast), "--wall-contrast", ">= 0", *a.wall_contrast);
    hall.wall_contrast = *a.wall_contrast;
  }
  if (a.scuff_density) {
    check_option(*a.scuff_density >= 0.0 && *a.scuff_density <= 1.0, "--scuff-density", "in [0, 1]", *a.scuff_density);
    hall.scuff_density = *a.scuff_density;
  }
  if (a.poster_spacing_m) {
    check_option(*a.poster_spacing_m >= 0.0, "--poster-spacing", ">= 0 (0: no notice boards)", *a.poster_spacing_m);
    hall.poster_spacing_m = *a.poster_spacing_m;
  }
  if (a.door_spacing_m) {
    check_option(*a.door_spacing_m >= 0.0, "--door-spacing", ">= 0 (0: no doors)", *a.door_spacing_m);
    hall.door_spacing_m = *a.door_spacing_m;
  }
  if (a.no_doors) hall.doors = false;
  if (a.no_lights) hall.ceiling_lights = false;
  if (a.seeded_layout && a.fixed_layout) throw InvalidArgument("--seeded-layout and --fixed-layout exclude each other");
  if (a.seeded_layout) hall.seeded_layout = true;
  if (a.fixed_layout) hall.seeded_layout = false;
  if (a.wall_gray) {
    check_option(*a.wall_gray >= 0.0 && *a.wall_gray <= 1.0, "--wall-gray", "in [0, 1]", *a.wall_gray);
    hall.wall_gray = *a.wall_gray;
  }
  if (!a.wall_tint.empty()) {
    for (double v : a.wall_tint) check_option(v > 0.0 && v <= 2.0, "--wall-tint", "in (0, 2] (red/green blue/green)", v);
    hall.wall_tint_r = a.wall_tint[0], hall.wall_tint_b = a.wall_tint[1];
  }
  if (a.brightness) {
    check_option(*a.brightness > 0.0 && std::isfinite(*a.brightness), "--brightness", "> 0", *a.brightness);
    sensor.brightness = *a.brightness;
  }
  if (a.vignetting) {
    check_option(*a.vignetting >= 0.0 && *a.vignetting <= 1.0, "--vignetting", "in [0, 1]", *a.vignetting);
    sensor.vignetting = *a.vignetting;
  }
  if (a.depth_noise_scale) {
    check_option(*a.depth_noise_scale >= 0.0 && std::isfinite(*a.depth_noise_scale), "--depth-noise-scale", ">= 0",
                 *a.depth_noise_scale);
    const hallway::KinectModel plain;  // the scale is on the default model's sigma, not the variant's
    sensor.noise.base_m = plain.noise.base_m * *a.depth_noise_scale;
    sensor.noise.m_per_m2 = plain.noise.m_per_m2 * *a.depth_noise_scale;
  }
  const hallway::HallwayTrial trial = hallway::make_trial(a.speed ? std::string() : a.trial, a.speed, hall, sensor, a.seed);
  const std::size_t n = trial.frame_count();
  if (a.print_spec) {  // what hallway.json will hold, without rendering (hallway_set.sh skips rendered trials with it)
    hallway::validate(trial.hall, trial.sensor);
    std::fputs((describe(trial, n, a.variant).dump(2) + "\n").c_str(), stdout);
    return;
  }
  const hallway::HallwayRenderer renderer(trial.hall, trial.sensor, trial.seed);

  const fs::path out(a.out_dir);
  std::error_code ec;
  fs::create_directories(out / "rgb", ec);
  fs::create_directories(out / "depth", ec);
  if (!fs::is_directory(out / "rgb") || !fs::is_directory(out / "depth"))
    throw OutputError(a.out_dir, "cannot create output folder");

  const auto t_start = std::chrono::steady_clock::now();
  std::vector<Pose> poses(n);
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex err_mutex;
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        const hallway::HallwayFrame f = renderer.render(trial.gait, trial.frame_time(i), i);
        poses[i] = f.T_world_camera;
        cv::Mat rgb(f.color.height(), f.color.width(), CV_8UC3, const_cast<std::uint8_t*>(f.color.data()));
        cv::Mat bgr;
        cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
        cv::Mat depth(f.depth.height(), f.depth.width(), CV_16UC1, const_cast<std::uint16_t*>(f.depth.data()));
        char name[32];
        std::snprintf(name, sizeof name, "%06zu.png", i);
        write_png(out / "rgb" / name, bgr);
        write_png(out / "depth" / name, depth);
      } catch (...) {
        std::lock_guard<std::mutex> lock(err_mutex);
        if (!error) error = std::current_exception();
        failed = true;
        next = n;
      }
      ++done;
    }
  };
  unsigned threads = resolve_threads(a.threads);
  threads = unsigned(std::min<std::size_t>(threads, n));
  std::vector<std::thread> pool;
  for (unsigned k = 0; k < threads; ++k) pool.emplace_back(worker);
  {
    Progress progress("rendering " + trial.name, n);
    while (done.load() < n && !failed.load()) {
      progress.update(done.load());
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    for (auto& t : pool) t.join();
    progress.update(done.load());
    progress.finish();
  }
  if (error) std::rethrow_exception(error);

  std::ostringstream rgb_txt, depth_txt;
  rgb_txt << "# color images\n# synthetic hallway trial " << trial.name << ", seed " << trial.seed
          << "\n# timestamp filename\n";
  depth_txt << "# depth maps (16-bit PNG, 5000 units per metre, 0 = no depth)\n# synthetic hallway trial "
            << trial.name << ", seed " << trial.seed << "\n# timestamp filename\n";
  Trajectory gt;
  for (std::size_t i = 0; i < n; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06zu.png", i);
    const std::string t = stamp(trial.frame_time(i));
    rgb_txt << t << " rgb/" << name << '\n';
    depth_txt << t << " depth/" << name << '\n';
    gt.push_back(trial.frame_time(i), poses[i]);
  }
  write_text(out / "rgb.txt", rgb_txt.str());
  write_text(out / "depth.txt", depth_txt.str());
  {
    std::ostringstream g;
    g << "# ground truth trajectory: T_world_camera at mid-exposure (world: the hallway frame, x down the hallway)\n"
         "# timestamp tx ty tz qx qy qz qw\n";
    write_tum(g, gt);
    write_text(out / "groundtruth.txt", g.str());
  }
  const PinholeIntrinsics k = renderer.intrinsics();
  nlohmann::json kj = {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"width", k.width}, {"height", k.height}};
  write_text(out / "intrinsics.json", kj.dump(2) + "\n");
  write_text(out / "hallway.json", describe(trial, n, a.variant).dump(2) + "\n");
  {
    std::vector<Mark> marks;
    for (const std::size_t i : trial.mark_frames(a.mark_spacing_m))
      marks.push_back({i, trial.frame_time(i), Eigen::Vector3d(poses[i].translation())});
    std::ostringstream h;
    h << "tape marks every " << a.mark_spacing_m << " m along the walk (x = 0, " << a.mark_spacing_m
      << ", ... m), synthetic hallway trial " << trial.name << ", seed " << trial.seed << "\n"
      << "frame_index: the first frame at or past the mark; x y z: the exact ground-truth camera position at that "
         "frame (groundtruth.txt's), hallway frame [m]\n"
      << "frame_index timestamp x y z";
    write_marks(out / "marks.txt", marks, h.str());
  }

  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (!a.quiet)
    std::printf("%s: %zu frames (%.1f m at %.2f m/s, %d sub-frames), %.1f s (%.1f ms/frame, %u threads) -> %s\n",
                trial.name.c_str(), n, trial.hall.length_m, trial.gait.speed_mps, trial.sensor.subframes, secs,
                1000.0 * secs / double(n), threads, a.out_dir.c_str());
}

}  // namespace

void add_synth_command(CLI::App& app) {
  CLI::App* synth = app.add_subcommand("synth", "Render synthetic benchmark recordings with exact ground truth");
  synth->require_subcommand(1);
  auto a = std::make_shared<SynthHallwayArgs>();
  CLI::App* cmd = synth->add_subcommand(
      "hallway", "The IFS paper's canine hallway trials (Table 1) as a TUM folder: a plain hallway, a Kinect on a "
                 "dog's harness looking up and back, gait roll, motion blur over the exposure");
  cmd->add_option("--out", a->out_dir, "Output folder (rgb.txt, depth.txt, groundtruth.txt, intrinsics.json, hallway.json, marks.txt)")
      ->required();
  cmd->add_option("--trial", a->trial, "slow1 | slow2 | medium1 | medium2 | fast1 | fast2 | cart")
      ->capture_default_str()
      ->check(CLI::IsMember({"slow1", "slow2", "medium1", "medium2", "fast1", "fast2", "cart"}));
  cmd->add_option("--speed", a->speed, "Custom dog speed [m/s] instead of a trial's")->check(positive());
  cmd->add_option("--length", a->length_m, "Distance walked [m]")->capture_default_str()->check(positive());
  cmd->add_option("--mark-spacing", a->mark_spacing_m,
                  "Tape marks on the floor every so many metres along the walk, the first at the start: marks.txt "
                  "gives each one's frame (the first at or past it) and the exact camera position there, for ifs eval "
                  "waypoints")
      ->capture_default_str()
      ->check(positive());
  cmd->add_option("--seed", a->seed, "Seed of the gait phase, textures and noise")->capture_default_str();
  cmd->add_option("--subframes", a->subframes, "Renders averaged over the exposure (1: no blur)")
      ->capture_default_str()
      ->check(whole(1, 64));
  cmd->add_option("--exposure", a->exposure_ms, "Exposure [ms]")->capture_default_str()->check(in_range(0.0, 100.0));
  cmd->add_flag("--no-depth-noise", a->no_depth_noise, "Exact depth (range limits still apply)");
  cmd->add_option("--color-noise", a->color_noise, "Color sensor noise sigma [8-bit levels] (default 1.5; over --variant)")
      ->check(in_range(0.0, 50.0));
  cmd->add_option("--featureless-start", a->featureless_start_m, "Start of the plain stretch [m] (default 0.55 length)")
      ->check(non_negative());
  cmd->add_option("--featureless-length", a->featureless_length_m, "Length of the plain stretch [m] (default 7; over --variant)")
      ->check(non_negative());
  // Variation knobs: a named variant, each single option overriding it (all recorded in hallway.json).
  cmd->add_option("--variant", a->variant,
                  "Hallway variant: default (the paper-like hallway) | plain (low-contrast walls, no notice boards, "
                  "doors every 12 m, 14 m bare stretch) | dim (darker, vignetting, more color noise) | sparse (few "
                  "boards and doors) | noisy (2x depth noise, more color noise)")
      ->capture_default_str();
  cmd->add_option("--wall-contrast", a->wall_contrast, "Scale on the wall paint and scuff texture (default 1; 0: flat)");
  cmd->add_option("--scuff-density", a->scuff_density, "Share of wall cells with a scuff mark, 0..1 (default 0.125)");
  cmd->add_option("--poster-spacing", a->poster_spacing_m, "Notice boards every so many metres (default 6; 0: none)");
  cmd->add_option("--door-spacing", a->door_spacing_m, "Doors every so many metres on each wall (default 6; 0: none)");
  cmd->add_flag("--no-doors", a->no_doors, "No doors (nor room plates)");
  cmd->add_flag("--no-lights", a->no_lights, "Ceiling lights off: unlit fixtures, even light");
  cmd->add_option("--brightness", a->brightness, "Global color gain before the noise (default 1; < 1 dim)");
  cmd->add_option("--vignetting", a->vignetting, "Corner fall-off of the color, 0..1 (default 0)");
  cmd->add_option("--depth-noise-scale", a->depth_noise_scale, "Scale on the depth noise sigma (default 1)");
  cmd->add_option("--wall-gray", a->wall_gray, "Wall paint lightness, 0..1 (default 0.74)");
  cmd->add_option("--wall-tint", a->wall_tint, "Wall paint red/green and blue/green (default 1.04 0.90)")->expected(2);
  cmd->add_flag("--seeded-layout", a->seeded_layout,
                "The seed also places the doors and boards and draws the papers (the non-default variants' choice)");
  cmd->add_flag("--fixed-layout", a->fixed_layout, "Doors and boards on the fixed grid (the default variant's)");
  cmd->add_flag("--print-spec", a->print_spec, "Print the hallway.json the options give and render nothing");
  cmd->add_option("--threads", a->threads, "Render threads (0: all cores)")->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "Print nothing on success");
  cmd->callback([a] { run_synth_hallway(*a); });
}

}  // namespace ifs::cli
