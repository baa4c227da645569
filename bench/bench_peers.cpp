// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// ifs's odometry against the packaged dense odometry peers, end to end on the same frames:
// every method reads and decodes the sequence itself (the same FrameSource), and is timed from
// opening the input to its last pose. The ifs rows are run_odometry as `ifs run --no-backend`
// has it (the defaults on every core and on one thread, the hybrid), plus the defaults with the
// back-end; the peers are OpenCV's cv::rgbd::RgbdOdometry, ICPOdometry and FastICPOdometry
// (contrib rgbd), frame to frame over every frame, as their own samples use them: each pose
// is the previous one times compute()'s motion, and a frame whose compute() fails keeps the
// previous pose (counted). PCL's GICP is not a peer here: it registers clouds, not an RGB-D
// stream, and Debian's PCL is not installed by setup.sh (ifs_bench_registration compares it
// per pair where it is).
//
//   ifs_bench_peers [DATA_DIR] [--rounds R] [--last N] [--only NAME[,NAME...]] [--json FILE]
//
// DATA_DIR holds 7scenes-seq/ (default: $IFS_DATA_DIR, else the configure-time IFS_DATA_DIR).
// Each method runs in a child process of its own, once per round, R rounds (default 3), the
// first method rotating from round to round; figures are medians over the rounds, and the
// fps ratios of ifs's defaults to each peer are taken within a round, then the median. The
// ATE (SE(3)-aligned RMSE against the ground truth) is over each method's own poses: the
// keyframes for ifs, every frame for the peers. Prints a markdown table; writes JSON (default
// bench_peers.json).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd.hpp>

#include <ifs/eval/alignment.hpp>
#include <ifs/odometry/odometry.hpp>
#include <ifs/opencv/cv_adaptors.hpp>
#include <ifs/opencv/folder_sources.hpp>

#include "bench_util.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Options {
  fs::path data;
  int rounds = 3;
  long last = -1;  // the last frame used (-1: all)
  std::vector<std::string> only;
  std::string json_path = "bench_peers.json";
};

/// One method's run: its poses, frames read, failures, wall time.
struct Outcome {
  ifs::Trajectory poses;
  std::size_t frames = 0;
  std::size_t failures = 0;  // peers: frames whose compute() failed; ifs: tracking breaks
  double wall_s = 0.0;
};

ifs::SourceConfig source_config(const Options& o) {
  ifs::SourceConfig s;
  if (o.last >= 0) s.last = std::size_t(o.last);
  return s;
}

// ---- ifs ----------------------------------------------------------------------------------------

Outcome run_ifs(const Options& o, const std::string& input, ifs::PipelineConfig c, bool backend) {
  c.map = false;
  if (!backend) {
    c.backend.loops = c.backend.rejoin = c.backend.optimize = false;
    c.backend.local_edges = 0;
  }
  c.source = source_config(o);
  const auto t0 = Clock::now();
  auto src = ifs::open_input(input, c.source);
  const ifs::OdometryRun run = ifs::run_odometry(*src, c);
  Outcome out;
  out.wall_s = seconds_since(t0);
  out.poses = run.trajectory;
  out.frames = run.frames_read;
  out.failures = run.breaks.size();
  return out;
}

// ---- OpenCV rgbd --------------------------------------------------------------------------------

