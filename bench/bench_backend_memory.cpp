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
//   ifs_bench_backend_memory [DATA_DIR] [--passes P] [--only defaults|odometry] [--threads N]
//
// Built with -DIFS_SANITIZE=address,undefined it is the soak of the reliability issue: the same
// 10,000 frames under ASan and UBSan, heap as ASan's allocator counts it.
#include <malloc.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define IFS_BENCH_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define IFS_BENCH_ASAN 1
#endif
#endif
#ifndef IFS_BENCH_ASAN
#define IFS_BENCH_ASAN 0
#endif
#if IFS_BENCH_ASAN
#include <sanitizer/allocator_interface.h>
#endif

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ifs/mapping/mesh_settings.hpp>
#include <ifs/odometry/odometry.hpp>

namespace {

using namespace ifs;

// The heap the program holds [MB] (glibc's mallinfo2: bytes in allocated chunks, mmapped ones
// included; under AddressSanitizer, whose allocator replaces glibc's, its count of the bytes
// allocated and not freed): the live data, without what the allocator keeps free inside the
// resident set (ASan's too: its quarantine of freed blocks, up to 256 MB by default).
double heap_mb() {
#if IFS_BENCH_ASAN
  return double(__sanitizer_get_current_allocated_bytes()) / (1024.0 * 1024.0);
#else
  const struct mallinfo2 m = mallinfo2();
  return double(m.uordblks + m.hblkhd) / (1024.0 * 1024.0);
#endif
}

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
        if (!model_pixel_bytes_) model_pixel_bytes_ = model_frame(*f, PipelineConfig{}.mesh_pixel_step).pixel_bytes();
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
  /// Bytes of one frame as a model keyframe keeps it (model_frame at the default pixel step).
  std::size_t model_pixel_bytes() const noexcept { return model_pixel_bytes_; }

 private:
  std::string input_;
  SourceConfig config_;
  std::size_t passes_, pass_ = 0, per_pass_ = 0, model_pixel_bytes_ = 0;
  double duration_ = 0.0;
  std::unique_ptr<FrameSource> src_;
};

void run(const std::string& name, const std::string& input, std::size_t passes, PipelineConfig config) {
  RepeatedSource src(input, config.source, passes);
  std::size_t keyframes = 0;
  struct Sample {
    std::size_t frames, keyframes;
    double rss, heap;
  };
  std::vector<Sample> samples;
  OdometryCallbacks cb;
  cb.step = [&](const StepOutput& o) { keyframes += o.keyframes.size(); };
  cb.progress = [&](std::size_t done, std::optional<std::size_t>) {
    if (done % 1000 == 0) {
      samples.push_back({done, keyframes, rss_mb(), heap_mb()});
      std::fprintf(stderr, "%s: %zu frames, %zu keyframes, RSS %.1f MB, heap %.1f MB\n", name.c_str(), done, keyframes,
                   samples.back().rss, samples.back().heap);
    }
  };
  const OdometryRun r = run_odometry(src, config, cb);
  std::printf("\n### %s (%zu passes)\n\n| frames | keyframes | RSS MB | heap MB |\n|---|---|---|---|\n", name.c_str(),
              passes);
  for (const Sample& s : samples) std::printf("| %zu | %zu | %.1f | %.1f |\n", s.frames, s.keyframes, s.rss, s.heap);
  if (samples.size() >= 2) {
    const Sample& a = samples[1];  // after the first 2000 frames: the process and the window are warm
    const Sample& b = samples.back();
    const double n = double(b.keyframes > a.keyframes ? b.keyframes - a.keyframes : 1);
    std::printf("\ngrowth from %zu to %zu frames over %zu keyframes: RSS %+.1f MB = %.0f bytes per keyframe, heap %+.1f MB = "
                "%.0f bytes per keyframe\n",
                a.frames, b.frames, b.keyframes - a.keyframes, b.rss - a.rss, (b.rss - a.rss) * 1048576.0 / n,
                b.heap - a.heap, (b.heap - a.heap) * 1048576.0 / n);
  }
  if (r.backend && !r.keyframes.empty()) {
    const double kf = double(r.keyframes.size());
    const double features = double(r.backend->keyframe_bytes) / kf, graph = double(r.backend->graph_bytes) / kf;
    const double pixels = r.mesh_stats || r.map ? double(src.model_pixel_bytes()) : 0.0;
    std::printf("stated per keyframe: features and cloud %.0f + the graph itself (nodes, edges, appearance index, "
                "candidates) %.0f + model pixels %.0f = %.0f bytes; %zu pieces, %zu optimisations\n",
                features, graph, pixels, features + graph + pixels, r.backend->pieces, r.backend->optimizations);
    // The run's own records, which grow with the frames (frames.csv, windows.csv, keyframes.txt rows).
    std::size_t records = r.frames.capacity() * sizeof(FrameRecord) + r.keyframes.capacity() * sizeof(KeyframeEvent) +
                          r.windows.capacity() * sizeof(WindowRecord) + r.breaks.capacity() * sizeof(TrackingBreak);
    for (const KeyframeEvent& k : r.keyframes) records += k.registration.inlier_indices.capacity() * sizeof(int);
    for (const WindowRecord& w : r.windows)
      records += w.frame_indices.capacity() * sizeof(std::size_t) + w.inliers.capacity() * sizeof(int) +
                 w.valid.capacity() / 8;
    std::printf("the run's records (frames, windows, keyframe events): %.0f bytes per keyframe\n", double(records) / kf);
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
  unsigned threads = PipelineConfig{}.threads;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--passes" && i + 1 < argc) passes = std::size_t(std::max(1L, std::atol(argv[++i])));
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else if (a == "--threads" && i + 1 < argc) threads = unsigned(std::max(0L, std::atol(argv[++i])));
    else if (!a.empty() && a[0] != '-') data = a;
    else {
      std::fprintf(stderr, "usage: ifs_bench_backend_memory [DATA_DIR] [--passes P] [--only defaults|odometry] [--threads N]\n");
      return 2;
    }
  }
  const std::string input = data + "/7scenes-seq";
  try {
    std::printf("# 7scenes-seq x %zu, pixels per kept model keyframe: every %d-th in u and v\n", passes,
                PipelineConfig{}.mesh_pixel_step);
    if (only.empty() || only == "defaults") {
      PipelineConfig c;
      c.threads = threads;
      run("defaults", input, passes, c);
    }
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
