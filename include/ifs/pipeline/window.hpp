// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// What a FrameSelector decides on: the origin's Window (lazy, memoised registrations) and its Selection.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include <ifs/core/error.hpp>
#include <ifs/core/pose.hpp>

namespace ifs {

/// What a selector knows of a frame in the window before registering it.
struct WindowFrame {
  std::size_t frame_index = 0;
  double timestamp_s = 0.0;
  double sharpness = 0.0;
  std::size_t features = 0;
};

/// A registration of a window frame to the origin (or, for Window::relate, to another window
/// frame), as a selector sees it.
struct Evaluation {
  bool valid = false;
  int inliers = 0;
  Pose T_origin_candidate = Pose::Identity();  ///< meaningful only when valid
};

/// The origin's window: the frames after the origin (position 0 is the next frame) and a
/// lazy, memoised registration of each of them to the origin. Selectors register only the
/// frames they need (IFS all of them, `consecutive` one). A window may also relate two of its
/// frames to each other (relate(a, b): frame b registered to frame a), when the pipeline that
/// built it gives it the means (`register_pair`); selectors use it to verify a choice.
class Window {
 public:
  using PairFn = std::function<Evaluation(std::size_t, std::size_t)>;
  Window(std::size_t origin_frame_index, std::vector<WindowFrame> frames,
         std::function<Evaluation(std::size_t)> register_position, PairFn register_pair = {})
      : origin_(origin_frame_index),
        frames_(std::move(frames)),
        evals_(frames_.size()),
        register_(std::move(register_position)),
        register_pair_(std::move(register_pair)) {}

  std::size_t origin_frame_index() const noexcept { return origin_; }
  std::size_t size() const noexcept { return frames_.size(); }
  bool empty() const noexcept { return frames_.empty(); }
  const WindowFrame& frame(std::size_t pos) const { return frames_.at(pos); }
  const std::vector<WindowFrame>& frames() const noexcept { return frames_; }

  /// Registers position `pos` to the origin (once; later calls return the stored result).
  const Evaluation& evaluate(std::size_t pos) {
    auto& e = evals_.at(pos);
    if (!e) e = register_(pos);
    return *e;
  }
  bool evaluated(std::size_t pos) const { return evals_.at(pos).has_value(); }
  /// The stored result; nullopt when the position was not registered.
  const std::optional<Evaluation>& result(std::size_t pos) const { return evals_.at(pos); }

  /// Whether relate() is available.
  bool can_relate() const noexcept { return bool(register_pair_); }
  /// Registers position `b` to position `a` (T_a_b in Evaluation::T_origin_candidate), once.
  /// Throws InvalidArgument when the window cannot relate its frames or a position is outside it.
  const Evaluation& relate(std::size_t a, std::size_t b) {
    if (!register_pair_) throw InvalidArgument("this window cannot relate its frames (no register_pair)");
    if (a >= size() || b >= size() || a == b) throw InvalidArgument("Window::relate: positions out of range or equal");
    auto it = pairs_.find({a, b});
    if (it == pairs_.end()) it = pairs_.emplace(std::make_pair(a, b), register_pair_(a, b)).first;
    return it->second;
  }

 private:
  std::size_t origin_;
  std::vector<WindowFrame> frames_;
  std::vector<std::optional<Evaluation>> evals_;
  std::function<Evaluation(std::size_t)> register_;
  PairFn register_pair_;
  std::map<std::pair<std::size_t, std::size_t>, Evaluation> pairs_;
};

/// A selector's decision.
struct Selection {
  enum class Rule {
    kFurthestMaximum,  ///< IFS: the furthest local maximum above the threshold
    kFallbackBest,     ///< IFS: none qualified, the best valid frame
    kNext,             ///< consecutive / sharpness: the next (sharp) frame
    kStride,           ///< stride: the k-th frame
    kManual,           ///< manual: the next listed keyframe
    kDense,            ///< no feature support in the window: the pipeline's dense fallback
    kNone,             ///< nothing can be registered: a tracking break
    kEnd,              ///< the selector wants no further keyframes (manual list exhausted)
  };
  std::optional<std::size_t> chosen;  ///< window position of the next origin
  Rule rule = Rule::kNone;
  double threshold = 0.0;                  ///< IFS dynamic threshold (inliers)
  std::vector<std::size_t> local_maxima;   ///< IFS: positions of the histogram's local maxima
  /// IFS with verification: each candidate checked, furthest first.
  struct Check {
    std::size_t candidate = 0;   ///< window position
    std::size_t witness = 0;     ///< window position of the witness that decided (when registered)
    std::size_t tries = 0;       ///< witnesses tried
    bool registered = false;     ///< the candidate registered to a witness
    double translation_m = 0.0;  ///< disagreement of the two routes (when registered)
    double rotation_deg = 0.0;
    bool agreed = false;
  };
  std::vector<Check> checks;
};

inline const char* rule_name(Selection::Rule r) {
  switch (r) {
    case Selection::Rule::kFurthestMaximum: return "furthest-maximum";
    case Selection::Rule::kFallbackBest: return "fallback-best";
    case Selection::Rule::kNext: return "next";
    case Selection::Rule::kStride: return "stride";
    case Selection::Rule::kManual: return "manual";
    case Selection::Rule::kDense: return "dense";
    case Selection::Rule::kNone: return "break";
    case Selection::Rule::kEnd: return "end";
  }
  return "?";
}

}  // namespace ifs
