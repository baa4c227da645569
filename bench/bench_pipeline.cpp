// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The whole pipeline end to end on the real 7-Scenes sequence: source (JPEG + PNG decoding),
// ORB-1000 features, matching, RANSAC and selection, for IFS at N = 10, 30, 60 with the
// brute-force matcher, IFS N = 30 with FLANN, and the consecutive selector as the peer.
//
//   ifs_bench_pipeline [DATA_DIR] [--frames N] [--repeat R] [--only NAME] [--cv-threads T] [--json FILE]
//
// DATA_DIR holds 7scenes-seq/ (default: $IFS_DATA_DIR, else the configure-time IFS_DATA_DIR).
// Each configuration runs in a child process of its own, so that its peak resident memory
// (getrusage through wait4) is its own; resident memory is also sampled from /proc/self/statm
// after every 250 frames to show that it does not grow with the sequence length. With
// --repeat R the configurations run R times, interleaved, and the table shows the median.
// --cv-threads T sets OpenCV's thread count in each run (default: OpenCV's own, all cores).
// Prints a table and writes the figures as JSON (default bench_pipeline.json).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>

#include <ifs/eval/alignment.hpp>
#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/pipeline/decorators.hpp>
#include <ifs/pipeline/feature_store.hpp>
#include <ifs/pipeline/pipeline.hpp>
#include <ifs/pipeline/selectors.hpp>
#include <ifs/flann/flann_matcher.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/opencv/folder_sources.hpp>

#include "bench_util.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double resident_mb() {
  std::ifstream in("/proc/self/statm");
  long size = 0, resident = 0;
  in >> size >> resident;
  return double(resident) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

/// A source that times next() (the decoding of one color and one depth image).
struct TimedSource {
  std::unique_ptr<ifs::FrameSource> inner;
  double decode_s = 0.0;
  std::size_t read = 0;
  std::optional<ifs::Frame> next() {
    const auto t0 = Clock::now();
    std::optional<ifs::Frame> f = inner->next();
    decode_s += seconds_since(t0);
    read += f.has_value();
    return f;
  }
  std::optional<std::size_t> size() const { return inner->size(); }
  const ifs::Trajectory* ground_truth() const { return inner->ground_truth(); }
};

struct Config {
  std::string name;
  std::string selector;  // ifs | consecutive
  std::string matcher;   // bf | flann
  std::size_t window;
  bool paper_rule = false;  // IFS without ifs's verification and backtracking
};

const std::vector<Config> kConfigs = {
    {"ifs-N10-bf", "ifs", "bf", 10},       {"ifs-N30-bf", "ifs", "bf", 30},
    {"ifs-N60-bf", "ifs", "bf", 60},       {"ifs-N30-flann", "ifs", "flann", 30},
    {"ifs-N30-bf-paper", "ifs", "bf", 30, true}, {"consecutive-bf", "consecutive", "bf", 30},
};

