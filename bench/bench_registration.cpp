// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The registration estimators against their packaged peers on the same real 7-Scenes frame
// pairs: ifs's ICP point-to-point, point-to-plane, GICP and the hybrid (ORB + RANSAC, refined
// by GICP) against OpenCV's cv::rgbd::ICPOdometry, RgbdICPOdometry and FastICPOdometry
// (contrib rgbd) and, when PCL was found at configure time, PCL's IterativeClosestPoint,
// IterativeClosestPointWithNormals and GeneralizedIterativeClosestPoint.
//
//   ifs_bench_registration [DATA_DIR] [--pairs N] [--gap K[,K...]] [--repeat R] [--only NAME[,NAME...]]
//                          [--cv-threads T] [--wrong-cm C] [--wrong-deg D] [--json FILE]
//
// DATA_DIR holds 7scenes-seq/ (default: $IFS_DATA_DIR, else the configure-time IFS_DATA_DIR).
// The pairs: N origin frames spread evenly over the sequence, each registered to the frame K
// later for every gap K (default 1,5,10), i.e. N x gaps registrations per method. Every method
// starts from the identity (the hybrid from its own RANSAC estimate) and gets the two decoded
// frames; what it does with them from there is timed (wall and process CPU): its per-frame
// preparation (clouds, normals, pyramids, features) for both frames and the registration.
// Errors are those of the relative pose T_origin_candidate against the ground truth's.
// Each method runs in a child process of its own, once per round, R rounds, the first method
// rotating from round to round; time ratios between an ifs estimator and its peer are taken
// within a round, then the median over the rounds is reported. Prints tables and writes JSON
// (default bench_registration.json).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd.hpp>

#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/registration/dense.hpp>
#include <ifs/registration/icp.hpp>
#include <ifs/opencv/cv_adaptors.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/opencv/folder_sources.hpp>

#ifdef IFS_BENCH_HAVE_PCL
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#endif

#include "bench_util.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;
using ifs::Frame;
using ifs::Pose;

constexpr double kPi = 3.14159265358979323846;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// The 7-Scenes folder: intrinsics and ground truth as open_7scenes reads them; frames read
/// one by one with the library's checked image readers (no decoding of the frames between).
struct Sequence {
  fs::path dir;
  ifs::PinholeIntrinsics depth_k, color_k;
  double metres_per_unit = 0.001;
  double fps = 30.0;
  ifs::Trajectory gt;
  std::size_t frames = 0;

  explicit Sequence(fs::path d) : dir(std::move(d)) {
    auto src = ifs::open_7scenes(dir.string());
    frames = src->size().value_or(0);
    if (!src->ground_truth() || src->ground_truth()->size() != frames)
      throw std::runtime_error(dir.string() + ": a ground-truth pose for every frame expected");
    gt = *src->ground_truth();
    fps = src->fps() > 0.0 ? src->fps() : 30.0;
    const std::optional<Frame> f = src->next();
    if (!f) throw std::runtime_error(dir.string() + ": no frame");
    depth_k = f->intrinsics;
    color_k = f->color_intrinsics;
    metres_per_unit = f->depth.metres_per_unit;
  }

  Frame load(std::size_t i, bool with_color) const {
    char stem[32];
    std::snprintf(stem, sizeof stem, "frame-%06zu", i);
    const cv::Mat depth = ifs::read_depth_mat((dir / (std::string(stem) + ".depth.png")).string());
    const cv::Mat color = with_color ? ifs::read_color_mat((dir / (std::string(stem) + ".color.jpg")).string()) : cv::Mat();
    Frame f = ifs::wrap(color, depth, metres_per_unit, depth_k, i, double(i) / fps);
    f.color_intrinsics = color_k;
    return f;
  }

  /// T_origin_candidate by the ground truth.
  Pose relative(std::size_t origin, std::size_t candidate) const {
    return gt[origin].T_world_camera.inverse() * gt[candidate].T_world_camera;
  }
};

/// What a method returns for one pair.
struct Outcome {
  Pose T_origin_candidate = Pose::Identity();
  bool valid = false;
  double registration_s = -1.0;  ///< the registration without the per-frame preparation; < 0: not separable
  std::string path;              ///< the hybrid's path ("ransac+icp", "ransac", "icp")
};
using Register = std::function<Outcome(const Frame& origin, const Frame& candidate)>;

