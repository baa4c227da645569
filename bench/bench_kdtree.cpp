// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The ICP estimators' nearest-neighbour index on real 7-Scenes clouds: the core's KdTree3
// against FLANN's single KD-tree (FlannKdTree3) and nanoflann (NanoflannKdTree3), all exact.
//
//   ifs_bench_kdtree [--benchmark_filter=...]     (data: $IFS_DATA_DIR/7scenes-seq)
//
// The workload is ICP's: the origin cloud (3000 points, cloud_from_depth's defaults) indexed
// once, then 3000 candidate points looked up per iteration within the correspondence distance
// (0.25 m at the start of the coarse-to-fine schedule, 0.08 m at its end), and GICP's
// covariances (20 nearest neighbours of every point). The full-resolution case indexes every
// valid depth pixel of a frame (about 250k points). Registrations run on four real pairs from
// identity, as `ifs run --estimator icp|plane-icp|gicp` does: `prepare` builds a frame's
// cloud with what the estimator needs and the index over it (once per frame in the pipeline),
// `register` a candidate against a prepared origin (about 2.4 times per frame with IFS N=30);
// both do all four pairs per benchmark iteration.
// `nearest/.../leaf:N` builds the index with leaf size N instead of its default (KdTree3 8,
// FLANN and nanoflann 10).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include <ifs/registration/icp.hpp>
#include <ifs/registration/point_cloud.hpp>
#include <ifs/flann/flann_kdtree.hpp>
#include <ifs/opencv/folder_sources.hpp>
#ifdef IFS_BENCH_HAVE_NANOFLANN
#include <ifs/nanoflann/nanoflann_kdtree.hpp>
#endif

namespace {

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("IFS_DATA_DIR"); env && *env) return env;
  return IFS_BENCH_DATA_DIR;
}

const std::vector<std::pair<int, int>> kPairs = {{0, 10}, {100, 110}, {300, 310}, {700, 710}};

std::map<int, ifs::Frame> g_frames;  // the frames of kPairs
ifs::PointCloud g_origin, g_candidate, g_full;  // frames 0 and 10 (3000 points), frame 0 (all)

bool load() {
  std::unique_ptr<ifs::FrameSource> src;
  try {
    src = ifs::open_7scenes((data_dir() / "7scenes-seq").string());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return false;
  }
  std::map<int, bool> wanted;
  for (const auto& [a, b] : kPairs) wanted[a] = wanted[b] = true;
  const int last = wanted.rbegin()->first;
  for (int i = 0; i <= last; ++i) {
    std::optional<ifs::Frame> f = src->next();
    if (!f) {
      std::fprintf(stderr, "7scenes-seq ends before frame %d\n", last);
      return false;
    }
    if (wanted.count(i)) g_frames.emplace(i, std::move(*f));
  }
  ifs::CloudSettings cs;
  g_origin = ifs::cloud_from_depth(g_frames.at(0), cs);
  g_candidate = ifs::cloud_from_depth(g_frames.at(10), cs);
  cs.max_points = 0;
  cs.normals = false;
  g_full = ifs::cloud_from_depth(g_frames.at(0), cs);
  return true;
}

template <class Index>
void build(benchmark::State& state, const ifs::PointCloud* cloud) {
  for (auto _ : state) {
    Index idx;
    idx.build(cloud->points);
    benchmark::DoNotOptimize(idx.size());
  }
  state.counters["points"] = double(cloud->size());
}

/// One ICP iteration's lookups: every candidate point within `radius_m` of the indexed cloud.
/// `leaf` > 0: the index is built with that leaf size (else with its default).
template <class Index>
void nearest(benchmark::State& state, const ifs::PointCloud* cloud, double radius_m, int leaf) {
  Index idx;
  if (leaf > 0)
    idx.build(cloud->points, leaf);
  else
    idx.build(cloud->points);
  const double r2 = radius_m * radius_m;
  std::size_t found = 0, runs = 0;
  for (auto _ : state) {
    for (const auto& q : g_candidate.points) {
      double d2 = 0.0;
      found += idx.nearest(q, r2, d2) >= 0;
    }
    ++runs;
  }
  state.counters["queries"] = double(g_candidate.size());
  state.counters["found"] = double(found) / double(runs);
}