template <class Matcher, class Selector>
json run_pipeline(const Config& c, const fs::path& seq, std::size_t frames, Matcher matcher) {
  ifs::FeatureSettings fset;  // ORB, 1000 features
  ifs::PipelineSettings ps;
  ps.window_size = c.window;
  ps.keep_keyframe_pixels = false;
  ps.backtrack = !c.paper_rule;
  Selector selector{};
  if constexpr (std::is_same_v<Selector, ifs::IfsSelector>) selector.verify.enabled = !c.paper_rule;
  ifs::RangeOptions range;
  range.last = frames - 1;
  TimedSource src{std::make_unique<ifs::RangeSource>(ifs::open_7scenes(seq.string()), range)};
  ifs::Pipeline<TimedSource, ifs::WindowFeatureStore<ifs::FeatureExtractor>, Matcher, Selector> p(
      std::move(src), ifs::WindowFeatureStore<ifs::FeatureExtractor>(ifs::FeatureExtractor(fset)), std::move(matcher),
      selector, ifs::RansacSvdEstimator{}, ps);

  ifs::Trajectory traj;
  json rss = json::array();
  std::size_t max_store = 0;
  const auto t0 = Clock::now();
  p.run([&](const ifs::StepOutput& o) {
    for (const auto& k : o.keyframes) traj.push_back(k.frame.timestamp_s, k.T_world_camera);
    max_store = std::max(max_store, p.store.size());
    if (p.source.read % 250 == 0 && p.source.read > 0 && (rss.empty() || rss.back()["frames"] != p.source.read))
      rss.push_back({{"frames", p.source.read}, {"rss_mb", resident_mb()}});
  });
  const double total = seconds_since(t0);
  const ifs::StageTimes& t = p.times();
  const double n = double(p.source.read);
  json j;
  j["config"] = c.name;
  j["selector"] = c.selector;
  j["matcher"] = c.matcher;
  j["window"] = c.window;
  j["paper_rule"] = c.paper_rule;
  j["frames"] = p.source.read;
  j["total_s"] = total;
  j["fps"] = n / total;
  j["fps_without_decode"] = n / (total - p.source.decode_s);
  const double other = total - p.source.decode_s - t.features_s - t.matching_s - t.ransac_s - t.selection_s;
  j["ms_per_frame"] = {{"decode", 1e3 * p.source.decode_s / n}, {"features", 1e3 * t.features_s / n},
                       {"matching", 1e3 * t.matching_s / n},   {"ransac", 1e3 * t.ransac_s / n},
                       {"selection", 1e3 * t.selection_s / n}, {"other", 1e3 * other / n},
                       {"total", 1e3 * total / n}};
  j["registrations"] = t.registrations;
  j["backtracks"] = t.backtracks;
  j["registrations_per_frame"] = double(t.registrations) / n;
  j["ms_per_registration"] = t.registrations ? 1e3 * (t.matching_s + t.ransac_s) / double(t.registrations) : 0.0;
  j["keyframes"] = traj.size();
  j["segments"] = p.segments();
  j["max_frames_in_store"] = max_store;
  j["opencv_threads"] = cv::getNumThreads();  // asked in the child: the parent never starts OpenCV's pool
  j["rss_samples"] = rss;
  if (const ifs::Trajectory* gt = p.source.ground_truth(); gt && !gt->empty()) {
    const ifs::AteResult ate = ifs::absolute_trajectory_error(*gt, traj);
    if (ate.valid) j["ate_rmse_m"] = ate.translation.rmse;
  }
  return j;
}

json run_config(const Config& c, const fs::path& seq, std::size_t frames) {
  ifs::MatcherSettings ms;  // ratio 0.8, no mutual check: the CLI's defaults
  if (c.matcher == "bf") {
    if (c.selector == "ifs") return run_pipeline<ifs::BruteForceMatcher, ifs::IfsSelector>(c, seq, frames, ifs::BruteForceMatcher(ms));
    return run_pipeline<ifs::BruteForceMatcher, ifs::ConsecutiveSelector>(c, seq, frames, ifs::BruteForceMatcher(ms));
  }
  ifs::FlannSettings fsett;
  fsett.matching = ms;
  if (c.selector == "ifs") return run_pipeline<ifs::FlannMatcher, ifs::IfsSelector>(c, seq, frames, ifs::FlannMatcher(fsett));
  return run_pipeline<ifs::FlannMatcher, ifs::ConsecutiveSelector>(c, seq, frames, ifs::FlannMatcher(fsett));
}

/// Runs `c` in a child process (bench_util.hpp): its JSON, peak RSS and CPU time come back.
json run_in_child(const Config& c, const fs::path& seq, std::size_t frames, int cv_threads) {
  json j = ifs::bench::run_in_child(c.name, [&] {
    if (cv_threads > 0) cv::setNumThreads(cv_threads);
    return run_config(c, seq, frames);
  });
  // CPU time of the child (all its threads): less sensitive than wall time to other load.
  j["fps_per_cpu_s"] = double(j["frames"]) / double(j["cpu_s"]);
  return j;
}