struct Method {
  std::string name;
  std::string kind;       ///< what it is, for the tables
  bool needs_color;
  std::function<Register(const cv::Mat& camera_matrix)> make;  ///< built in the child
};

// ---- ifs ------------------------------------------------------------------------------------

/// Both clouds (est.make_cloud), then register_clouds (which builds the origin's KD-tree).
template <class Est>
Register ifs_dense() {
  return [est = Est{}](const Frame& o, const Frame& c) {
    const ifs::PointCloud co = est.make_cloud(o), cc = est.make_cloud(c);
    const auto t1 = Clock::now();
    const ifs::RigidResult r = est.register_clouds(co, cc);
    return Outcome{r.T_origin_candidate, r.valid, seconds_since(t1), ""};
  };
}

/// ORB-1000 features and the GICP cloud of both frames, brute-force matching (ratio 0.8),
/// RANSAC (4 cm, 500 iterations), GICP from RANSAC's pose: the CLI's `--estimator hybrid`.
Register ifs_hybrid() {
  ifs::FeatureSettings fs;
  fs.compute_sharpness = false;  // the selector's business, not registration's
  using Extractor = ifs::WithDenseCloud<ifs::FeatureExtractor, ifs::GeneralizedIcp>;
  auto ex = std::make_shared<Extractor>(Extractor{ifs::FeatureExtractor(fs), ifs::GeneralizedIcp{}, false});
  auto est = std::make_shared<ifs::DenseEstimator<ifs::GeneralizedIcp>>(ifs::GeneralizedIcp{}, ifs::RansacSvdEstimator{},
                                                                        ifs::DenseMode::kHybrid);
  const ifs::BruteForceMatcher bf;
  return [ex, est, bf](const Frame& o, const Frame& c) {
    const ifs::FrameData fo = ex->extract(o), fc = ex->extract(c);
    const auto t1 = Clock::now();
    const ifs::RigidResult r = est->estimate(ifs::lift_matches(fo, fc, bf.match(fo, fc)), fo, fc);
    return Outcome{r.T_origin_candidate, r.valid, seconds_since(t1), r.method};
  };
}

// ---- OpenCV rgbd ------------------------------------------------------------------------------

cv::Mat camera_matrix(const ifs::PinholeIntrinsics& k) {
  return (cv::Mat_<double>(3, 3) << k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
}

/// compute(src = candidate, dst = origin): Rt maps source points into the destination frame,
/// i.e. it is T_origin_candidate. Depth as OpenCV's rescaleDepth gives it (float metres, 0 ->
/// NaN); gray from the BGR color where the method uses intensity. With `prepare_apart`, both
/// frames' caches (pyramids, normals) are prepared before the timed compute() reuses them;
/// FastICPOdometry rebuilds its pyramids inside compute() whatever it is given, so not there.
Register opencv_odometry(cv::Ptr<cv::rgbd::Odometry> odo, bool gray, bool prepare_apart) {
  return [odo, gray, prepare_apart](const Frame& o, const Frame& c) {
    auto frame = [&](const Frame& f, int cache) {
      cv::Mat depth, image;
      cv::rgbd::rescaleDepth(ifs::depth_mat(f), CV_32F, depth, 1.0 / f.depth.metres_per_unit);
      if (gray) cv::cvtColor(ifs::color_mat(f), image, cv::COLOR_BGR2GRAY);
      cv::Ptr<cv::rgbd::OdometryFrame> of = cv::makePtr<cv::rgbd::OdometryFrame>(image, depth);
      if (prepare_apart) odo->prepareFrameCache(of, cache);
      return of;
    };
    cv::Ptr<cv::rgbd::OdometryFrame> src = frame(c, cv::rgbd::OdometryFrame::CACHE_SRC);
    cv::Ptr<cv::rgbd::OdometryFrame> dst = frame(o, cv::rgbd::OdometryFrame::CACHE_DST);
    const auto t1 = Clock::now();
    cv::Mat Rt;
    Outcome out;
    out.valid = odo->compute(src, dst, Rt);
    out.registration_s = prepare_apart ? seconds_since(t1) : -1.0;
    if (Rt.rows == 4 && Rt.cols == 4 && Rt.type() == CV_64FC1) {
      Eigen::Matrix4d m;
      for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 4; ++k) m(r, k) = Rt.at<double>(r, k);
      out.T_origin_candidate.matrix() = m;
    }
    return out;
  };
}

