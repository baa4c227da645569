// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The TSDF model's cost on 7scenes-seq: every K-th frame (default 12: about the 80 keyframes
// `ifs run` keeps) at its ground-truth pose, reduced as `ifs run` reduces the keyframes it keeps
// for the model (model_frame, every 2nd pixel), with the voxel and truncation `ifs run` picks
// (mesh_tsdf_settings). Integrates them ROUNDS times for each thread count and prints the
// seconds of integration and extraction per round (median), with a checksum of the field and
// the mesh's size, which must not depend on the thread count.
//
//   ifs_bench_tsdf [DATA_DIR] [--every K] [--rounds R] [--threads N,M,...]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <ifs/io/redwood_log.hpp>
#include <ifs/mapping/mesh_settings.hpp>
#include <ifs/mapping/tsdf.hpp>
#include <ifs/odometry/odometry.hpp>

namespace {

using namespace ifs;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

std::vector<unsigned> parse_list(const char* s) {
  std::vector<unsigned> out;
  for (const char* p = s; *p;) {
    char* end = nullptr;
    const unsigned long v = std::strtoul(p, &end, 10);
    if (end == p) break;
    out.push_back(unsigned(v));
    p = *end == ',' ? end + 1 : end;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = IFS_BENCH_DATA_DIR;
  if (const char* e = std::getenv("IFS_DATA_DIR")) data = e;
  std::size_t every = 12;
  int rounds = 3;
  std::vector<unsigned> thread_counts{1, 2};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--every" && i + 1 < argc) every = std::max(1ul, std::strtoul(argv[++i], nullptr, 10));
    else if (a == "--rounds" && i + 1 < argc) rounds = std::max(1, std::atoi(argv[++i]));
    else if (a == "--threads" && i + 1 < argc) thread_counts = parse_list(argv[++i]);
    else if (a.rfind("--", 0) != 0) data = a;
    else {
      std::fprintf(stderr, "usage: ifs_bench_tsdf [DATA_DIR] [--every K] [--rounds R] [--threads N,M,...]\n");
      return 2;
    }
  }
  try {
    const std::string seq = data + "/7scenes-seq";
    SourceConfig sc;
    std::unique_ptr<FrameSource> src = open_input(seq, sc);
    std::vector<Frame> frames;
    std::vector<Pose> poses;
    std::vector<float> depths;
    for (std::size_t n = 0;; ++n) {
      std::optional<Frame> f = src->next();
      if (!f) break;
      if (n % every != 0) continue;
      char name[64];
      std::snprintf(name, sizeof name, "/frame-%06zu.pose.txt", f->index);
      poses.push_back(read_pose_matrix(seq + name));
      frames.push_back(model_frame(*f, 2));
      add_depth_samples(frames.back(), depths);
    }
    const TsdfSettings base = mesh_tsdf_settings(depths);
    std::printf("# ifs_bench_tsdf: %zu frames of %s (every %zu-th, every 2nd pixel), voxel %.3f m, truncation %.3f m, %u cores\n",
                frames.size(), seq.c_str(), every, base.voxel_m, base.truncation_m, std::thread::hardware_concurrency());
    std::printf("| threads | integrate s | per frame ms | extract s | blocks | vertices | triangles | field checksum |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (const unsigned t : thread_counts) {
      std::vector<double> integ, extract;
      double checksum = 0.0;
      std::size_t blocks = 0, vertices = 0, triangles = 0;
      for (int r = 0; r < rounds; ++r) {
        TsdfSettings ts = base;
        ts.threads = int(t);
        TsdfVolume volume(ts);
        auto t0 = Clock::now();
        for (std::size_t i = 0; i < frames.size(); ++i) volume.integrate(frames[i], poses[i]);
        integ.push_back(since(t0));
        t0 = Clock::now();
        const TriangleMesh mesh = volume.extract_mesh();
        extract.push_back(since(t0));
        // The checksum: the sum of tsdf * weight over the mesh's vertices' colours is not enough
        // to tell a changed field; the mesh's vertex positions are (they interpolate the field).
        checksum = 0.0;
        for (const auto& v : mesh.vertices) checksum += double(v.x()) + 2.0 * double(v.y()) + 3.0 * double(v.z());
        blocks = volume.block_count();
        vertices = mesh.vertices.size();
        triangles = mesh.triangles.size();
      }
      std::printf("| %u | %.3f | %.2f | %.3f | %zu | %zu | %zu | %.6f |\n", t, median(integ),
                  1e3 * median(integ) / double(std::max<std::size_t>(1, frames.size())), median(extract), blocks, vertices,
                  triangles, checksum);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ifs_bench_tsdf: %s\n", e.what());
    return 1;
  }
  return 0;
}
