// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The policy-based IFS pipeline: Source -> Store (features, once per frame) -> Selector
// (which frame of the origin's window comes next) -> Matcher + Estimator (registration).
#pragma once

#include <chrono>
#include <cstddef>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <ifs/core/concepts.hpp>
#include <ifs/core/error.hpp>
#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/core/ransac.hpp>
#include <ifs/core/rigid.hpp>
#include <ifs/core/selectors.hpp>
#include <ifs/core/trajectory.hpp>

namespace ifs {

/// Settings of the pipeline itself (each policy has its own).
struct PipelineSettings {
  std::size_t window_size = 30;      ///< N: frames after the origin it may be registered to
  std::size_t min_features = 10;     ///< a frame with fewer features cannot start a segment
  std::size_t max_buffer = 0;        ///< frames buffered at most before deciding (0: 4 N)
  /// Keyframe events carry the frame's pixels (for map fusion). When false, pixels are dropped
  /// as soon as the features are extracted: memory is then the features of the window only.
  bool keep_keyframe_pixels = true;
  /// When no frame of the origin's window registers to it (a dead end), the previous keyframe
  /// is tried on the same frames before a tracking break is declared: the dead-end keyframe
  /// stays in the trajectory and the next one is registered to the keyframe before it.
  /// Selectors may opt out (`static constexpr bool backtracks = false`: the manual list).
  bool backtrack = true;
};

/// A keyframe: a frame selected as origin, with its pose.
struct KeyframeEvent {
  Frame frame;                 ///< the frame (pixels only when keep_keyframe_pixels)
  Pose T_world_camera = Pose::Identity();
  int segment = 0;             ///< segments are separated by tracking breaks
  bool segment_start = false;  ///< first keyframe of its segment: no registration to a previous one
  RigidResult registration;    ///< T_origin_candidate to the reference keyframe (invalid at a segment start)
  /// The keyframe it was registered to: the previous one, or the one before it after a
  /// backtrack (unset at a segment start).
  std::optional<std::size_t> reference_frame_index;
};

/// One frame as it left the buffer.
struct FrameRecord {
  std::size_t frame_index = 0;
  double timestamp_s = 0.0;
  int inliers = -1;       ///< to the last origin it was registered to; -1 when never registered
  bool valid = false;     ///< that registration was valid
  bool selected = false;  ///< became a keyframe
  double sharpness = 0.0;
  std::size_t features = 0;
  int segment = -1;       ///< -1 when the frame belongs to no segment
};

/// One origin's window and the decision taken on it.
struct WindowRecord {
  std::size_t origin_frame_index = 0;
  std::vector<std::size_t> frame_indices;
  std::vector<int> inliers;  ///< -1 where the selector did not register the frame
  std::vector<bool> valid;
  Selection selection;
  std::optional<std::size_t> chosen_frame_index;
  bool backtrack = false;  ///< the origin is the keyframe before a dead end (PipelineSettings::backtrack)
};

/// A tracking break: no frame of the origin's window could be registered.
struct TrackingBreak {
  std::size_t after_frame_index = 0;  ///< the last keyframe of the ended segment
  int new_segment = 0;
};

/// What one push() or finish() produced.
struct StepOutput {
  std::vector<KeyframeEvent> keyframes;
  std::vector<FrameRecord> frames;
  std::vector<WindowRecord> windows;
  std::vector<TrackingBreak> breaks;
  void append(StepOutput&& o) {
    for (auto& k : o.keyframes) keyframes.push_back(std::move(k));
    frames.insert(frames.end(), o.frames.begin(), o.frames.end());
    windows.insert(windows.end(), o.windows.begin(), o.windows.end());
    breaks.insert(breaks.end(), o.breaks.begin(), o.breaks.end());
  }
};

/// Accumulated time per stage [s].
struct StageTimes {
  double features_s = 0.0;
  double matching_s = 0.0;
  double ransac_s = 0.0;
  double selection_s = 0.0;  ///< selector logic, excluding the registrations it asked for
  std::size_t registrations = 0;
  std::size_t backtracks = 0;  ///< dead ends bridged from the keyframe before them
};

/// Matcher contract (a pipeline's Matcher provides):
///   std::vector<Match> match(const FrameFeatures& origin, const FrameFeatures& candidate) const; // required
/// Match::query indexes the origin's features, Match::train the candidate's.

/// A source slot for pipelines that are only pushed to (no source of their own).
struct PushOnly {};

/// The pipeline. Its policies are public members: tune them directly
/// (`p.estimator.settings.inlier_threshold_m = 0.05`). Frames are pushed one at a time
/// (push / finish, bounded delay of at most the window size) or pulled from `source` (run).
///
/// Source:    PushOnly, a FrameSource-like type, or a pointer to one (std::unique_ptr<FrameSource>)
/// Store:     FeatureStore contract (feature_store.hpp)
/// Matcher:   Matcher contract (above)
/// Selector:  FrameSelector contract (selectors.hpp)
/// Estimator: RigidEstimator contract (ransac.hpp)
template <class Source, class Store, class Matcher, class Selector, class Estimator = RansacSvdEstimator>
#ifdef IFS_HAS_CONCEPTS
  requires FeatureStoreLike<Store> && WindowMatcherLike<Matcher> && FrameSelectorLike<Selector> &&
           RigidEstimatorLike<Estimator>
#endif
class Pipeline {
 public:
  Source source;
  Store store;
  Matcher matcher;
  Selector selector;
  Estimator estimator;
  PipelineSettings settings;