// ---- PCL ------------------------------------------------------------------------------------

#ifdef IFS_BENCH_HAVE_PCL
pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const ifs::PointCloud& c, pcl::PointXYZ) {
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  out->reserve(c.size());
  for (const auto& p : c.points) out->push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
  return out;
}

pcl::PointCloud<pcl::PointNormal>::Ptr to_pcl(const ifs::PointCloud& c, pcl::PointNormal) {
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  out->reserve(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    pcl::PointNormal q;
    q.x = float(c.points[i].x());
    q.y = float(c.points[i].y());
    q.z = float(c.points[i].z());
    q.normal_x = float(c.normals[i].x());
    q.normal_y = float(c.normals[i].y());
    q.normal_z = float(c.normals[i].z());
    out->push_back(q);
  }
  return out;
}

/// The same points as the ifs estimator of its kind (cloud_from_depth with `cloud`: point
/// budget, sampling, seed, depth range, normals), converted to PCL; source = candidate,
/// target = origin, so the final transformation is T_origin_candidate. Valid: hasConverged().
template <class Reg, class Point>
Register pcl_registration(std::shared_ptr<Reg> reg, ifs::CloudSettings cloud) {
  return [reg, cloud](const Frame& o, const Frame& c) {
    const auto target = to_pcl(ifs::cloud_from_depth(o, cloud), Point{});
    const auto source = to_pcl(ifs::cloud_from_depth(c, cloud), Point{});
    const auto t1 = Clock::now();
    reg->setInputTarget(target);
    reg->setInputSource(source);
    pcl::PointCloud<Point> aligned;
    reg->align(aligned);
    Outcome out;
    out.registration_s = seconds_since(t1);
    out.valid = reg->hasConverged();
    out.T_origin_candidate.matrix() = reg->getFinalTransformation().template cast<double>();
    return out;
  };
}

/// PCL's ICP with ifs point-to-point's iteration cap (100), final correspondence distance
/// (0.08 m) and translation convergence (1e-4 m: PCL compares the squared translation); its
/// own rotation convergence (cos > 0.99999) and everything else.
template <class Reg>
std::shared_ptr<Reg> pcl_icp_matched(const ifs::IcpSettings& s) {
  auto reg = std::make_shared<Reg>();
  reg->setMaximumIterations(s.max_iterations);
  reg->setMaxCorrespondenceDistance(s.max_correspondence_distance_m);
  reg->setTransformationEpsilon(s.convergence_translation_m * s.convergence_translation_m);
  return reg;
}
#endif

// ---- the methods ------------------------------------------------------------------------------

std::vector<Method> all_methods() {
  using cv::rgbd::FastICPOdometry;
  using cv::rgbd::ICPOdometry;
  using cv::rgbd::RgbdICPOdometry;
  std::vector<Method> m = {
      {"ifs-icp", "point-to-point", false, [](const cv::Mat&) { return ifs_dense<ifs::IcpPointToPoint>(); }},
      {"ifs-plane-icp", "point-to-plane", false, [](const cv::Mat&) { return ifs_dense<ifs::IcpPointToPlane>(); }},
      {"ifs-gicp", "GICP", false, [](const cv::Mat&) { return ifs_dense<ifs::GeneralizedIcp>(); }},
      {"ifs-hybrid", "ORB+RANSAC, GICP", true, [](const cv::Mat&) { return ifs_hybrid(); }},
      // OpenCV's defaults but for the camera matrix (the data's).
      {"cv-icp", "point-to-plane, 4 levels", false,
       [](const cv::Mat& k) { return opencv_odometry(ICPOdometry::create(k), false, true); }},
      {"cv-fast-icp", "point-to-plane, 4 levels", false,
       [](const cv::Mat& k) { return opencv_odometry(FastICPOdometry::create(k), false, false); }},
      {"cv-rgbd-icp", "photometric + ICP", true,
       [](const cv::Mat& k) { return opencv_odometry(RgbdICPOdometry::create(k), true, true); }},
  };
#ifdef IFS_BENCH_HAVE_PCL
  m.push_back({"pcl-icp", "point-to-point", false, [](const cv::Mat&) {
                 const ifs::IcpPointToPoint e;
                 using R = pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>;
                 return pcl_registration<R, pcl::PointXYZ>(pcl_icp_matched<R>(e.settings), e.settings.cloud);
               }});
  m.push_back({"pcl-plane-icp", "point-to-plane", false, [](const cv::Mat&) {
                 const ifs::IcpPointToPlane e;
                 using R = pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal>;
                 return pcl_registration<R, pcl::PointNormal>(pcl_icp_matched<R>(e.settings), e.settings.cloud);
               }});
  m.push_back({"pcl-gicp", "GICP", false, [](const cv::Mat&) {
                 using R = pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>;
                 return pcl_registration<R, pcl::PointXYZ>(std::make_shared<R>(), ifs::GeneralizedIcp{}.settings.cloud);
               }});
#endif
  return m;
}

