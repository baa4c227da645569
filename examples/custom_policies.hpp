// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// custom_selector's four policies (a FrameSelector, a RigidEstimator, a WindowMatcher, a FeatureStore), also enrolled in tests/conformance.
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/pipeline/feature_store.hpp>
#include <ifs/pipeline/window.hpp>
#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/registration/ransac.hpp>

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
