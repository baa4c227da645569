// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// custom_selector: every extension point of ifs::Pipeline in one file. The pipeline is a
// template over its policies; any type with the members a contract names plugs in, with no
// base class to derive from, no registration and no change to the library:
//
//   SharpestAwaySelector  a FrameSelector   (which frame of the window becomes the next keyframe)
//   RmseBoundEstimator    a RigidEstimator  (wraps RansacSvdEstimator, rejects loose fits)
//   MotionBoundMatcher    a Matcher         (wraps BruteForceMatcher, drops implausible matches)
//   CountingStore         a FeatureStore    (wraps WindowFeatureStore, records how many frames it held)
//
//   custom_selector DATASET_FOLDER [--first F] [--last L] [--out TRAJECTORY.tum]
//
// DATASET_FOLDER is any folder ifs::open_folder reads (7-Scenes, TUM, pose list); --first and
// --last pick frame positions (0-based, inclusive) through ifs::RangeSource. Prints a summary
// and, when the data set has ground truth, the ATE of the keyframe trajectory against it.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include <ifs/core/alignment.hpp>
#include <ifs/core/brute_force_matcher.hpp>
#include <ifs/core/decorators.hpp>
#include <ifs/core/error.hpp>
#include <ifs/core/feature_store.hpp>
#include <ifs/core/pipeline.hpp>
#include <ifs/core/ransac.hpp>
#include <ifs/core/selectors.hpp>
#include <ifs/core/tum_io.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/opencv/folder_sources.hpp>

/// A FrameSelector: take the sharpest frame of the window that registers to the origin, but
/// only among frames at least `min_gap` and at most `max_gap` frames after it (so keyframes are
/// neither redundant nor too far apart). Candidates are registered lazily in order of
/// decreasing sharpness and the first valid one wins, so a window costs few registrations.
/// When none of them registers, the furthest frame closer than `min_gap` that does is taken;
/// when none at all does, the selection is empty: a tracking break.
struct SharpestAwaySelector {
  std::size_t min_gap = 5;   // M
  std::size_t max_gap = 20;  // look no further than this

  /// Required: the decision on one window. Window::evaluate(pos) registers position `pos`
  /// to the origin (once, memoised); only a position whose evaluation is valid may be chosen.
  ifs::Selection select(ifs::Window& w) const {
    ifs::Selection s;
    std::vector<std::size_t> far, near;
    for (std::size_t pos = 0; pos < w.size(); ++pos) {
      const std::size_t gap = w.frame(pos).frame_index - w.origin_frame_index();
      if (gap > max_gap) break;
      (gap >= min_gap ? far : near).push_back(pos);
    }
    std::stable_sort(far.begin(), far.end(),
                     [&](std::size_t a, std::size_t b) { return w.frame(a).sharpness > w.frame(b).sharpness; });
    for (std::size_t pos : far)
      if (w.evaluate(pos).valid) {
        s.chosen = pos;
        s.rule = ifs::Selection::Rule::kNext;
        return s;
      }
    for (auto it = near.rbegin(); it != near.rend(); ++it)  // fallback: the frame nearest to M that registers
      if (w.evaluate(*it).valid) {
        s.chosen = *it;
        s.rule = ifs::Selection::Rule::kFallbackBest;
        return s;
      }
    return s;  // chosen empty, rule kNone: the pipeline starts a new segment
  }

  /// Optional: whether enough frames are buffered to decide. Without it the pipeline waits
  /// for `window_size` frames; this selector never looks beyond max_gap, so it decides sooner.
  /// (A selector with ready() sees everything buffered, up to PipelineSettings::max_buffer.)
  bool ready(const ifs::Window& w, std::size_t window_size) const {
    return !w.empty() && w.frames().back().frame_index - w.origin_frame_index() >= std::min(max_gap, window_size);
  }

  /// Optional: the name used in error messages.
  std::string name() const { return "sharpest-away"; }
};

/// A RigidEstimator: RANSAC + SVD as the library does it, but a registration whose inliers
/// fit worse than `max_rmse_m` (RMS distance after the refit) counts as invalid, so the
/// selector never picks it.
struct RmseBoundEstimator {
  ifs::RansacSvdEstimator ransac;
  double max_rmse_m = 0.02;

  /// Required: the transform T_origin_candidate (p_origin = T * p_candidate) and its verdict.
  ifs::RigidResult estimate(const ifs::Correspondences& c) const {
    ifs::RigidResult r = ransac.estimate(c);
    if (r.valid && r.inlier_rmse_m > max_rmse_m) {
      r.valid = false;
      r.failure = "inlier RMSE above the bound";
    }
    return r;
  }

  /// Optional: the fewest correspondences it can work with (default 3).
  int min_correspondences() const { return ransac.min_correspondences(); }
};