cv::Mat camera_matrix(const ifs::PinholeIntrinsics& k) {
  return (cv::Mat_<double>(3, 3) << k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
}

/// Frame to frame: compute(src = current, dst = previous) gives T_previous_current.
Outcome run_opencv(const Options& o, const std::string& input, const std::function<cv::Ptr<cv::rgbd::Odometry>(const cv::Mat&)>& make,
                   bool gray) {
  const auto t0 = Clock::now();
  auto src = ifs::open_input(input, source_config(o));
  Outcome out;
  cv::Ptr<cv::rgbd::Odometry> odo;
  cv::Ptr<cv::rgbd::OdometryFrame> prev;
  ifs::Pose pose = ifs::Pose::Identity();
  while (auto f = src->next()) {
    ++out.frames;
    if (!odo) odo = make(camera_matrix(f->intrinsics));
    cv::Mat depth, image;
    cv::rgbd::rescaleDepth(ifs::depth_mat(*f), CV_32F, depth, 1.0 / f->depth.metres_per_unit);
    if (gray) cv::cvtColor(ifs::color_mat(*f), image, cv::COLOR_BGR2GRAY);
    auto cur = cv::makePtr<cv::rgbd::OdometryFrame>(image, depth);
    if (prev) {
      cv::Mat Rt;
      if (odo->compute(cur, prev, Rt) && Rt.rows == 4 && Rt.cols == 4 && Rt.type() == CV_64FC1) {
        Eigen::Matrix4d m;
        for (int r = 0; r < 4; ++r)
          for (int k = 0; k < 4; ++k) m(r, k) = Rt.at<double>(r, k);
        ifs::Pose step;
        step.matrix() = m;
        pose = pose * step;
      } else {
        ++out.failures;
      }
    }
    out.poses.push_back(f->timestamp_s, pose);
    prev = cur;  // its pyramids and normals, made as the source of this pair, serve as the next destination
  }
  out.wall_s = seconds_since(t0);
  return out;
}

struct Method {
  std::string name, what;
  std::function<Outcome(const Options&, const std::string&)> run;
};

std::vector<Method> methods() {
  using cv::rgbd::FastICPOdometry;
  using cv::rgbd::ICPOdometry;
  using cv::rgbd::RgbdOdometry;
  auto ifs_with = [](std::function<void(ifs::PipelineConfig&)> set, bool backend) {
    return [set, backend](const Options& o, const std::string& in) {
      ifs::PipelineConfig c;
      set(c);
      return run_ifs(o, in, c, backend);
    };
  };
  return {
      {"ifs", "`ifs run --no-backend` at the defaults (IFS, ORB + RANSAC, weak steps refined by point-to-plane ICP), every core",
       ifs_with([](ifs::PipelineConfig&) {}, false)},
      {"ifs-threads1", "the same on one thread (`--threads 1`)",
       ifs_with([](ifs::PipelineConfig& c) { c.threads = 1; }, false)},
      {"ifs-hybrid", "`--estimator hybrid`: RANSAC refined by GICP on every registration kept",
       ifs_with([](ifs::PipelineConfig& c) { c.estimator = "hybrid"; }, false)},
      {"ifs-backend", "the defaults with the mapping back-end (local edges, loops, pose graph)",
       ifs_with([](ifs::PipelineConfig&) {}, true)},
      {"cv-rgbd", "cv::rgbd::RgbdOdometry (photometric, on the gray image), frame to frame",
       [](const Options& o, const std::string& in) {
         return run_opencv(o, in, [](const cv::Mat& k) { return RgbdOdometry::create(k); }, true);
       }},
      {"cv-icp", "cv::rgbd::ICPOdometry, frame to frame",
       [](const Options& o, const std::string& in) {
         return run_opencv(o, in, [](const cv::Mat& k) { return ICPOdometry::create(k); }, false);
       }},
      {"cv-fast-icp", "cv::rgbd::FastICPOdometry (KinectFusion's projective ICP), frame to frame",
       [](const Options& o, const std::string& in) {
         return run_opencv(o, in, [](const cv::Mat& k) { return FastICPOdometry::create(k); }, false);
       }},
  };
}

Options parse(int argc, char** argv) {
  Options o;
  const char* env = std::getenv("IFS_DATA_DIR");
  o.data = env ? env : IFS_BENCH_DATA_DIR;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--rounds") o.rounds = std::max(1, std::stoi(value()));
    else if (a == "--last") o.last = std::stol(value());
    else if (a == "--json") o.json_path = value();
    else if (a == "--only") {
      std::stringstream ss(value());
      for (std::string n; std::getline(ss, n, ',');) o.only.push_back(n);
    } else if (a == "--help" || a == "-h") {
      std::printf("ifs_bench_peers [DATA_DIR] [--rounds R] [--last N] [--only NAME[,NAME...]] [--json FILE]\n");
      std::exit(0);
    } else if (!a.empty() && a[0] == '-') {
      throw std::runtime_error("unknown option " + a);
    } else {
      o.data = a;
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options opt = parse(argc, argv);
  const std::string input = (opt.data / "7scenes-seq").string();
  if (!fs::is_directory(input)) throw std::runtime_error(input + ": not a directory (DATA_DIR must hold 7scenes-seq/)");
  std::vector<Method> all = methods(), chosen;
  for (const Method& m : all)
    if (opt.only.empty() || std::find(opt.only.begin(), opt.only.end(), m.name) != opt.only.end()) chosen.push_back(m);
  if (chosen.empty()) throw std::runtime_error("--only names no method");
  ifs::Trajectory gt;
  {
    auto src = ifs::open_input(input, source_config(opt));
    if (!src->ground_truth()) throw std::runtime_error(input + ": no ground truth");
    gt = *src->ground_truth();
  }

  json out;
  out["machine"] = ifs::bench::machine_description();
  out["input"] = input;
  out["rounds"] = opt.rounds;
  std::map<std::string, std::vector<json>> runs;
  for (int r = 0; r < opt.rounds; ++r)
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      const Method& m = chosen[(k + std::size_t(r)) % chosen.size()];
      std::fprintf(stderr, "round %d: %s\n", r + 1, m.name.c_str());
      json j = ifs::bench::run_in_child(m.name, [&] {
        const Outcome o = m.run(opt, input);
        const ifs::AteResult ate = ifs::absolute_trajectory_error(gt, o.poses);
        return json{{"wall_s", o.wall_s}, {"frames", o.frames}, {"poses", o.poses.size()}, {"failures", o.failures},
                    {"ate_m", ate.valid ? ate.translation.rmse : -1.0}};
      });
      j["round"] = r + 1;
      runs[m.name].push_back(j);
    }

  auto med = [&](const std::string& name, const char* key) {
    std::vector<double> v;
    for (const json& j : runs[name]) v.push_back(j[key].get<double>());
    return ifs::bench::median(v);
  };
  const bool have_ifs = runs.count("ifs") > 0;
  std::printf("| method | what | wall s | CPU s | fps | frames | poses | failures | ATE m | peak RSS MB | ifs fps / its fps |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Method& m : chosen) {
    const auto& v = runs[m.name];
    const double wall = med(m.name, "wall_s");
    const double frames = v.front()["frames"].get<double>();
    std::string ratio = "-";
    if (have_ifs && m.name != "ifs") {
      std::vector<double> rs;
      for (std::size_t r = 0; r < v.size(); ++r) rs.push_back(v[r]["wall_s"].get<double>() / runs["ifs"][r]["wall_s"].get<double>());
      char b[32];
      std::snprintf(b, sizeof b, "%.2f", ifs::bench::median(rs));
      ratio = b;
    }
    std::printf("| %s | %s | %.2f | %.2f | %.1f | %.0f | %.0f | %.0f | %.4f | %.0f | %s |\n", m.name.c_str(), m.what.c_str(), wall,
                med(m.name, "cpu_s"), frames / wall, frames, v.front()["poses"].get<double>(), med(m.name, "failures"),
                med(m.name, "ate_m"), med(m.name, "peak_rss_mb"), ratio.c_str());
    out["methods"][m.name] = {{"what", m.what}, {"runs", v}, {"wall_s", wall}, {"fps", frames / wall},
                              {"ate_m", med(m.name, "ate_m")}, {"cpu_s", med(m.name, "cpu_s")}};
  }
  out["machine"]["loadavg_end"] = ifs::bench::loadavg();
  std::ofstream f(opt.json_path);
  f << out.dump(2) << "\n";
  if (!f.flush()) throw std::runtime_error(opt.json_path + ": write failed");
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "ifs_bench_peers: %s\n", e.what());
  return 2;
}
