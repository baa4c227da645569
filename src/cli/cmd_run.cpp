// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs run INPUT --out DIR`: IFS visual odometry over a recording.
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <deque>
#include <functional>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <ifs/core/alignment.hpp>
#include <ifs/core/brute_force_matcher.hpp>
#include <ifs/core/dense_registration.hpp>
#include <ifs/core/error.hpp>
#include <ifs/core/feature_store.hpp>
#include <ifs/core/pipeline.hpp>
#include <ifs/core/point_map.hpp>
#include <ifs/core/selectors.hpp>
#include <ifs/core/tum_io.hpp>
#include <ifs/flann/flann_matcher.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/opencv/klt.hpp>

#include "commands.hpp"
#include "source_options.hpp"

namespace ifs::cli {

namespace fs = std::filesystem;

namespace {

struct RunArgs {
  std::string input;
  std::string out_dir;
  SourceOptions source;
  std::string selector = "ifs";
  std::size_t window = PipelineSettings{}.window_size;
  std::string features = "orb";
  int max_features = FeatureSettings{}.max_features;
  float max_depth_step = FeatureSettings{}.max_depth_step;
  int orb_fast_threshold = FeatureSettings{}.orb_fast_threshold;
  std::string matcher = "bf";
  float ratio = MatcherSettings{}.ratio;
  bool mutual = false;
  double ransac_threshold_m = RansacSettings{}.inlier_threshold_m;
  int ransac_iterations = RansacSettings{}.max_iterations;
  int min_inliers = RansacSettings{}.min_inliers;
  bool depth_weighted = false;
  double robust_scale_m = 0.0;
  std::size_t selector_stride = 5;
  VerifySettings verify;
  bool backtrack = PipelineSettings{}.backtrack;
  std::string keyframes_file;
  double sharpness_level = 1.0;
  double voxel_m = 0.02;
  bool no_map = false;
  bool quiet = false;
  bool full_matrix = false;
  std::string estimator = "ransac";
  std::string correspondence = "descriptors";
  std::string klt_mode = "chain";
  std::string dense = "gicp";
  int dense_points = CloudSettings{}.max_points;
};

/// Everything a run produced, written to the output folder at the end.
struct RunRecord {
  Trajectory trajectory;
  std::vector<KeyframeEvent> keyframes;  // without pixels
  std::vector<FrameRecord> frames;
  std::vector<WindowRecord> windows;
  std::vector<TrackingBreak> breaks;
  std::vector<std::array<int, 3>> matrix;  // --full-matrix: from, to, inliers
  StageTimes stages;
  double decode_s = 0.0;
  double total_s = 0.0;
  std::size_t frames_read = 0;
};

std::set<std::size_t> read_keyframe_list(const std::string& path) {
  if (path.empty()) throw InvalidArgument("--selector manual needs --keyframes FILE (frame indices)");
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open keyframe list");
  std::set<std::size_t> out;
  std::string line;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    long long v;
    if (!(ls >> v) || v < 0 || !(ls >> std::ws).eof())
      throw InputError(path, "expected one non-negative frame index per line, found '" + line + "'", lineno);
    out.insert(std::size_t(v));
  }
  if (out.empty()) throw InputError(path, "keyframe list is empty");
  return out;
}

template <class S>
S make_selector(const RunArgs&) {
  return S{};
}
template <>
IfsSelector make_selector<IfsSelector>(const RunArgs& a) {
  IfsSelector s;
  s.verify = a.verify;
  return s;
}
template <>
StrideSelector make_selector<StrideSelector>(const RunArgs& a) {
  if (a.selector_stride == 0) throw InvalidArgument("--selector-stride must be at least 1");
  return StrideSelector{a.selector_stride};
}
template <>
ManualSelector make_selector<ManualSelector>(const RunArgs& a) {
  return ManualSelector{read_keyframe_list(a.keyframes_file)};
}
template <>
SharpnessSelector make_selector<SharpnessSelector>(const RunArgs& a) {
  return SharpnessSelector{a.sharpness_level};
}

// The CLI composes the pipeline at run time; the policies it picks are type-erased here so
// that each selector is instantiated once (library users compose them statically).
struct AnyExtractor {
  std::function<FrameFeatures(const Frame&)> fn;
  FrameFeatures extract(const Frame& f) const { return fn(f); }
};
struct AnyMatcher {
  std::function<std::vector<Match>(const FrameFeatures&, const FrameFeatures&)> fn;
  std::vector<Match> match(const FrameFeatures& a, const FrameFeatures& b) const { return fn(a, b); }
};
struct AnyEstimator {
  std::function<RigidResult(const Correspondences&, const FrameFeatures&, const FrameFeatures&)> fn;
  RigidResult estimate(const Correspondences& c) const { return fn(c, FrameFeatures{}, FrameFeatures{}); }
  RigidResult estimate(const Correspondences& c, const FrameFeatures& o, const FrameFeatures& k) const {
    return fn(c, o, k);
  }
};

AnyMatcher make_matcher(const RunArgs& a) {
  MatcherSettings ms;
  ms.ratio = a.ratio;
  ms.mutual = a.mutual;
  if (a.matcher == "flann") {
    FlannSettings f;
    f.matching = ms;
    auto m = std::make_shared<FlannMatcher>(f);
    return {[m](const FrameFeatures& x, const FrameFeatures& y) { return m->match(x, y); }};
  }
  if (a.matcher == "bf") {
    BruteForceMatcher bf;
    bf.settings = ms;
    return {[bf](const FrameFeatures& x, const FrameFeatures& y) { return bf.match(x, y); }};
  }
  throw InvalidArgument("--matcher '" + a.matcher + "': expected bf or flann");
}

template <class Dense>
void make_dense(const RunArgs& a, const RansacSettings& rs, std::shared_ptr<FeatureExtractor> fx, AnyExtractor& ex,
                AnyEstimator& est) {
  Dense d;
  d.settings.cloud.max_points = a.dense_points;
  auto cloud = std::make_shared<Dense>(d);
  const bool keep_frame = a.correspondence == "klt";
  ex.fn = [fx, cloud, keep_frame](const Frame& f) {
    FrameFeatures out = fx->extract(f);
    auto data = std::make_shared<DenseData>();
    if (!f.depth.empty()) data->cloud = std::make_shared<const PreparedCloud>(cloud->make_cloud(f));
    if (keep_frame) data->frame = f;
    out.dense = std::move(data);
    return out;
  };
  auto e = std::make_shared<DenseEstimator<Dense>>(d, RansacSvdEstimator(rs),
                                                   a.estimator == "hybrid" ? DenseMode::kHybrid : DenseMode::kDenseOnly);
  est.fn = [e](const Correspondences& c, const FrameFeatures& o, const FrameFeatures& k) { return e->estimate(c, o, k); };
}

// The estimators `--estimator` names (and, for hybrid, `--dense`): an explicit table.
void make_registration(const RunArgs& a, const FeatureSettings& fs_settings, const RansacSettings& rs,
                       AnyExtractor& ex, AnyEstimator& est) {
  auto fx = std::make_shared<FeatureExtractor>(fs_settings);
  if (a.correspondence != "descriptors" && a.correspondence != "klt")
    throw InvalidArgument("--correspondence '" + a.correspondence + "': expected descriptors or klt");
  if (a.estimator == "ransac") {
    const bool keep_frame = a.correspondence == "klt";
    ex.fn = [fx, keep_frame](const Frame& f) {
      FrameFeatures out = fx->extract(f);
      if (keep_frame) out.dense = std::make_shared<DenseData>(DenseData{nullptr, f});
      return out;
    };
    RansacSvdEstimator r(rs);
    est.fn = [r](const Correspondences& c, const FrameFeatures&, const FrameFeatures&) { return r.estimate(c); };
  } else {
    const std::string dense = a.estimator == "hybrid" ? a.dense : a.estimator;
    if (dense == "icp")
      make_dense<IcpPointToPoint>(a, rs, fx, ex, est);
    else if (dense == "plane-icp")
      make_dense<IcpPointToPlane>(a, rs, fx, ex, est);
    else if (dense == "gicp")
      make_dense<GeneralizedIcp>(a, rs, fx, ex, est);
    else if (a.estimator == "hybrid")
      throw InvalidArgument("--dense '" + a.dense + "': expected icp, plane-icp or gicp");
    else
      throw InvalidArgument("--estimator '" + a.estimator + "': expected ransac, icp, plane-icp, gicp or hybrid");
  }
  if (a.klt_mode != "chain" && a.klt_mode != "direct")
    throw InvalidArgument("--klt-mode '" + a.klt_mode + "': expected chain or direct");
  if (a.correspondence == "klt") {
    // Shi-Tomasi corners of the origin tracked into the candidate (KLT, forward-backward
    // checked) replace the descriptor matches; the estimator is the one chosen above.
    // chain: through every frame between the two. The KltChain sees each frame as the store
    // extracts it (every frame, in order, skipped ones too) and holds it weakly through the
    // DenseData the store keeps, so it forgets a frame when the window has passed it.
    // direct: origin -> candidate in one step.
    std::function<Correspondences(const Frame&, const Frame&)> track;
    if (a.klt_mode == "chain") {
      auto chain = std::make_shared<KltChain>();
      ex.fn = [chain, inner = ex.fn](const Frame& f) {
        FrameFeatures out = inner(f);
        if (const DenseData* d = dense_data(out); d && !d->frame.color.empty())
          chain->add(std::shared_ptr<const Frame>(out.dense, &d->frame));
        return out;
      };
      track = [chain](const Frame& o, const Frame& k) { return chain->track(o, k); };
    } else {
      track = [klt = KltTracker{}](const Frame& o, const Frame& k) { return klt.track(o, k); };
    }
    est.fn = [track, inner = est.fn](const Correspondences&, const FrameFeatures& o, const FrameFeatures& k) {
      const DenseData* od = dense_data(o);
      const DenseData* kd = dense_data(k);
      const Correspondences c = od && kd && !od->frame.color.empty() && !kd->frame.color.empty()
                                    ? track(od->frame, kd->frame)
                                    : Correspondences{};
      return inner(c, o, k);
    };
  }
}

template <class Selector>
void run_with_selector(FrameSource& src, const RunArgs& a, RunRecord& rec, VoxelMap* map) {
  FeatureSettings fs_settings;
  fs_settings.type = parse_feature_type(a.features);
  fs_settings.max_features = a.max_features;
  fs_settings.max_depth_step = a.max_depth_step;
  fs_settings.orb_fast_threshold = a.orb_fast_threshold;
  RansacSettings rs;
  rs.inlier_threshold_m = a.ransac_threshold_m;
  rs.max_iterations = a.ransac_iterations;
  rs.min_inliers = a.min_inliers;
  rs.depth_weighted_refit = a.depth_weighted;
  rs.robust_scale_m = a.robust_scale_m;
  PipelineSettings ps;
  ps.window_size = a.window;
  ps.keep_keyframe_pixels = map != nullptr;
  ps.backtrack = a.backtrack;

  AnyExtractor ex;
  AnyEstimator est;
  make_registration(a, fs_settings, rs, ex, est);
  Pipeline<PushOnly, WindowFeatureStore<AnyExtractor>, AnyMatcher, Selector, AnyEstimator> p(
      PushOnly{}, WindowFeatureStore<AnyExtractor>(ex), make_matcher(a), make_selector<Selector>(a), est, ps);
  auto take = [&](StepOutput&& o) {
    for (auto& k : o.keyframes) {
      if (map) map->add(k.frame, k.T_world_camera);
      rec.trajectory.push_back(k.frame.timestamp_s, k.T_world_camera);
      k.frame.color = {};  // the pixels are fused: keep the record small
      k.frame.depth = {};
      k.frame.storage.reset();
      rec.keyframes.push_back(std::move(k));
    }
    rec.frames.insert(rec.frames.end(), o.frames.begin(), o.frames.end());
    rec.windows.insert(rec.windows.end(), o.windows.begin(), o.windows.end());
    rec.breaks.insert(rec.breaks.end(), o.breaks.begin(), o.breaks.end());
  };

  // --full-matrix: every frame registered to each of the N before it (for the histogram
  // pictures), outside the pipeline's own bookkeeping. The store extracts each frame once; the
  // pipeline's push() below finds the features already there.
  std::deque<std::shared_ptr<const FrameFeatures>> recent;
  auto full_matrix_row = [&](const Frame& f) {
    const auto feats = p.store.add(f);
    for (const auto& prev : recent) {
      const Correspondences c = lift_matches(*prev, *feats, p.matcher.match(*prev, *feats));
      rec.matrix.push_back({int(prev->frame_index), int(feats->frame_index), p.estimator.estimate(c, *prev, *feats).inliers});
    }
    recent.push_back(feats);
    if (recent.size() > a.window) recent.pop_front();
  };

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  Progress progress("odometry", src.size());
  while (true) {
    const auto t0 = Clock::now();
    std::optional<Frame> f = src.next();
    rec.decode_s += std::chrono::duration<double>(Clock::now() - t0).count();
    if (!f) break;
    if (a.full_matrix) full_matrix_row(*f);
    take(p.push(std::move(*f)));
    progress.update(++rec.frames_read);
  }
  take(p.finish());
  progress.finish();
  rec.total_s = std::chrono::duration<double>(Clock::now() - start).count();
  rec.stages = p.times();
}

using RunFn = void (*)(FrameSource&, const RunArgs&, RunRecord&, VoxelMap*);

struct SelectorEntry {
  const char* name;
  RunFn run;
};

// The selectors `--selector` names: an explicit table.
constexpr SelectorEntry kSelectors[] = {
    {"ifs", run_with_selector<IfsSelector>},
    {"consecutive", run_with_selector<ConsecutiveSelector>},
    {"stride", run_with_selector<StrideSelector>},
    {"manual", run_with_selector<ManualSelector>},
    {"sharpness", run_with_selector<SharpnessSelector>},
};

void write_outputs(const RunArgs& a, const RunRecord& rec, const FrameSource& src, const VoxelMap* map) {
  const fs::path dir(a.out_dir);
  {
    std::ofstream out(dir / "trajectory.tum");
    out << "# ifs run: keyframe poses T_world_camera, selector " << a.selector << ", " << rec.trajectory.size()
        << " keyframes, " << rec.breaks.size() + 1 << " segment(s)\n# timestamp tx ty tz qx qy qz qw\n";
    write_tum(out, rec.trajectory);
    if (!out) throw InputError((dir / "trajectory.tum").string(), "write failed");
  }
  {
    std::ofstream out(dir / "keyframes.txt");
    out << "# frame_index timestamp_s segment inliers_to_reference rmse_m path reference_frame\n";
    for (const auto& k : rec.keyframes)
      out << k.frame.index << ' ' << std::fixed << std::setprecision(6) << k.frame.timestamp_s << ' ' << k.segment
          << ' ' << (k.segment_start ? 0 : k.registration.inliers) << ' ' << k.registration.inlier_rmse_m << ' '
          << (k.segment_start ? "start" : k.registration.method) << ' '
          << (k.reference_frame_index ? std::to_string(*k.reference_frame_index) : "-") << '\n';
  }
  {
    std::vector<FrameRecord> frames = rec.frames;
    std::sort(frames.begin(), frames.end(),
              [](const FrameRecord& x, const FrameRecord& y) { return x.frame_index < y.frame_index; });
    std::ofstream out(dir / "frames.csv");
    out << "index,timestamp,inliers,valid,selected,sharpness,features,segment\n";
    for (const auto& f : frames)
      out << f.frame_index << ',' << std::fixed << std::setprecision(6) << f.timestamp_s << ',' << f.inliers << ','
          << int(f.valid) << ',' << int(f.selected) << ',' << std::setprecision(3) << f.sharpness << ','
          << f.features << ',' << f.segment << '\n';
  }
  {
    std::ofstream out(dir / "windows.csv");
    out << "origin,threshold,chosen,rule,local_maxima,histogram,checks,backtrack\n";
    for (const auto& w : rec.windows) {
      out << w.origin_frame_index << ',' << std::fixed << std::setprecision(3) << w.selection.threshold << ','
          << (w.chosen_frame_index ? std::to_string(*w.chosen_frame_index) : "") << ','
          << rule_name(w.selection.rule) << ',';
      for (std::size_t i = 0; i < w.selection.local_maxima.size(); ++i)
        out << (i ? ";" : "") << w.frame_indices[w.selection.local_maxima[i]];
      out << ',';
      for (std::size_t i = 0; i < w.frame_indices.size(); ++i)
        out << (i ? ";" : "") << w.frame_indices[i] << ':' << w.inliers[i];
      // IFS verification, per candidate checked: frame@witness:metres:degrees:agreed|rejected
      // (the routes' disagreement), or frame:unregistered (to none of the witnesses tried).
      out << ',';
      for (std::size_t i = 0; i < w.selection.checks.size(); ++i) {
        const auto& c = w.selection.checks[i];
        out << (i ? ";" : "") << w.frame_indices[c.candidate];
        if (c.registered)
          out << '@' << w.frame_indices[c.witness] << ':' << std::setprecision(3) << c.translation_m << ':'
              << std::setprecision(2) << c.rotation_deg << ':' << (c.agreed ? "agreed" : "rejected");
        else
          out << ":unregistered";
      }
      out << ',' << int(w.backtrack);
      out << '\n';
    }
  }
  if (map) map->write_ply((dir / "map.ply").string());
  if (a.full_matrix) {
    std::ofstream out(dir / "matrix.csv");
    out << "from,to,inliers\n";
    for (const auto& m : rec.matrix) out << m[0] << ',' << m[1] << ',' << m[2] << '\n';
  }

  // Segments: the frames each one spans (first to last keyframe).
  std::map<int, std::pair<std::size_t, std::size_t>> seg_span;
  std::map<int, std::size_t> seg_keyframes;
  for (const auto& k : rec.keyframes) {
    auto [it, fresh] = seg_span.try_emplace(k.segment, k.frame.index, k.frame.index);
    if (!fresh) it->second.second = k.frame.index;
    ++seg_keyframes[k.segment];
  }
  std::vector<std::size_t> order;  // frame indices as read, to count frames inside a span
  for (const auto& f : rec.frames) order.push_back(f.frame_index);
  std::sort(order.begin(), order.end());
  auto frames_in = [&](std::size_t lo, std::size_t hi) {
    return std::size_t(std::upper_bound(order.begin(), order.end(), hi) - std::lower_bound(order.begin(), order.end(), lo));
  };
  nlohmann::json segs = nlohmann::json::array();
  std::size_t longest = 0;
  for (const auto& [s, span] : seg_span) {
    const std::size_t n = frames_in(span.first, span.second);
    longest = std::max(longest, n);
    segs.push_back({{"segment", s}, {"first_frame", span.first}, {"last_frame", span.second},
                    {"keyframes", seg_keyframes[s]}, {"frames_spanned", n}});
  }

  nlohmann::json j;
  j["input"] = a.input;
  j["kind"] = src.kind();
  j["parameters"] = {{"selector", a.selector},
                     {"window", a.window},
                     {"features", a.features},
                     {"max_features", a.max_features},
                     {"max_depth_step", a.max_depth_step},
                     {"orb_fast_threshold", a.orb_fast_threshold},
                     {"matcher", a.matcher},
                     {"ratio", a.ratio},
                     {"mutual", a.mutual},
                     {"ransac_threshold_m", a.ransac_threshold_m},
                     {"ransac_iterations", a.ransac_iterations},
                     {"min_inliers", a.min_inliers},
                     {"depth_weighted", a.depth_weighted},
                     {"robust_scale_m", a.robust_scale_m},
                     {"selector_stride", a.selector_stride},
                     {"verify", a.verify.enabled},
                     {"verify_translation_m", a.verify.translation_m},
                     {"verify_rotation_deg", a.verify.rotation_deg},
                     {"verify_witnesses", a.verify.max_witnesses},
                     {"backtrack", a.backtrack},
                     {"keyframes_file", a.keyframes_file},
                     {"sharpness_level", a.sharpness_level},
                     {"first", a.source.first},
                     {"last", a.source.last ? nlohmann::json(*a.source.last) : nlohmann::json(nullptr)},
                     {"stride", a.source.stride},
                     {"gait_blur", a.source.gait_blur ? nlohmann::json(*a.source.gait_blur) : nlohmann::json(nullptr)},
                     {"min_depth_m", a.source.min_depth_m ? nlohmann::json(*a.source.min_depth_m) : nlohmann::json(nullptr)},
                     {"max_depth_m", a.source.max_depth_m ? nlohmann::json(*a.source.max_depth_m) : nlohmann::json(nullptr)},
                     {"voxel_m", a.voxel_m},
                     {"full_matrix", a.full_matrix},
                     {"estimator", a.estimator},
                     {"correspondence", a.correspondence},
                     {"klt_mode", a.klt_mode},
                     {"dense", a.dense},
                     {"dense_points", a.dense_points}};
  std::size_t registered = 0;
  for (const auto& f : rec.frames) registered += f.segment >= 0 && f.selected;
  j["counts"] = {{"frames", rec.frames_read},
                 {"keyframes", rec.keyframes.size()},
                 {"segments", seg_span.size()},
                 {"tracking_breaks", rec.breaks.size()},
                 {"registrations", rec.stages.registrations},
                 {"backtracks", rec.stages.backtracks},
                 {"windows", rec.windows.size()},
                 {"map_points", map ? map->size() : 0}};
  j["segments"] = segs;
  j["longest_segment_fraction"] = rec.frames_read ? double(longest) / double(rec.frames_read) : 0.0;
  nlohmann::json breaks = nlohmann::json::array();
  for (const auto& b : rec.breaks) breaks.push_back({{"after_frame", b.after_frame_index}, {"new_segment", b.new_segment}});
  j["breaks"] = breaks;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  j["times"] = {{"total_s", rec.total_s},
                {"decode_s", rec.decode_s},
                {"features_s", rec.stages.features_s},
                {"matching_s", rec.stages.matching_s},
                {"ransac_s", rec.stages.ransac_s},
                {"selection_s", rec.stages.selection_s},
                {"fps", rec.total_s > 0 ? double(rec.frames_read) / rec.total_s : 0.0},
                {"peak_rss_mb", double(ru.ru_maxrss) / 1024.0}};
  if (const Trajectory* gt = src.ground_truth(); gt && !gt->empty()) {
    const AteResult ate = absolute_trajectory_error(*gt, rec.trajectory, 0.02);
    if (ate.valid)
      j["ate"] = {{"rmse_m", ate.translation.rmse},   {"mean_m", ate.translation.mean},
                  {"median_m", ate.translation.median}, {"max_m", ate.translation.max},
                  {"pairs", ate.translation.pairs},     {"alignment", "se3"}};
    j["ground_truth_path_m"] = gt->path_length_m();
  }
  std::ofstream out(dir / "run.json");
  out << j.dump(2) << '\n';
  if (!out) throw InputError((dir / "run.json").string(), "write failed");

  if (!a.quiet) {
    std::printf("frames %zu, keyframes %zu, segments %zu, breaks %zu, %.1f fps\n", rec.frames_read,
                rec.keyframes.size(), seg_span.size(), rec.breaks.size(),
                rec.total_s > 0 ? double(rec.frames_read) / rec.total_s : 0.0);
    if (j.contains("ate"))
      std::printf("ATE RMSE %.4f m over %zu keyframes (ground truth path %.2f m)\n", double(j["ate"]["rmse_m"]),
                  std::size_t(j["ate"]["pairs"]), double(j["ground_truth_path_m"]));
    std::printf("wrote %s\n", a.out_dir.c_str());
  }
}

void run_run(const RunArgs& a) {
  const SelectorEntry* entry = nullptr;
  for (const auto& e : kSelectors)
    if (a.selector == e.name) entry = &e;
  if (!entry) throw InvalidArgument("--selector '" + a.selector + "': expected ifs, consecutive, stride, manual or sharpness");
  if (a.window == 0) throw InvalidArgument("--window must be at least 1");
  std::unique_ptr<FrameSource> src = open_input(a.input, a.source);
  std::error_code ec;
  fs::create_directories(a.out_dir, ec);
  if (ec || !fs::is_directory(a.out_dir)) throw InputError(a.out_dir, "cannot create output folder");
  std::unique_ptr<VoxelMap> map;
  if (!a.no_map) map = std::make_unique<VoxelMap>(a.voxel_m);
  RunRecord rec;
  entry->run(*src, a, rec, map.get());
  write_outputs(a, rec, *src, map.get());
  if (rec.keyframes.empty()) throw InputError(a.input, "no frame could start a trajectory (too few features with depth)");
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Visual odometry with the Intelligent Frame Selector: trajectory, keyframes, map");
  cmd->add_option("INPUT", a->input, "Data-set folder (7-Scenes, TUM, pose list) or .oni file")->required();
  cmd->add_option("--out", a->out_dir, "Output folder (trajectory.tum, keyframes.txt, frames.csv, windows.csv, map.ply, run.json)")
      ->required();
  cmd->add_option("--selector", a->selector, "ifs | consecutive | stride | manual | sharpness")->capture_default_str();
  cmd->add_option("--window", a->window, "Window N: frames after the origin it may be registered to")->capture_default_str();
  cmd->add_option("--features", a->features, "orb | sift | akaze | brisk | surf (where OpenCV has it)")->capture_default_str();
  cmd->add_option("--max-features", a->max_features, "Keypoints per frame")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--max-depth-step", a->max_depth_step,
                 "Drop keypoints on depth edges: 3x3 depth spread above this fraction of z (0: off)")
      ->capture_default_str();
  cmd->add_option("--orb-fast-threshold", a->orb_fast_threshold, "ORB's FAST corner threshold [gray levels]; lower finds corners on plain, low-contrast walls (the hallway: 7)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--matcher", a->matcher, "bf (brute force: fastest for binary descriptors) | flann (LSH / KD-tree)")->capture_default_str();
  cmd->add_option("--ratio", a->ratio, "Lowe's ratio test")->capture_default_str();
  cmd->add_flag("--mutual", a->mutual, "Keep only mutual nearest-neighbour matches");
  cmd->add_option("--estimator", a->estimator,
                 "ransac (descriptor matches + RANSAC/SVD) | icp | plane-icp | gicp (dense, from identity) | "
                 "hybrid (RANSAC refined by --dense; dense alone when RANSAC fails)")
      ->capture_default_str();
  cmd->add_option("--correspondence", a->correspondence,
                 "descriptors (feature matching) | klt (Shi-Tomasi corners tracked by pyramidal KLT)")
      ->capture_default_str();
  cmd->add_option("--klt-mode", a->klt_mode,
                 "With --correspondence klt: chain (frame by frame from the origin through every frame up to "
                 "the candidate, each step forward-backward checked) | direct (origin -> candidate in one step)")
      ->capture_default_str();
  cmd->add_option("--dense", a->dense, "The hybrid's refinement: icp | plane-icp | gicp")->capture_default_str();
  cmd->add_option("--dense-points", a->dense_points, "Point budget of the dense clouds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--ransac-threshold", a->ransac_threshold_m, "RANSAC inlier distance [m] (published: 0.03-0.065)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--ransac-iterations", a->ransac_iterations, "RANSAC hypotheses at most")->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--min-inliers", a->min_inliers, "Inliers for a valid registration")->capture_default_str();
  cmd->add_flag("--depth-weighted", a->depth_weighted, "Weight the least-squares refit by Kinect depth noise (z^2)");
  cmd->add_option("--robust-scale", a->robust_scale_m, "Cauchy scale [m] of a reweighted refit on the inliers (0: off)")
      ->capture_default_str();
  cmd->add_option("--selector-stride", a->selector_stride, "k of --selector stride")->capture_default_str();
  cmd->add_flag_callback("--no-verify", [a] { a->verify.enabled = false; },
               "IFS without its verification (the paper's rule alone). By default IFS takes a candidate beyond the window's best-supported frame only when a witness "
               "(a nearer frame above the threshold) registers to it with the same motion");
  cmd->add_flag_callback("--no-backtrack", [a] { a->backtrack = false; },
               "Declare a tracking break as soon as no frame of a keyframe's window registers to it. By default "
               "the keyframe before it is tried on the same frames first");
  cmd->add_option("--verify-translation", a->verify.translation_m,
                 "IFS verification: largest disagreement of the two routes [m]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--verify-rotation", a->verify.rotation_deg,
                 "IFS verification: largest disagreement of the two routes [deg]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--verify-witnesses", a->verify.max_witnesses,
                 "IFS verification: witness frames tried per candidate at most")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--keyframes", a->keyframes_file, "Frame indices for --selector manual, one per line");
  cmd->add_option("--sharpness-level", a->sharpness_level, "Factor on the window's mean sharpness (--selector sharpness)")
      ->capture_default_str();
  cmd->add_option("--voxel", a->voxel_m, "Map voxel size [m]")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_flag("--no-map", a->no_map, "Do not fuse map.ply");
  cmd->add_flag("--full-matrix", a->full_matrix,
                "Also register every frame to each of the N before it: matrix.csv (slow; for histogram pictures)");
  cmd->add_flag("--quiet", a->quiet, "Print nothing on success");
  add_source_options(*cmd, a->source);
  cmd->callback([a] { run_run(*a); });
}

}  // namespace ifs::cli