/// A Matcher: brute force with Lowe's ratio test, then matches whose keypoints lie more than
/// `max_motion_px` apart in the image are dropped (the camera cannot have moved that far
/// within one window).
struct MotionBoundMatcher {
  ifs::BruteForceMatcher inner;
  float max_motion_px = 250.0f;

  /// Required: matches from origin rows (Match::query) to candidate rows (Match::train).
  std::vector<ifs::Match> match(const ifs::FrameFeatures& origin, const ifs::FrameFeatures& candidate) const {
    std::vector<ifs::Match> m = inner.match(origin, candidate);
    const float max2 = max_motion_px * max_motion_px;
    m.erase(std::remove_if(m.begin(), m.end(),
                           [&](const ifs::Match& x) {
                             return (origin.keypoints[std::size_t(x.query)] - candidate.keypoints[std::size_t(x.train)])
                                        .squaredNorm() > max2;
                           }),
            m.end());
    return m;
  }
};

/// A FeatureStore: the library's window store, plus the most frames it ever held (bounded by
/// the window, whatever the sequence length).
struct CountingStore {
  ifs::WindowFeatureStore<ifs::FeatureExtractor> inner;
  std::size_t peak = 0;

  /// Required: the features of a frame, extracted once and kept until release().
  std::shared_ptr<const ifs::FrameFeatures> add(const ifs::Frame& f) {
    auto features = inner.add(f);
    peak = std::max(peak, inner.size());
    return features;
  }
  /// Required: the window has passed the frame; its features may go.
  void release(std::size_t frame_index) { inner.release(frame_index); }
  /// Required: frames kept now.
  std::size_t size() const { return inner.size(); }
};

namespace {

[[noreturn]] void usage(const char* argv0, const std::string& why) {
  std::fprintf(stderr, "custom_selector: %s\nusage: %s DATASET_FOLDER [--first F] [--last L] [--out TRAJECTORY.tum]\n",
               why.c_str(), argv0);
  std::exit(2);
}

std::size_t parse_count(const char* argv0, const std::string& flag, const char* s) {
  char* end = nullptr;
  const long long v = std::strtoll(s, &end, 10);
  if (*s == '\0' || *end != '\0' || v < 0) usage(argv0, flag + " needs a non-negative whole number, got '" + s + "'");
  return std::size_t(v);
}

}  // namespace

int main(int argc, char** argv) {
  std::string folder, out;
  ifs::RangeOptions range;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--first" && has_value) range.first = parse_count(argv[0], a, argv[++i]);
    else if (a == "--last" && has_value) range.last = parse_count(argv[0], a, argv[++i]);
    else if (a == "--out" && has_value) out = argv[++i];
    else if (!a.empty() && a[0] != '-' && folder.empty()) folder = a;
    else usage(argv[0], "unexpected argument '" + a + "'");
  }
  if (folder.empty()) usage(argv[0], "no DATASET_FOLDER given");

  try {
    using MyPipeline = ifs::Pipeline<std::unique_ptr<ifs::FrameSource>, CountingStore, MotionBoundMatcher,
                                     SharpestAwaySelector, RmseBoundEstimator>;
    ifs::PipelineSettings settings;
    settings.window_size = 30;
    settings.keep_keyframe_pixels = false;
    MyPipeline p(std::make_unique<ifs::RangeSource>(ifs::open_folder(folder), range),
                 CountingStore{ifs::WindowFeatureStore<ifs::FeatureExtractor>(ifs::FeatureExtractor{}), 0},
                 MotionBoundMatcher{}, SharpestAwaySelector{}, RmseBoundEstimator{}, settings);

    ifs::Trajectory trajectory;
    std::size_t frames = 0;
    p.run([&](const ifs::StepOutput& step) {
      frames += step.frames.size();
      for (const auto& k : step.keyframes) trajectory.push_back(k.frame.timestamp_s, k.T_world_camera);
    });
    if (trajectory.empty()) throw ifs::InputError(folder, "no frame could start a trajectory");
    if (!out.empty()) ifs::write_tum(out, trajectory);

    std::printf("%s: %zu frames, %zu keyframes, %d segment(s), %zu registrations, at most %zu frames' features held\n",
                folder.c_str(), frames, trajectory.size(), p.segments(), p.times().registrations, p.store.peak);
    if (const ifs::Trajectory* gt = p.source->ground_truth(); gt && !gt->empty()) {
      const ifs::AteResult ate = ifs::absolute_trajectory_error(*gt, trajectory);
      if (ate.valid)
        std::printf("ATE RMSE %.4f m (max %.4f m) over %zu keyframes\n", ate.translation.rmse, ate.translation.max,
                    ate.translation.pairs);
      else
        std::printf("ATE: fewer than 3 keyframes match the ground truth in time\n");
    }
    return 0;
  } catch (const ifs::InputError& e) {
    std::fprintf(stderr, "custom_selector: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "custom_selector: %s\n", e.what());
    return 1;
  }
}