using ifs::bench::loadavg;
using ifs::bench::median;

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "ifs_bench_pipeline: %s\nusage: ifs_bench_pipeline [DATA_DIR] [--frames N] [--repeat R] "
                       "[--only NAME] [--cv-threads T] [--json FILE]\n", why.c_str());
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  fs::path data = IFS_BENCH_DATA_DIR;
  if (const char* env = std::getenv("IFS_DATA_DIR"); env && *env) data = env;
  std::size_t frames = 1000, repeat = 1;
  int cv_threads = 0;
  std::string only, json_path = "bench_pipeline.json";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool v = i + 1 < argc;
    if (a == "--frames" && v) frames = std::size_t(std::max(1L, std::atol(argv[++i])));
    else if (a == "--repeat" && v) repeat = std::size_t(std::max(1L, std::atol(argv[++i])));
    else if (a == "--only" && v) only = argv[++i];
    else if (a == "--cv-threads" && v) cv_threads = std::max(1, std::atoi(argv[++i]));
    else if (a == "--json" && v) json_path = argv[++i];
    else if (!a.empty() && a[0] != '-') data = a;
    else usage("unexpected argument '" + a + "'");
  }
  const fs::path seq = data / "7scenes-seq";
  if (!fs::is_directory(seq)) usage(seq.string() + " is not a folder");

  // Warm the page cache so that the first configuration does not pay for the disk.
  {
    std::vector<char> buf(1 << 20);
    for (const auto& e : fs::directory_iterator(seq)) {
      std::ifstream in(e.path(), std::ios::binary);
      while (in.read(buf.data(), std::streamsize(buf.size())) || in.gcount() > 0) {
      }
    }
  }

  json machine = ifs::bench::machine_description();
  std::printf("ifs_bench_pipeline: %s, %zu frames, %zu repeat(s); cpu%s, %u threads, load %s\n", seq.c_str(), frames,
              repeat, machine["cpu"].get<std::string>().c_str(), std::thread::hardware_concurrency(),
              machine["loadavg_start"].get<std::string>().c_str());

  std::vector<Config> configs;
  for (const auto& c : kConfigs)
    if (only.empty() || c.name == only) configs.push_back(c);
  if (configs.empty()) usage("no configuration named '" + only + "'");

  // Rounds: every configuration once per round, the starting one rotating from round to round.
  std::vector<std::vector<json>> runs(configs.size(), std::vector<json>(repeat));
  try {
    for (std::size_t r = 0; r < repeat; ++r)
      for (std::size_t k = 0; k < configs.size(); ++k) {
        const std::size_t i = (k + r) % configs.size();
        runs[i][r] = run_in_child(configs[i], seq, frames, cv_threads);
        std::fprintf(stderr, "  round %zu %-16s %6.1f fps, %6.1f frames per CPU second\n", r + 1,
                     configs[i].name.c_str(), double(runs[i][r]["fps"]), double(runs[i][r]["fps_per_cpu_s"]));
      }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ifs_bench_pipeline: %s\n", e.what());
    return 1;
  }
  machine["loadavg_end"] = loadavg();

  // The peer: each run's fps relative to the consecutive selector's in the same round.
  std::size_t peer = configs.size();
  for (std::size_t i = 0; i < configs.size(); ++i)
    if (configs[i].name == "consecutive-bf") peer = i;

  // The median run of each configuration (by end-to-end fps).
  json results = json::array();
  for (std::size_t i = 0; i < configs.size(); ++i) {
    if (peer < configs.size()) {
      std::vector<double> ratio, ratio_cpu;
      for (std::size_t r = 0; r < repeat; ++r) {
        ratio.push_back(double(runs[i][r]["fps"]) / double(runs[peer][r]["fps"]));
        ratio_cpu.push_back(double(runs[i][r]["fps_per_cpu_s"]) / double(runs[peer][r]["fps_per_cpu_s"]));
        runs[i][r]["fps_vs_consecutive_same_round"] = ratio.back();
      }
      for (auto& x : runs[i]) x["fps_vs_consecutive_median"] = median(ratio);
      for (auto& x : runs[i]) x["fps_per_cpu_s_vs_consecutive_median"] = median(ratio_cpu);
    }
    std::vector<json> rs = runs[i];
    std::sort(rs.begin(), rs.end(), [](const json& a, const json& b) { return double(a["fps"]) < double(b["fps"]); });
    json m = rs[rs.size() / 2];
    std::vector<double> fps;
    for (const auto& x : runs[i]) fps.push_back(x["fps"]);
    m["fps_median"] = median(fps);
    m["fps_min"] = *std::min_element(fps.begin(), fps.end());
    m["fps_max"] = *std::max_element(fps.begin(), fps.end());
    m["fps_all"] = fps;
    std::vector<double> cpu_fps;
    for (const auto& x : runs[i]) cpu_fps.push_back(x["fps_per_cpu_s"]);
    m["fps_per_cpu_s_median"] = median(cpu_fps);
    results.push_back(m);
  }

  std::printf("\n%-15s %6s %6s %6s %6s | %6s %6s %6s %6s %6s %6s | %6s %5s %4s %7s %7s\n", "config", "fps", "x cons",
              "fps/cpu", "x cons",
              "decode", "feat", "match", "ransac", "select", "other", "reg/f", "ms/rg", "kf", "ATE m", "peakMB");
  for (const auto& r : results) {
    const auto& ms = r["ms_per_frame"];
    const double ratio = r.contains("fps_vs_consecutive_median") ? double(r["fps_vs_consecutive_median"]) : 0.0;
    const double ratio_cpu =
        r.contains("fps_per_cpu_s_vs_consecutive_median") ? double(r["fps_per_cpu_s_vs_consecutive_median"]) : 0.0;
    std::printf("%-15s %6.1f %6.2f %6.1f %6.2f | %6.2f %6.2f %6.2f %6.2f %6.3f %6.2f | %6.2f %5.2f %4zu %7.4f %7.1f\n",
                r["config"].get<std::string>().c_str(), double(r["fps_median"]), ratio,
                double(r["fps_per_cpu_s_median"]), ratio_cpu, double(ms["decode"]),
                double(ms["features"]), double(ms["matching"]), double(ms["ransac"]), double(ms["selection"]),
                double(ms["other"]), double(r["registrations_per_frame"]), double(r["ms_per_registration"]),
                std::size_t(r["keyframes"]), r.contains("ate_rmse_m") ? double(r["ate_rmse_m"]) : -1.0,
                double(r["peak_rss_mb"]));
  }
  std::printf("(fps: median over the rounds, end to end; x cons: median over the rounds of the ratio to consecutive-bf\n"
              " in the same round; fps/cpu: frames per CPU second of the run's process; stage columns: ms per frame\n"
              " of the median run; reg/f: registrations per frame; ms/rg: matching + RANSAC per registration)\n");
  std::printf("\nresident memory [MB] after k frames (/proc/self/statm):\n%-15s", "config");
  for (const auto& s : results.front()["rss_samples"]) std::printf(" %8zu", std::size_t(s["frames"]));
  std::printf(" %9s\n", "growth");
  for (const auto& r : results) {
    std::printf("%-15s", r["config"].get<std::string>().c_str());
    const auto& s = r["rss_samples"];
    for (const auto& x : s) std::printf(" %8.1f", double(x["rss_mb"]));
    if (s.size() >= 2) std::printf(" %+9.1f", double(s.back()["rss_mb"]) - double(s.front()["rss_mb"]));
    std::printf("\n");
  }
  std::printf("load average: start %s, end %s\n", machine["loadavg_start"].get<std::string>().c_str(),
              machine["loadavg_end"].get<std::string>().c_str());

  json all = {{"benchmark", "ifs_bench_pipeline"}, {"data", seq.string()}, {"frames", frames},
              {"repeat", repeat},                   {"machine", machine},  {"results", results},
              {"runs", runs},                       {"cv_threads_option", cv_threads}};
  std::ofstream out(json_path);
  out << all.dump(2) << '\n';
  if (!out) {
    std::fprintf(stderr, "ifs_bench_pipeline: cannot write %s\n", json_path.c_str());
    return 1;
  }
  std::printf("wrote %s\n", json_path.c_str());
  return 0;
}
