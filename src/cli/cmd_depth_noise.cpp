// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs depth-noise INPUT --out DIR`: the evaluation paper's depth-noise study (its Fig. 1), the
// spread of the depth about a flat surface in view against distance (eval/depth_noise.hpp).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <ifs/core/depth_noise_model.hpp>
#include <ifs/core/error.hpp>
#include <ifs/eval/depth_noise.hpp>
#include <ifs/io/atomic_write.hpp>

#include "checks.hpp"
#include "commands.hpp"
#include "source_options.hpp"
#include "svg_plot.hpp"

namespace ifs::cli {

namespace {

namespace fs = std::filesystem;

struct DepthNoiseArgs {
  std::string input;
  std::string out_dir;
  SourceOptions source;
  DepthNoiseSettings study;
};

double mm(double m) { return m * 1e3; }

std::string plot_svg(const std::vector<DepthNoiseBin>& bins, const QuadraticNoise& fit) {
  std::vector<std::pair<double, double>> spatial, temporal, fitted, model;
  const DepthNoiseModel kinect;
  double z0 = 1e9, z1 = 0.0;
  for (const DepthNoiseBin& b : bins) {
    if (std::isfinite(b.spatial_sigma_m)) spatial.emplace_back(b.distance_m, mm(b.spatial_sigma_m));
    if (std::isfinite(b.temporal_sigma_m)) temporal.emplace_back(b.distance_m, mm(b.temporal_sigma_m));
    if (std::isfinite(b.spatial_sigma_m) || std::isfinite(b.temporal_sigma_m))
      z0 = std::min(z0, b.distance_m), z1 = std::max(z1, b.distance_m);
  }
  for (int i = 0; i <= 40 && z1 > z0; ++i) {
    const double z = z0 + (z1 - z0) * i / 40.0;
    if (fit.valid()) fitted.emplace_back(z, mm(fit.at(z)));
    model.emplace_back(z, mm(kinect.axial_sigma_m(z)));
  }
  SvgPlot plot(720, 420, "Depth noise against distance", "distance [m]", "sigma [mm]");
  plot.fit({spatial, temporal, fitted, model});
  if (!model.empty()) plot.line(model, "#999999", 1.2, "Kinect model (ifs's DepthNoiseModel)", true);
  if (!fitted.empty()) plot.line(fitted, series_color(0), 1.5, "fit to the spatial spread");
  plot.markers(spatial, series_color(0), 3.0, "about the plane, per frame");
  if (!temporal.empty()) plot.markers(temporal, series_color(1), 3.0, "over time, per pixel");
  return plot.str() + "\n";
}

void run_depth_noise(const DepthNoiseArgs& a) {
  std::unique_ptr<FrameSource> src = open_input(a.input, a.source);
  for (const std::string& n : src->notes()) std::fprintf(stderr, "ifs: note: %s\n", n.c_str());
  std::error_code ec;
  fs::create_directories(a.out_dir, ec);
  if (ec || !fs::is_directory(a.out_dir)) throw OutputError(a.out_dir, "cannot create output folder");

  DepthNoiseStudy study(a.study);
  Progress progress("fitting planes", src->size());
  std::size_t n = 0;
  nlohmann::json frames = nlohmann::json::array();
  while (auto f = src->next()) {
    const std::optional<DepthPlane> p = study.add(*f);
    nlohmann::json j{{"frame", f->index}, {"plane", bool(p)}};
    if (p) j["normal"] = {p->n.x(), p->n.y(), p->n.z()}, j["d_m"] = p->d, j["points"] = p->inliers;
    frames.push_back(std::move(j));
    progress.update(++n);
  }
  progress.finish();
  if (study.frames() == 0) throw InputError(a.input, "holds no frames in the range given");
  const std::vector<DepthNoiseBin> bins = study.bins();
  bool any = false;
  for (const DepthNoiseBin& b : bins) any = any || std::isfinite(b.spatial_sigma_m) || std::isfinite(b.temporal_sigma_m);
  if (!any)
    throw InputError(a.input, "no frame shows a flat surface over " +
                                  std::to_string(int(std::lround(100 * a.study.min_plane_share))) +
                                  "% of its depth pixels, and too few frames for the spread over time");
  if (study.planes() == 0)
    std::fprintf(stderr, "ifs: note: no frame shows a flat surface over %d%% of its depth pixels: the spread over "
                 "time only\n", int(std::lround(100 * a.study.min_plane_share)));
  const QuadraticNoise fit = DepthNoiseStudy::fit_quadratic(bins, false);
  const QuadraticNoise fit_t = DepthNoiseStudy::fit_quadratic(bins, true);
  std::string csv = "distance_m,spatial_sigma_m,spatial_samples,temporal_sigma_m,temporal_pixels\n";
  nlohmann::json jb = nlohmann::json::array();
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  for (const DepthNoiseBin& b : bins) {
    char line[160];
    std::snprintf(line, sizeof line, "%.3f,%s,%zu,%s,%zu\n", b.distance_m,
                  std::isfinite(b.spatial_sigma_m) ? std::to_string(b.spatial_sigma_m).c_str() : "",
                  b.spatial_samples, std::isfinite(b.temporal_sigma_m) ? std::to_string(b.temporal_sigma_m).c_str() : "",
                  b.temporal_pixels);
    csv += line;
    jb.push_back({{"distance_m", b.distance_m},
                  {"spatial_sigma_m", num(b.spatial_sigma_m)},
                  {"spatial_samples", b.spatial_samples},
                  {"temporal_sigma_m", num(b.temporal_sigma_m)},
                  {"temporal_pixels", b.temporal_pixels}});
  }
  auto fit_json = [](const QuadraticNoise& q) {
    return q.valid() ? nlohmann::json{{"c0_m", q.c(0)}, {"c1", q.c(1)}, {"c2_per_m", q.c(2)}} : nlohmann::json(nullptr);
  };
  nlohmann::json j{{"input", a.input},
                   {"frames", study.frames()},
                   {"frames_with_a_plane", study.planes()},
                   {"pixel_step", a.study.pixel_step},
                   {"bin_m", a.study.bin_m},
                   {"bins", jb},
                   {"fit_spatial", fit_json(fit)},
                   {"fit_temporal", fit_json(fit_t)},
                   {"per_frame", frames}};
  const fs::path out(a.out_dir);
  write_file(out / "depth_noise.csv", [&](std::ostream& o) { o << csv; });
  write_file(out / "depth_noise.json", [&](std::ostream& o) { o << j.dump(2) << '\n'; });
  write_file(out / "depth_noise.svg", [&](std::ostream& o) { o << plot_svg(bins, fit); });

  std::printf("%zu frames, a plane in %zu\n", study.frames(), study.planes());
  std::printf("%10s %14s %10s %14s %10s\n", "distance", "about plane", "samples", "over time", "pixels");
  for (const DepthNoiseBin& b : bins) {
    if (!std::isfinite(b.spatial_sigma_m) && !std::isfinite(b.temporal_sigma_m)) continue;
    auto cell = [](double v) { return std::isfinite(v) ? std::to_string(v * 1e3).substr(0, 6) + " mm" : std::string("-"); };
    std::printf("%8.2f m %14s %10zu %14s %10zu\n", b.distance_m, cell(b.spatial_sigma_m).c_str(), b.spatial_samples,
                cell(b.temporal_sigma_m).c_str(), b.temporal_pixels);
  }
  if (fit.valid())
    std::printf("fit: sigma(z) = %.4f + %.4f z + %.4f z^2 m (1 m: %.1f mm, 2 m: %.1f mm, 4 m: %.1f mm)\n", fit.c(0),
                fit.c(1), fit.c(2), mm(fit.at(1.0)), mm(fit.at(2.0)), mm(fit.at(4.0)));
  std::printf("wrote %s (depth_noise.csv, .json, .svg)\n", a.out_dir.c_str());
}

}  // namespace

void add_depth_noise_command(CLI::App& app) {
  auto a = std::make_shared<DepthNoiseArgs>();
  CLI::App* cmd = app.add_subcommand(
      "depth-noise", "The depth-noise study: spread of the depth about a flat surface in view against distance");
  cmd->add_option("INPUT", a->input, "Data-set folder or .oni file; a static view of a wall or floor is best")
      ->required();
  cmd->add_option("--out", a->out_dir, "Output folder (depth_noise.csv, .json, .svg)")->required();
  cmd->add_option("--pixel-step", a->study.pixel_step, "Every k-th pixel in u and v")
      ->capture_default_str()
      ->check(whole(1, 64));
  cmd->add_option("--bin", a->study.bin_m, "Distance bin [m]")->capture_default_str()->check(positive(10.0));
  cmd->add_option("--min-plane-share", a->study.min_plane_share, "Share of a frame's depth pixels its plane must hold")
      ->capture_default_str()
      ->check(positive(1.0));
  add_source_options(*cmd, a->source);
  cmd->callback([a] { run_depth_noise(*a); });
}

}  // namespace ifs::cli