  Pipeline() = default;
  Pipeline(Source src, Store st, Matcher m, Selector sel, Estimator est = {}, PipelineSettings ps = {})
      : source(std::move(src)), store(std::move(st)), matcher(std::move(m)), selector(std::move(sel)),
        estimator(std::move(est)), settings(ps) {}

  /// Pushes the next frame. Frames must come in order. Returns what became final.
  StepOutput push(Frame frame) {
    if (settings.window_size == 0) throw InvalidArgument("pipeline window size must be at least 1");
    StepOutput out;
    Entry e;
    const auto t0 = Clock::now();
    e.features = store.add(frame);
    times_.features_s += seconds_since(t0);
    if (!settings.keep_keyframe_pixels) {  // only the features are needed from here on
      frame.color = {};
      frame.depth = {};
      frame.storage.reset();
    }
    e.frame = std::move(frame);
    buffer_.push_back(std::move(e));
    if (!origin_) start_segment(out);
    while (origin_ && (is_ready() || buffer_.size() >= max_buffer())) step(out, false);
    return out;
  }

  /// Ends the stream: decides on the frames still buffered.
  StepOutput finish() {
    StepOutput out;
    if (!origin_) start_segment(out);
    while (origin_ && !buffer_.empty()) step(out, true);
    for (auto& e : buffer_) release_entry(e, out, false);
    buffer_.clear();
    if (origin_) {
      Entry last = std::move(*origin_);
      origin_.reset();
      release_entry(last, out, !pending_start_, /*as_origin=*/true);
      pending_start_ = false;
    }
    return out;
  }

  /// Pulls every frame from `source`; `on_step(const StepOutput&)` sees each step's output.
  template <class OnStep>
  StepOutput run(OnStep&& on_step) {
    static_assert(!std::is_same_v<Source, PushOnly>, "run() needs a source; push() frames instead");
    StepOutput all;
    while (auto f = next_frame()) {
      StepOutput o = push(std::move(*f));
      on_step(o);
      all.append(std::move(o));
    }
    StepOutput o = finish();
    on_step(o);
    all.append(std::move(o));
    return all;
  }
  StepOutput run() {
    return run([](const StepOutput&) {});
  }

  const StageTimes& times() const noexcept { return times_; }
  int segments() const noexcept { return segment_ + 1; }
  std::size_t buffered() const noexcept { return buffer_.size(); }

 private:
  using Clock = std::chrono::steady_clock;
  static double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }

  struct Entry {
    Frame frame;
    std::shared_ptr<const FrameFeatures> features;
    std::optional<Evaluation> last_eval;  ///< registration to the current origin
    RigidResult last_result;              ///< of that registration (for the chosen one: its edge)
    Pose pose = Pose::Identity();         ///< T_world_camera, once it is a keyframe
    bool selected = false;
    int segment = -1;
  };
  // A keyframe a window is registered to: the origin, or the keyframe before it (kept for
  // backtracking; its features outlive its release from the store).
  struct Reference {
    std::size_t frame_index = 0;
    std::shared_ptr<const FrameFeatures> features;
    Pose pose = Pose::Identity();
  };
  static Reference reference_of(const Entry& e) { return {e.frame.index, e.features, e.pose}; }

  std::optional<Frame> next_frame() {
    if constexpr (std::is_pointer_v<Source> || is_smart_pointer<Source>::value)
      return source->next();
    else
      return source.next();
  }
  template <class T, class = void>
  struct is_smart_pointer : std::false_type {};
  template <class T>
  struct is_smart_pointer<T, std::void_t<decltype(std::declval<T&>().operator->())>> : std::true_type {};

  std::size_t max_buffer() const {
    return settings.max_buffer ? settings.max_buffer : 4 * settings.window_size;
  }

  template <class S, class = void>
  struct has_ready : std::false_type {};
  template <class S>
  struct has_ready<S, std::void_t<decltype(std::declval<const S&>().ready(std::declval<const Window&>(),
                                                                        std::size_t{}))>> : std::true_type {};

  bool is_ready() {
    if (buffer_.empty()) return false;
    if constexpr (has_ready<Selector>::value) {
      Window w = make_window(buffer_.size());
      return selector.ready(w, settings.window_size);
    } else {
      return buffer_.size() >= settings.window_size;
    }
  }