/// ifs estimator, peer: the comparisons the targets are about.
const std::vector<std::pair<std::string, std::string>> kComparisons = {
    {"ifs-icp", "pcl-icp"},           {"ifs-icp", "cv-icp"},       {"ifs-plane-icp", "cv-icp"},
    {"ifs-plane-icp", "cv-fast-icp"}, {"ifs-plane-icp", "pcl-plane-icp"}, {"ifs-gicp", "pcl-gicp"},
    {"ifs-hybrid", "cv-rgbd-icp"},
};

struct Options {
  std::size_t pairs = 100;
  std::vector<int> gaps = {1, 5, 10};
  std::size_t repeat = 1;
  int cv_threads = 0;
  double wrong_m = 0.05;
  double wrong_deg = 2.0;
};

/// The origins: `n` frames spread evenly over those that have a partner `max gap` later.
std::vector<std::size_t> origins(const Sequence& seq, const Options& o) {
  const int max_gap = *std::max_element(o.gaps.begin(), o.gaps.end());
  if (seq.frames <= std::size_t(max_gap)) throw std::runtime_error("the sequence is shorter than the largest gap");
  const std::size_t last = seq.frames - 1 - std::size_t(max_gap);
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < o.pairs; ++k) out.push_back(o.pairs == 1 ? 0 : k * last / (o.pairs - 1));
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

double rotation_error_deg(const Pose& a, const Pose& b) {
  return ifs::rotation_angle_rad((a.linear().transpose() * b.linear()).eval()) * 180.0 / kPi;
}

/// One method over all pairs, in the child.
json run_method(const Method& m, const Sequence& seq, const Options& o) {
  if (o.cv_threads > 0) cv::setNumThreads(o.cv_threads);
  Register reg = m.make(camera_matrix(seq.depth_k));
  const std::vector<std::size_t> org = origins(seq, o);
  // One untimed registration first: one-off costs (allocations, OpenCV's thread pool, ORB).
  reg(seq.load(org.front(), m.needs_color), seq.load(org.front() + std::size_t(o.gaps.front()), m.needs_color));
  json pairs = json::array();
  for (const std::size_t i : org) {
    const Frame origin = seq.load(i, m.needs_color);
    for (const int g : o.gaps) {
      const std::size_t j = i + std::size_t(g);
      const Frame cand = seq.load(j, m.needs_color);
      const double c0 = ifs::bench::process_cpu_s();
      const auto t0 = Clock::now();
      const Outcome r = reg(origin, cand);
      const double wall = seconds_since(t0), cpu = ifs::bench::process_cpu_s() - c0;
      const Pose truth = seq.relative(i, j);
      json p = {{"origin", i},
                {"gap", g},
                {"valid", r.valid},
                {"t_err_m", (r.T_origin_candidate.translation() - truth.translation()).norm()},
                {"r_err_deg", rotation_error_deg(r.T_origin_candidate, truth)},
                {"wall_ms", 1e3 * wall},
                {"cpu_ms", 1e3 * cpu},
                {"registration_ms", r.registration_s < 0.0 ? -1.0 : 1e3 * r.registration_s}};
      if (!r.path.empty()) p["path"] = r.path;
      pairs.push_back(std::move(p));
    }
  }
  return {{"method", m.name}, {"opencv_threads", cv::getNumThreads()}, {"pairs", pairs}};
}

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "ifs_bench_registration: %s\nusage: ifs_bench_registration [DATA_DIR] [--pairs N] [--gap K[,K...]] "
               "[--repeat R] [--only NAME[,NAME...]] [--cv-threads T] [--wrong-cm C] [--wrong-deg D] [--json FILE]\n",
               why.c_str());
  std::exit(2);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string x; std::getline(in, x, ',');)
    if (!x.empty()) out.push_back(x);
  return out;
}

