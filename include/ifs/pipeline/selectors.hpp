// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The built-in FrameSelectors: IFS (with its verification), consecutive, stride, manual, sharpness.
#pragma once

#include <algorithm>
#include <cstddef>
#include <functional>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <ifs/core/error.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/pipeline/contracts.hpp>
#include <ifs/pipeline/window.hpp>

namespace ifs {

/// The IFS rule on an inlier histogram (the paper, Section III.C):
/// local maxima of the histogram; threshold = mean inlier count of the frames with more than
/// four inliers; the chosen frame is the furthest local maximum whose count exceeds the
/// threshold and whose registration is valid. When none qualifies, the valid frame with most
/// inliers (the furthest among equals); when none is valid, nothing (a tracking break).
///
/// A position i is a local maximum when inliers[i] > 0, it is not below either neighbour and it
/// is above at least one of them (the window's ends have one neighbour). On a plateau every
/// member is a maximum, so "furthest" takes its far end.
inline Selection ifs_rule(const std::vector<int>& inliers, const std::vector<bool>& valid) {
  if (inliers.size() != valid.size()) throw InvalidArgument("ifs_rule: inliers and valid differ in size");
  Selection s;
  const std::size_t n = inliers.size();
  for (std::size_t i = 0; i < n; ++i) {
    const int c = inliers[i];
    if (c <= 0) continue;
    const bool has_l = i > 0, has_r = i + 1 < n;
    const int l = has_l ? inliers[i - 1] : -1, r = has_r ? inliers[i + 1] : -1;
    if (c >= l && c >= r && (c > l || c > r)) s.local_maxima.push_back(i);
  }
  double sum = 0.0;
  int count = 0;
  for (int c : inliers)
    if (c > 4) sum += c, ++count;
  s.threshold = count ? sum / count : 0.0;
  for (auto it = s.local_maxima.rbegin(); it != s.local_maxima.rend(); ++it)
    if (valid[*it] && inliers[*it] > s.threshold) {
      s.chosen = *it;
      s.rule = Selection::Rule::kFurthestMaximum;
      return s;
    }
  int best = -1;
  for (std::size_t i = 0; i < n; ++i)
    if (valid[i] && inliers[i] >= best) best = inliers[i], s.chosen = i;
  s.rule = s.chosen ? Selection::Rule::kFallbackBest : Selection::Rule::kNone;
  return s;
}

/// IFS verification (IfsSelector): how far a direct registration origin -> c may differ from
/// the route origin -> w -> c through a witness frame w and still count as the same motion.
struct VerifySettings {
  bool enabled = true;
  double translation_m = 0.10;
  double rotation_deg = 3.0;
  std::size_t max_witnesses = 3;  ///< witnesses tried per candidate at most
};

/// The Intelligent Frame Selector: registers every frame of the window to the origin and
/// applies ifs_rule to the inlier histogram.
///
/// Verification (on by default, when the window can relate its frames): the furthest local
/// maximum is often supported by few inliers, and on repetitive texture a few inliers can agree
/// on a motion one texture period off. A candidate c further than the window's best-supported
/// frame (most inliers) is therefore taken only when a witness confirms it: a nearer frame w
/// that registered to the origin above the threshold, to which c registers directly with the
/// same motion (origin -> w -> c agrees with origin -> c: their pose_difference within `verify`).
/// Witnesses are tried best-supported first, at most `verify.max_witnesses`; the first that c
/// registers to decides. A candidate no witness confirms is passed over for the next one, down
/// to the best-supported frame itself, which needs no check. Costs a registration per try.
struct IfsSelector {
  VerifySettings verify;
  static constexpr bool evaluates_every_position = true;
  std::string name() const { return "ifs"; }
  Selection select(Window& w) const {
    std::vector<int> inl(w.size());
    std::vector<bool> ok(w.size());
    for (std::size_t i = 0; i < w.size(); ++i) {
      const Evaluation& e = w.evaluate(i);
      inl[i] = e.inliers;
      ok[i] = e.valid;
    }
    Selection s = ifs_rule(inl, ok);
    if (!verify.enabled || !w.can_relate() || s.rule != Selection::Rule::kFurthestMaximum) return s;
    // Witnesses: valid frames above the threshold, best-supported first (nearest among equals).
    std::vector<std::size_t> witnesses;
    for (std::size_t i = 0; i < w.size(); ++i)
      if (ok[i] && inl[i] > s.threshold) witnesses.push_back(i);
    std::stable_sort(witnesses.begin(), witnesses.end(), [&](std::size_t x, std::size_t y) { return inl[x] > inl[y]; });
    const std::size_t best = witnesses.front();  // the rule's choice is valid and above the threshold: never empty
    for (auto it = s.local_maxima.rbegin(); it != s.local_maxima.rend(); ++it) {
      const std::size_t c = *it;
      if (c <= best) break;
      if (!ok[c] || inl[c] <= s.threshold) continue;
      Selection::Check chk;
      chk.candidate = c;
      std::size_t tries = 0;
      for (std::size_t wit : witnesses) {
        if (wit >= c) continue;  // (candidates passed over are further than c: never witnesses)
        if (tries == verify.max_witnesses) break;
        ++tries;
        const Evaluation& wc = w.relate(wit, c);
        if (!wc.valid) continue;
        chk.witness = wit;
        chk.registered = true;
        const PoseDifference d =
            pose_difference(w.result(c)->T_origin_candidate, w.result(wit)->T_origin_candidate * wc.T_origin_candidate);
        chk.translation_m = d.translation_m;
        chk.rotation_deg = d.rotation_deg;
        chk.agreed = chk.translation_m <= verify.translation_m && chk.rotation_deg <= verify.rotation_deg;
        break;
      }
      chk.tries = tries;
      s.checks.push_back(chk);
      if (chk.agreed) {
        s.chosen = c;
        return s;
      }
    }
    s.chosen = best;
    return s;
  }
};

/// Every frame registered to the previous one (the paper's "without IFS").
struct ConsecutiveSelector {
  std::string name() const { return "consecutive"; }
  bool ready(const Window& w, std::size_t) const { return w.size() >= 1; }
  Selection select(Window& w) const {
    Selection s;
    if (!w.empty() && w.evaluate(0).valid) s.chosen = 0, s.rule = Selection::Rule::kNext;
    return s;
  }
};

/// Every k-th frame: the frame k after the origin (the last one near the end of the stream).
struct StrideSelector {
  std::size_t k = 5;
  std::string name() const { return "stride"; }
  bool ready(const Window& w, std::size_t) const { return w.size() >= k; }
  Selection select(Window& w) const {
    if (k == 0) throw InvalidArgument("stride selector: k must be at least 1");
    Selection s;
    if (w.empty()) return s;
    const std::size_t p = std::min(k, w.size()) - 1;
    if (w.evaluate(p).valid) s.chosen = p, s.rule = Selection::Rule::kStride;
    return s;
  }
};

/// The human-assisted process: keyframes from a list of frame indices.
struct ManualSelector {
  std::set<std::size_t> keyframes;  ///< frame indices (Frame::index)
  /// The list names the keyframes: a dead end is a tracking break, not a detour through a frame
  /// the list does not name.
  static constexpr bool backtracks = false;
  std::string name() const { return "manual"; }