  // The window of the first n buffered frames, registered to `ref` (the origin, or the keyframe
  // before it when backtracking).
  Window make_window(std::size_t n, const Reference& ref) {
    std::vector<WindowFrame> frames;
    frames.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& f = *buffer_[i].features;
      frames.push_back({buffer_[i].frame.index, buffer_[i].frame.timestamp_s, f.sharpness, f.size()});
    }
    return Window(
        ref.frame_index, std::move(frames),
        [this, features = ref.features](std::size_t pos) { return register_position(*features, pos); },
        [this](std::size_t a, std::size_t b) { return register_pair(a, b); });
  }
  Window make_window(std::size_t n) { return make_window(n, reference_of(*origin_)); }

  Evaluation register_position(const FrameFeatures& ref, std::size_t pos) {
    Entry& cand = buffer_[pos];
    cand.last_result = register_features(ref, *cand.features);
    cand.last_eval = Evaluation{cand.last_result.valid, cand.last_result.inliers, cand.last_result.T_origin_candidate};
    return *cand.last_eval;
  }

  // Window::relate: frame b of the window registered to frame a (a selector's check).
  Evaluation register_pair(std::size_t a, std::size_t b) {
    const RigidResult r = register_features(*buffer_[a].features, *buffer_[b].features);
    return Evaluation{r.valid, r.inliers, r.T_origin_candidate};
  }

  RigidResult register_features(const FrameFeatures& origin, const FrameFeatures& cand) {
    const auto t0 = Clock::now();
    const std::vector<Match> matches = matcher.match(origin, cand);
    const auto t1 = Clock::now();
    const Correspondences c = lift_matches(origin, cand, matches);
    RigidResult r;
    if constexpr (has_frame_estimate<Estimator>::value)
      r = estimator.estimate(c, origin, cand);
    else
      r = estimator.estimate(c);
    times_.matching_s += std::chrono::duration<double>(t1 - t0).count();
    times_.ransac_s += seconds_since(t1);
    ++times_.registrations;
    return r;
  }

  // Lets the selector decide on window `w` and records the decision.
  Selection decide(Window& w, StepOutput& out, bool backtrack) {
    const double reg_before = times_.matching_s + times_.ransac_s;
    const auto t0 = Clock::now();
    Selection sel = selector.select(w);
    times_.selection_s += seconds_since(t0) - (times_.matching_s + times_.ransac_s - reg_before);

    WindowRecord rec;
    rec.origin_frame_index = w.origin_frame_index();
    rec.backtrack = backtrack;
    for (std::size_t i = 0; i < w.size(); ++i) {
      rec.frame_indices.push_back(w.frame(i).frame_index);
      rec.inliers.push_back(w.result(i) ? w.result(i)->inliers : -1);
      rec.valid.push_back(w.result(i) ? w.result(i)->valid : false);
    }
    if (sel.chosen && (*sel.chosen >= w.size() || !w.result(*sel.chosen) || !w.result(*sel.chosen)->valid))
      throw InvalidArgument("selector '" + selector_name() + "' chose a frame it did not register validly");
    if (sel.chosen) rec.chosen_frame_index = w.frame(*sel.chosen).frame_index;
    rec.selection = sel;
    out.windows.push_back(std::move(rec));
    return sel;
  }

  // Window position p becomes the origin, registered to `ref`: the origin or, when
  // `backtracked`, the keyframe before it. The frames before p leave unselected.
  void advance(StepOutput& out, std::size_t p, const Reference& ref, bool backtracked) {
    for (std::size_t i = 0; i < p; ++i) release_entry(buffer_[i], out, false);
    Entry chosen = std::move(buffer_[p]);
    buffer_.erase(buffer_.begin(), buffer_.begin() + std::ptrdiff_t(p) + 1);
    chosen.pose = ref.pose * chosen.last_result.T_origin_candidate;
    // After a backtrack the reference stays the keyframe before the next origin: the dead end
    // is not one to return to.
    previous_ = backtracked ? ref : reference_of(*origin_);
    release_entry(*origin_, out, true, /*as_origin=*/true);
    origin_ = std::move(chosen);
    for (auto& e : buffer_) e.last_eval.reset();
    emit_keyframe(out, false, ref.frame_index);
  }

  // Decides on the current window and advances the origin (or backtracks, or breaks the segment).
  void step(StepOutput& out, bool at_end) {
    // The window is what is buffered: at most N frames, except for a selector with its own
    // ready() (manual), which may look further, up to max_buffer.
    const std::size_t n = has_ready<Selector>::value ? buffer_.size() : std::min(buffer_.size(), settings.window_size);
    Window w = make_window(n);
    Selection sel = decide(w, out, false);

    if (sel.chosen) {
      if (pending_start_) {  // the segment's first registration: its origin becomes a keyframe
        emit_keyframe(out, true);
        pending_start_ = false;
      }
      advance(out, *sel.chosen, reference_of(*origin_), /*backtracked=*/false);
      return;
    }
    if (settings.backtrack && selector_backtracks() && !pending_start_ && previous_ &&
        sel.rule != Selection::Rule::kEnd) {
      // A dead end: the keyframe before the origin may still reach the frames after it.
      Window back = make_window(n, *previous_);
      const Selection bsel = decide(back, out, true);
      if (bsel.chosen) {
        ++times_.backtracks;
        const Reference ref = *previous_;
        advance(out, *bsel.chosen, ref, /*backtracked=*/true);
        return;
      }
    }
    if (sel.rule == Selection::Rule::kEnd) {
      for (auto& e : buffer_) release_entry(e, out, false);
      buffer_.clear();
      return;
    }
    if (pending_start_) {
      // A segment starts only at a frame that registers to a frame of its window: this one
      // does not, so it is dropped and the next frame is tried (no new break is declared).
      Entry dropped = std::move(*origin_);
      origin_.reset();
      release_entry(dropped, out, false);
      start_segment(out);
      return;
    }
    if (at_end) {
      // Nothing left registers to the origin: the remaining frames stay unregistered.
      for (auto& e : buffer_) release_entry(e, out, false);
      buffer_.clear();
      return;
    }
    // Tracking break: the segment ends at the origin; a new one starts at the next frame
    // that can be registered, placed at the last known pose (its relation to the previous
    // segment is unknown).
    out.breaks.push_back({origin_->frame.index, segment_ + 1});
    last_pose_ = origin_->pose;
    release_entry(*origin_, out, true, true);
    origin_.reset();
    previous_.reset();
    ++segment_;
    start_segment(out);
  }

  void start_segment(StepOutput& out) {
    while (!buffer_.empty() && buffer_.front().features->size() < settings.min_features) {
      release_entry(buffer_.front(), out, false);
      buffer_.pop_front();
    }
    previous_.reset();  // a segment's first keyframe has none before it
    if (buffer_.empty()) return;
    origin_ = std::move(buffer_.front());
    buffer_.pop_front();
    origin_->pose = last_pose_;
    origin_->last_result = RigidResult{};
    pending_start_ = true;  // a keyframe once it registers to a frame of its window
    for (auto& e : buffer_) e.last_eval.reset();
  }

  void emit_keyframe(StepOutput& out, bool segment_start, std::optional<std::size_t> reference = std::nullopt) {
    KeyframeEvent k;
    k.reference_frame_index = reference;
    k.frame = origin_->frame;
    if (!settings.keep_keyframe_pixels) {
      k.frame.color = {};
      k.frame.depth = {};
      k.frame.storage.reset();
    }
    k.T_world_camera = origin_->pose;
    k.segment = segment_;
    k.segment_start = segment_start;
    k.registration = origin_->last_result;
    k.registration.inlier_indices.clear();
    out.keyframes.push_back(std::move(k));
    origin_->selected = true;
    origin_->segment = segment_;
  }

  // A frame leaves the pipeline: its record is final and its features are released.
  void release_entry(Entry& e, StepOutput& out, bool selected, bool as_origin = false) {
    FrameRecord r;
    r.frame_index = e.frame.index;
    r.timestamp_s = e.frame.timestamp_s;
    if (e.last_eval) r.inliers = e.last_eval->inliers, r.valid = e.last_eval->valid;
    if (as_origin && e.selected && e.last_result.correspondences > 0)
      r.inliers = e.last_result.inliers, r.valid = e.last_result.valid;
    r.selected = selected && e.selected;
    r.sharpness = e.features ? e.features->sharpness : 0.0;
    r.features = e.features ? e.features->size() : 0;
    r.segment = e.selected ? e.segment : (origin_ ? segment_ : -1);
    out.frames.push_back(r);
    store.release(e.frame.index);
    e.frame = Frame{};
  }

  template <class E, class = void>
  struct has_frame_estimate : std::false_type {};
  template <class E>
  struct has_frame_estimate<E, std::void_t<decltype(std::declval<const E&>().estimate(
                                   std::declval<const Correspondences&>(), std::declval<const FrameFeatures&>(),
                                   std::declval<const FrameFeatures&>()))>> : std::true_type {};

  template <class S, class = void>
  struct has_name : std::false_type {};
  template <class S>
  struct has_name<S, std::void_t<decltype(std::declval<const S&>().name())>> : std::true_type {};

  template <class S, class = void>
  struct has_backtracks : std::false_type {};
  template <class S>
  struct has_backtracks<S, std::void_t<decltype(S::backtracks)>> : std::true_type {};
  static constexpr bool selector_backtracks() {
    if constexpr (has_backtracks<Selector>::value)
      return Selector::backtracks;
    else
      return true;
  }

  std::string selector_name() const {
    if constexpr (has_name<Selector>::value)
      return selector.name();
    else
      return "custom";
  }

  std::deque<Entry> buffer_;
  std::optional<Entry> origin_;
  std::optional<Reference> previous_;
  Pose last_pose_ = Pose::Identity();
  int segment_ = 0;
  bool pending_start_ = false;
  StageTimes times_;
};

}  // namespace ifs