/// Accuracy and reliability of one run over a subset of its pairs (all, or one gap).
json accuracy(const json& pairs, const Options& o, int gap = 0) {
  std::vector<double> t, r;
  std::size_t n = 0, valid = 0, wrong = 0;
  for (const auto& p : pairs) {
    if (gap != 0 && int(p["gap"]) != gap) continue;
    ++n;
    const double te = p["t_err_m"], re = p["r_err_deg"];
    t.push_back(1e3 * te);
    r.push_back(re);
    if (bool(p["valid"])) {
      ++valid;
      wrong += te > o.wrong_m || re > o.wrong_deg;
    }
  }
  using namespace ifs::bench;
  return {{"pairs", n},
          {"valid_fraction", double(valid) / double(n)},
          {"valid_wrong_fraction", double(wrong) / double(n)},
          {"t_err_mm_median", median(t)},
          {"t_err_mm_p90", quantile(t, 0.9)},
          {"t_err_mm_rmse", rms(t)},
          {"r_err_deg_median", median(r)},
          {"r_err_deg_p90", quantile(r, 0.9)},
          {"r_err_deg_rmse", rms(r)}};
}

json mean_times(const json& pairs) {
  double wall = 0.0, cpu = 0.0, reg = 0.0;
  bool separable = true;
  for (const auto& p : pairs) {
    wall += double(p["wall_ms"]);
    cpu += double(p["cpu_ms"]);
    reg += double(p["registration_ms"]);
    separable = separable && double(p["registration_ms"]) >= 0.0;
  }
  const double n = double(pairs.size());
  return {{"wall_ms", wall / n}, {"cpu_ms", cpu / n}, {"registration_ms", separable ? reg / n : -1.0}};
}

}  // namespace

