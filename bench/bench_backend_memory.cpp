// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Resident memory over a long stream with the mapping back-end: 7scenes-seq played PASSES times
// in a row (10 passes: 10,000 frames; each pass starts where the camera started, so every pass
// after the first is a tracking break and a re-join or a new piece, and revisits the scene:
// loops). Samples the resident set every 1000 frames with the keyframe count, and prints the
// growth per keyframe next to what run.json states per keyframe (features and cloud kept by the
// graph, plus the model's pixels). Configurations: the defaults (back-end and mesh), and the
// back-end off (odometry alone, no model) for comparison.
//
//   ifs_bench_backend_memory [DATA_DIR] [--passes P] [--only defaults|odometry]
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ifs/odometry/odometry.hpp>

namespace {

using namespace ifs;

// Resident set size [MB] from /proc/self/statm.
double rss_mb() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return double(resident) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

// The input played `passes` times: frame indices and timestamps continue from pass to pass.
class RepeatedSource : public FrameSource {
 public:
  RepeatedSource(std::string input, SourceConfig config, std::size_t passes)
      : input_(std::move(input)), config_(std::move(config)), passes_(passes) {}

  std::optional<Frame> next() override {
    while (pass_ < passes_) {
      if (!src_) src_ = open_input(input_, config_);
      if (std::optional<Frame> f = src_->next()) {
        if (pass_ == 0) per_pass_ = std::max(per_pass_, f->index + 1), duration_ = std::max(duration_, f->timestamp_s);
        f->index += pass_ * per_pass_;
        f->timestamp_s += double(pass_) * (duration_ + 1.0);
        return f;
      }
      src_.reset();
      ++pass_;
    }
    return std::nullopt;
  }
  std::string kind() const override { return "repeated " + input_; }
  double fps() const override { return src_ ? src_->fps() : 0.0; }

 private:
  std::string input_;
  SourceConfig config_;
  std::size_t passes_, pass_ = 0, per_pass_ = 0;
  double duration_ = 0.0;
  std::unique_ptr<FrameSource> src_;
};

void run(const std::string& name, const std::string& input, std::size_t passes, PipelineConfig config) {
  RepeatedSource src(input, config.source, passes);
  std::size_t keyframes = 0;
  struct Sample {
    std::size_t frames, keyframes;
    double rss;
  };
  std::vector<Sample> samples;
  OdometryCallbacks cb;
  cb.step = [&](const StepOutput& o) { keyframes += o.keyframes.size(); };
  cb.progress = [&](std::size_t done, std::optional<std::size_t>) {
    if (done % 1000 == 0) {
      samples.push_back({done, keyframes, rss_mb()});
      std::fprintf(stderr, "%s: %zu frames, %zu keyframes, %.1f MB\n", name.c_str(), done, keyframes, rss_mb());
    }
  };
  const OdometryRun r = run_odometry(src, config, cb);
  std::printf("\n### %s (%zu passes)\n\n| frames | keyframes | RSS MB |\n|---|---|---|\n", name.c_str(), passes);
  for (const Sample& s : samples) std::printf("| %zu | %zu | %.1f |\n", s.frames, s.keyframes, s.rss);
  if (samples.size() >= 2) {
    const Sample& a = samples[1];  // after the first 2000 frames: the process and the window are warm
    const Sample& b = samples.back();
    const double per_kf = b.keyframes > a.keyframes ? (b.rss - a.rss) * 1024.0 * 1024.0 / double(b.keyframes - a.keyframes) : 0.0;
    std::printf("\ngrowth from %zu to %zu frames: %+.1f MB over %zu keyframes = %.0f bytes per keyframe\n", a.frames,
                b.frames, b.rss - a.rss, b.keyframes - a.keyframes, per_kf);
  }
  if (r.backend && !r.keyframes.empty()) {
    const double kf = double(r.keyframes.size());
    std::printf("stated: graph's features and clouds %.0f bytes per keyframe, the graph itself %.0f bytes per keyframe, "
                "%zu pieces, %zu optimisations\n",
                double(r.backend->keyframe_bytes) / kf, double(r.backend->graph_bytes) / kf, r.backend->pieces,
                r.backend->optimizations);
  }
  if (r.mesh_stats) std::printf("mesh: %zu keyframes fused, volume %.1f MB\n", r.mesh_stats->keyframes,
                                double(r.mesh_stats->memory_bytes) / (1024.0 * 1024.0));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = std::getenv("IFS_DATA_DIR") ? std::getenv("IFS_DATA_DIR") : IFS_BENCH_DATA_DIR;
  std::size_t passes = 10;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--passes" && i + 1 < argc) passes = std::size_t(std::max(1L, std::atol(argv[++i])));
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else if (!a.empty() && a[0] != '-') data = a;
    else {
      std::fprintf(stderr, "usage: ifs_bench_backend_memory [DATA_DIR] [--passes P] [--only defaults|odometry]\n");
      return 2;
    }
  }
  const std::string input = data + "/7scenes-seq";
  try {
    std::printf("# 7scenes-seq x %zu, pixels per kept model keyframe: every %d-th in u and v\n", passes,
                PipelineConfig{}.mesh_pixel_step);
    if (only.empty() || only == "defaults") run("defaults", input, passes, PipelineConfig{});
    if (only.empty() || only == "odometry") {
      PipelineConfig c;
      c.backend.loops = c.backend.rejoin = c.backend.optimize = false;
      c.backend.local_edges = 0;
      c.map = false;
      run("odometry alone, no model", input, passes, c);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ifs_bench_backend_memory: %s\n", e.what());
    return 1;
  }
  return 0;
}