  std::optional<std::size_t> next_listed(std::size_t origin) const {
    auto it = keyframes.upper_bound(origin);
    if (it == keyframes.end()) return std::nullopt;
    return *it;
  }
  bool ready(const Window& w, std::size_t) const {
    const auto next = next_listed(w.origin_frame_index());
    return !next || (!w.empty() && w.frames().back().frame_index >= *next);
  }
  Selection select(Window& w) const {
    Selection s;
    const auto next = next_listed(w.origin_frame_index());
    if (!next) {
      s.rule = Selection::Rule::kEnd;
      return s;
    }
    for (std::size_t i = 0; i < w.size(); ++i) {
      // A listed frame missing from the stream (say, dropped by --stride): take the first after it.
      if (w.frame(i).frame_index < *next) continue;
      if (w.evaluate(i).valid) s.chosen = i, s.rule = Selection::Rule::kManual;
      return s;
    }
    return s;
  }
};

/// The blur-only baseline: skip frames whose sharpness is below the window's level (the mean
/// sharpness of the window times `level_factor`), take the nearest sharp frame that registers.
struct SharpnessSelector {
  double level_factor = 1.0;
  std::string name() const { return "sharpness"; }
  Selection select(Window& w) const {
    Selection s;
    if (w.empty()) return s;
    double mean = 0.0;
    for (const auto& f : w.frames()) mean += f.sharpness;
    mean /= double(w.size());
    s.threshold = mean * level_factor;
    for (std::size_t i = 0; i < w.size(); ++i)
      if (w.frame(i).sharpness >= s.threshold && w.evaluate(i).valid) {
        s.chosen = i;
        s.rule = Selection::Rule::kNext;
        return s;
      }
    return s;
  }
};

}  // namespace ifs
