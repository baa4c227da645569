// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Feature extraction and descriptor matching on real 7-Scenes frames: time per frame for each
// feature type (1000 features) and per origin-candidate match for each matcher.
//
//   ifs_bench_features [--benchmark_filter=...]     (data: $IFS_DATA_DIR/7scenes-seq)
//
// Extraction cycles over frames 0..29. Matching runs as the pipeline does: origin frame 0
// against each of the next 30 frames in turn (so FLANN's cached origin index is built once
// per 30 matches), reported per match.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/flann/flann_matcher.hpp>
#include <ifs/opencv/feature_extractor.hpp>

namespace {

constexpr int kFrames = 31;  // frame 0 and its window of 30

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("IFS_DATA_DIR"); env && *env) return env;
  return IFS_BENCH_DATA_DIR;
}

std::vector<ifs::Frame> g_frames;

bool load_frames() {
  ifs::PinholeIntrinsics k;
  k.fx = k.fy = 585.0;
  k.cx = 320.0;
  k.cy = 240.0;
  k.width = 640;
  k.height = 480;
  for (int i = 0; i < kFrames; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%06d", i);
    const std::string stem = (data_dir() / "7scenes-seq" / name).string();
    const cv::Mat color = cv::imread(stem + ".color.jpg", cv::IMREAD_COLOR);
    const cv::Mat depth = cv::imread(stem + ".depth.png", cv::IMREAD_ANYDEPTH);
    if (color.empty() || depth.type() != CV_16UC1) {
      std::fprintf(stderr, "cannot read %s.{color.jpg,depth.png}\n", stem.c_str());
      return false;
    }
    ifs::FramePixels px;
    px.color = ifs::Image<std::uint8_t>(color.cols, color.rows, 3);
    for (int y = 0; y < color.rows; ++y)
      std::memcpy(px.color.data() + std::size_t(y) * color.cols * 3, color.ptr(y), std::size_t(color.cols) * 3);
    px.depth_raw = ifs::Image<std::uint16_t>(depth.cols, depth.rows, 1);
    for (int y = 0; y < depth.rows; ++y)
      std::memcpy(px.depth_raw.data() + std::size_t(y) * depth.cols, depth.ptr(y), std::size_t(depth.cols) * 2);
    g_frames.push_back(ifs::make_owning_frame(std::move(px), ifs::ColorOrder::kBGR, 0.001, k, std::size_t(i), i / 30.0));
  }
  return true;
}

void extract(benchmark::State& state, ifs::FeatureType type, int threads) {
  ifs::FeatureSettings s;
  s.type = type;
  const ifs::FeatureExtractor ex(s);
  const int saved_threads = cv::getNumThreads();
  if (threads > 0) cv::setNumThreads(threads);
  std::size_t i = 0, kept = 0, detected = 0, n = 0;
  for (auto _ : state) {
    const ifs::FrameFeatures f = ex.extract(g_frames[i++ % g_frames.size()]);
    kept += f.size();
    detected += f.detected;
    ++n;
    benchmark::DoNotOptimize(f.points.data());
  }
  cv::setNumThreads(saved_threads);
  state.counters["kept"] = double(kept) / double(n);
  state.counters["detected"] = double(detected) / double(n);
}

void sharpness(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ifs::image_sharpness(g_frames[i++ % g_frames.size()]));
}

/// Features of frames 0..30 for one type, extracted once.
const std::vector<ifs::FrameFeatures>& features_of(ifs::FeatureType type) {
  static std::vector<ifs::FrameFeatures> cache[5];
  std::vector<ifs::FrameFeatures>& v = cache[int(type)];
  if (v.empty()) {
    ifs::FeatureSettings s;
    s.type = type;
    const ifs::FeatureExtractor ex(s);
    for (const ifs::Frame& f : g_frames) v.push_back(ex.extract(f));
  }
  return v;
}

/// Origin frame 0 against candidates 1..30 in turn, one match per iteration.
template <class Matcher>
void match(benchmark::State& state, ifs::FeatureType type, const Matcher& matcher) {
  const std::vector<ifs::FrameFeatures>& f = features_of(type);
  std::size_t i = 0, matches = 0, n = 0;
  for (auto _ : state) {
    const std::vector<ifs::Match> m = matcher.match(f[0], f[1 + i++ % (f.size() - 1)]);
    matches += m.size();
    ++n;
    benchmark::DoNotOptimize(m.data());
  }
  state.counters["matches"] = double(matches) / double(n);
  state.counters["origin_rows"] = double(f[0].size());
}

}  // namespace

int main(int argc, char** argv) {
  if (!load_frames()) return 1;
  using ifs::FeatureType;
  for (FeatureType t : {FeatureType::kOrb, FeatureType::kSift, FeatureType::kAkaze, FeatureType::kBrisk,
                        FeatureType::kSurf}) {
    if (!ifs::feature_type_available(t)) continue;
    const std::string name = std::string("extract/") + ifs::feature_type_name(t);
    benchmark::RegisterBenchmark(name.c_str(), extract, t, 0)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((name + "/1thread").c_str(), extract, t, 1)->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("sharpness", sharpness)->Unit(benchmark::kMillisecond);

  static const ifs::BruteForceMatcher bf;
  static const ifs::BruteForceMatcher bf_mutual(ifs::MatcherSettings{0.8f, true});
  static const ifs::FlannMatcher flann_cached;
  ifs::FlannSettings per_candidate;
  per_candidate.cache_origin_index = false;
  static const ifs::FlannMatcher flann_per_candidate(per_candidate);
  ifs::FlannSettings mutual;
  mutual.matching.mutual = true;
  static const ifs::FlannMatcher flann_mutual(mutual);
  for (FeatureType t : {FeatureType::kOrb, FeatureType::kSift, FeatureType::kAkaze, FeatureType::kBrisk}) {
    const std::string p = std::string("match/") + ifs::feature_type_name(t) + "/";
    benchmark::RegisterBenchmark((p + "brute_force").c_str(),
                                 [t](benchmark::State& s) { match(s, t, bf); })->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((p + "brute_force_mutual").c_str(),
                                 [t](benchmark::State& s) { match(s, t, bf_mutual); })->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((p + "flann_cached_origin").c_str(),
                                 [t](benchmark::State& s) { match(s, t, flann_cached); })->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((p + "flann_per_candidate").c_str(),
                                 [t](benchmark::State& s) { match(s, t, flann_per_candidate); })->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((p + "flann_mutual").c_str(),
                                 [t](benchmark::State& s) { match(s, t, flann_mutual); })->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