int main(int argc, char** argv) {
  fs::path data = IFS_BENCH_DATA_DIR;
  if (const char* env = std::getenv("IFS_DATA_DIR"); env && *env) data = env;
  Options opt;
  std::vector<std::string> only;
  std::string json_path = "bench_registration.json";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool v = i + 1 < argc;
    if (a == "--pairs" && v) opt.pairs = std::size_t(std::max(1L, std::atol(argv[++i])));
    else if (a == "--gap" && v) {
      opt.gaps.clear();
      for (const auto& g : split(argv[++i])) opt.gaps.push_back(std::max(1, std::atoi(g.c_str())));
      if (opt.gaps.empty()) usage("--gap needs at least one frame gap");
    } else if (a == "--repeat" && v) opt.repeat = std::size_t(std::max(1L, std::atol(argv[++i])));
    else if (a == "--only" && v) only = split(argv[++i]);
    else if (a == "--cv-threads" && v) opt.cv_threads = std::max(1, std::atoi(argv[++i]));
    else if (a == "--wrong-cm" && v) opt.wrong_m = 0.01 * std::atof(argv[++i]);
    else if (a == "--wrong-deg" && v) opt.wrong_deg = std::atof(argv[++i]);
    else if (a == "--json" && v) json_path = argv[++i];
    else if (!a.empty() && a[0] != '-') data = a;
    else usage("unexpected argument '" + a + "'");
  }
  const fs::path seq_dir = data / "7scenes-seq";
  if (!fs::is_directory(seq_dir)) usage(seq_dir.string() + " is not a folder");

  std::vector<Method> methods;
  for (const auto& m : all_methods())
    if (only.empty() || std::find(only.begin(), only.end(), m.name) != only.end()) methods.push_back(m);
  if (methods.empty()) usage("no method named in --only");

  try {
    const Sequence seq(seq_dir);
    json machine = ifs::bench::machine_description();
    const std::size_t n_pairs = origins(seq, opt).size() * opt.gaps.size();
    std::printf("ifs_bench_registration: %s, %zu pairs per method (gaps", seq_dir.c_str(), n_pairs);
    for (int g : opt.gaps) std::printf(" %d", g);
    std::printf("), %zu round(s); cpu%s, %u threads, load %s\n", opt.repeat, machine["cpu"].get<std::string>().c_str(),
                std::thread::hardware_concurrency(), machine["loadavg_start"].get<std::string>().c_str());

    // Rounds: every method once per round, the starting one rotating from round to round.
    std::vector<std::vector<json>> runs(methods.size(), std::vector<json>(opt.repeat));
    for (std::size_t r = 0; r < opt.repeat; ++r)
      for (std::size_t k = 0; k < methods.size(); ++k) {
        const std::size_t i = (k + r) % methods.size();
        json run = ifs::bench::run_in_child(methods[i].name, [&] { return run_method(methods[i], seq, opt); });
        run["times"] = mean_times(run["pairs"]);
        std::fprintf(stderr, "  round %zu %-14s %8.2f ms per registration (%.2f CPU ms)\n", r + 1,
                     methods[i].name.c_str(), double(run["times"]["wall_ms"]), double(run["times"]["cpu_ms"]));
        runs[i][r] = std::move(run);
      }
    machine["loadavg_end"] = ifs::bench::loadavg();

    // Per method: the median over the rounds of its mean times; accuracy from the first round
    // (the results are deterministic; `deterministic` says whether all rounds agreed).
    json results = json::array();
    std::map<std::string, std::size_t> index;
    for (std::size_t i = 0; i < methods.size(); ++i) {
      json m = {{"method", methods[i].name}, {"kind", methods[i].kind}};
      for (const char* key : {"wall_ms", "cpu_ms", "registration_ms"}) {
        std::vector<double> v;
        for (const auto& run : runs[i]) v.push_back(run["times"][key]);
        m[std::string(key) + "_median"] = ifs::bench::median(v);
        m[std::string(key) + "_rounds"] = v;
      }
      m["all"] = accuracy(runs[i][0]["pairs"], opt);
      for (int g : opt.gaps) m["gap_" + std::to_string(g)] = accuracy(runs[i][0]["pairs"], opt, g);
      bool same = true;
      for (const auto& run : runs[i])
        for (std::size_t p = 0; p < run["pairs"].size(); ++p)
          same = same && run["pairs"][p]["valid"] == runs[i][0]["pairs"][p]["valid"] &&
                 run["pairs"][p]["t_err_m"] == runs[i][0]["pairs"][p]["t_err_m"];
      m["deterministic"] = same;
      m["peak_rss_mb"] = runs[i][0]["peak_rss_mb"];
      m["opencv_threads"] = runs[i][0]["opencv_threads"];
      std::map<std::string, int> paths;
      for (const auto& p : runs[i][0]["pairs"])
        if (p.contains("path")) ++paths[p["path"].get<std::string>()];
      if (!paths.empty()) m["paths"] = paths;
      index[methods[i].name] = i;
      results.push_back(m);
    }

    std::printf("\n| method | kind | ms/reg | CPU ms/reg | reg. only ms (wall) | valid | valid & wrong | t err median | t err p90 "
                "| r err median | r err p90 |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& m : results) {
      const auto& a = m["all"];
      const double reg = m["registration_ms_median"];
      char reg_text[32] = "-";
      if (reg >= 0.0) std::snprintf(reg_text, sizeof reg_text, "%.2f", reg);
      std::printf("| %s | %s | %.2f | %.2f | %s | %.1f%% | %.1f%% | %.1f mm | %.1f mm | %.2f deg | %.2f deg |\n",
                  m["method"].get<std::string>().c_str(), m["kind"].get<std::string>().c_str(),
                  double(m["wall_ms_median"]), double(m["cpu_ms_median"]),
                  reg_text,
                  100.0 * double(a["valid_fraction"]), 100.0 * double(a["valid_wrong_fraction"]),
                  double(a["t_err_mm_median"]), double(a["t_err_mm_p90"]), double(a["r_err_deg_median"]),
                  double(a["r_err_deg_p90"]));
    }
    std::printf("(ms/reg: mean wall time per registration, both frames' preparation included, median over the rounds;\n"
                " errors over all %zu pairs, valid or not; wrong: > %.0f mm or > %.1f deg from the ground truth)\n",
                n_pairs, 1e3 * opt.wrong_m, opt.wrong_deg);

    std::printf("\nby gap: valid / valid & wrong / t err median [mm] / r err median [deg]\n| method |");
    for (int g : opt.gaps) std::printf(" gap %d |", g);
    std::printf("\n|---|");
    for (std::size_t g = 0; g < opt.gaps.size(); ++g) std::printf("---|");
    std::printf("\n");
    for (const auto& m : results) {
      std::printf("| %s |", m["method"].get<std::string>().c_str());
      for (int g : opt.gaps) {
        const auto& a = m["gap_" + std::to_string(g)];
        std::printf(" %.0f%% / %.1f%% / %.1f / %.2f |", 100.0 * double(a["valid_fraction"]),
                    100.0 * double(a["valid_wrong_fraction"]), double(a["t_err_mm_median"]),
                    double(a["r_err_deg_median"]));
      }
      std::printf("\n");
    }

    // ifs against its peers: time ratios within each round (median over the rounds).
    json ratios = json::array();
    std::printf("\nifs / peer (time: median over the rounds of the ratio within a round; < 1: ifs faster)\n"
                "| ifs | peer | wall time | CPU time | t err median | t err p90 | valid | valid & wrong |\n"
                "|---|---|---|---|---|---|---|---|\n");
    for (const auto& [a, b] : kComparisons) {
      if (!index.count(a) || !index.count(b)) continue;
      const std::size_t ia = index[a], ib = index[b];
      std::vector<double> wall, cpu;
      for (std::size_t r = 0; r < opt.repeat; ++r) {
        wall.push_back(double(runs[ia][r]["times"]["wall_ms"]) / double(runs[ib][r]["times"]["wall_ms"]));
        cpu.push_back(double(runs[ia][r]["times"]["cpu_ms"]) / double(runs[ib][r]["times"]["cpu_ms"]));
      }
      const auto &xa = results[ia]["all"], &xb = results[ib]["all"];
      json c = {{"ifs", a},
                {"peer", b},
                {"wall_ratio", ifs::bench::median(wall)},
                {"wall_ratio_rounds", wall},
                {"cpu_ratio", ifs::bench::median(cpu)},
                {"cpu_ratio_rounds", cpu},
                {"t_err_median_mm", {xa["t_err_mm_median"], xb["t_err_mm_median"]}},
                {"t_err_p90_mm", {xa["t_err_mm_p90"], xb["t_err_mm_p90"]}},
                {"valid_fraction", {xa["valid_fraction"], xb["valid_fraction"]}},
                {"valid_wrong_fraction", {xa["valid_wrong_fraction"], xb["valid_wrong_fraction"]}}};
      std::printf("| %s | %s | %.3f | %.3f | %.1f vs %.1f mm | %.1f vs %.1f mm | %.1f%% vs %.1f%% | %.1f%% vs %.1f%% |\n",
                  a.c_str(), b.c_str(), double(c["wall_ratio"]), double(c["cpu_ratio"]), double(xa["t_err_mm_median"]),
                  double(xb["t_err_mm_median"]), double(xa["t_err_mm_p90"]), double(xb["t_err_mm_p90"]),
                  100.0 * double(xa["valid_fraction"]), 100.0 * double(xb["valid_fraction"]),
                  100.0 * double(xa["valid_wrong_fraction"]), 100.0 * double(xb["valid_wrong_fraction"]));
      ratios.push_back(c);
    }
    std::printf("load average: start %s, end %s\n", machine["loadavg_start"].get<std::string>().c_str(),
                machine["loadavg_end"].get<std::string>().c_str());

    json gaps = opt.gaps;
    json all = {{"benchmark", "ifs_bench_registration"},
                {"data", seq_dir.string()},
                {"pairs_per_gap", origins(seq, opt).size()},
                {"gaps", gaps},
                {"repeat", opt.repeat},
                {"wrong_m", opt.wrong_m},
                {"wrong_deg", opt.wrong_deg},
                {"cv_threads_option", opt.cv_threads},
                {"machine", machine},
                {"results", results},
                {"ratios", ratios},
                {"runs", runs}};
    std::ofstream out(json_path);
    out << all.dump(1) << '\n';
    if (!out) throw std::runtime_error("cannot write " + json_path);
    std::printf("wrote %s\n", json_path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ifs_bench_registration: %s\n", e.what());
    return 1;
  }
  return 0;
}