/// GICP's covariance lookups: the 20 nearest neighbours of each of the cloud's points.
template <class Index>
void knn20(benchmark::State& state) {
  Index idx;
  idx.build(g_origin.points);
  for (auto _ : state)
    for (const auto& q : g_origin.points) benchmark::DoNotOptimize(idx.knn(q, 20).data());
  state.counters["queries"] = double(g_origin.size());
}

/// Per benchmark iteration: the origin frames of all kPairs (time per frame = time / 4).
template <class Estimator>
void prepare(benchmark::State& state) {
  const Estimator est;
  for (auto _ : state)
    for (const auto& pair : kPairs) {
      const auto p = est.make_prepared(g_frames.at(pair.first));
      benchmark::DoNotOptimize(p.tree().size());
    }
  state.counters["frames"] = double(kPairs.size());
}

/// Per benchmark iteration: all kPairs registered (time per registration = time / 4).
template <class Estimator>
void register_pairs(benchmark::State& state) {
  const Estimator est;
  std::vector<typename Estimator::Prepared> origins;
  std::vector<ifs::PointCloud> cands;
  for (const auto& [a, b] : kPairs) {
    origins.push_back(est.make_prepared(g_frames.at(a)));
    cands.push_back(est.make_cloud(g_frames.at(b)));
  }
  std::size_t valid = 0, iterations = 0;
  for (auto _ : state) {
    valid = iterations = 0;
    for (std::size_t k = 0; k < kPairs.size(); ++k) {
      const ifs::RigidResult r = est.register_prepared(origins[k], cands[k]);
      valid += r.valid;
      iterations += std::size_t(r.iterations);
    }
  }
  state.counters["pairs"] = double(kPairs.size());
  state.counters["valid"] = double(valid);
  state.counters["icp_iterations"] = double(iterations);
}

template <class Index>
void register_index(const std::string& name) {
  benchmark::RegisterBenchmark(("build/3000/" + name).c_str(), build<Index>, &g_origin)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("nearest/3000/r0.25/" + name).c_str(), nearest<Index>, &g_origin, 0.25, 0)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("nearest/3000/r0.08/" + name).c_str(), nearest<Index>, &g_origin, 0.08, 0)
      ->Unit(benchmark::kMicrosecond);
  for (int leaf : {4, 16, 32})
    benchmark::RegisterBenchmark(("nearest/3000/r0.08/" + name + "/leaf:" + std::to_string(leaf)).c_str(),
                                 nearest<Index>, &g_origin, 0.08, leaf)
        ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("knn20/3000/" + name).c_str(), knn20<Index>)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("build/full/" + name).c_str(), build<Index>, &g_full)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("nearest/full/r0.08/" + name).c_str(), nearest<Index>, &g_full, 0.08, 0)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("prepare/icp/" + name).c_str(), prepare<ifs::BasicIcpPointToPoint<Index>>)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("prepare/gicp/" + name).c_str(), prepare<ifs::BasicGeneralizedIcp<Index>>)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("register/icp/" + name).c_str(), register_pairs<ifs::BasicIcpPointToPoint<Index>>)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("register/plane-icp/" + name).c_str(), register_pairs<ifs::BasicIcpPointToPlane<Index>>)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("register/gicp/" + name).c_str(), register_pairs<ifs::BasicGeneralizedIcp<Index>>)
      ->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (!load()) return 1;
  std::printf("clouds: origin %zu, candidate %zu, full resolution %zu points\n", g_origin.size(), g_candidate.size(),
              g_full.size());
  register_index<ifs::KdTree3>("kdtree3");
  register_index<ifs::FlannKdTree3>("flann");
#ifdef IFS_BENCH_HAVE_NANOFLANN
  register_index<ifs::NanoflannKdTree3>("nanoflann");
#endif
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
