// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The policy-based IFS pipeline: FrameSource -> FeatureStore (once per frame) -> FrameSelector
// (which frame of the origin's window comes next) -> WindowMatcher + RigidEstimator.
#pragma once

#include <chrono>
#include <cmath>
#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <ifs/core/error.hpp>
#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/pipeline/contracts.hpp>
#include <ifs/pipeline/records.hpp>
#include <ifs/pipeline/window.hpp>
#include <ifs/registration/guided_matching.hpp>
#include <ifs/registration/ransac.hpp>
#include <ifs/registration/rigid.hpp>

namespace ifs {

/// A source slot for pipelines that are only pushed to (no source of their own).
struct PushOnly {};

/// The pipeline. Its policies are public members: tune them directly
/// (`p.estimator.settings.inlier_threshold_m = 0.05`). Frames are pushed one at a time
/// (push / finish, bounded delay of at most the window size) or pulled from `source` (run).
/// Each policy is one of the seams of pipeline/contracts.hpp:
///
/// Source:    PushOnly, a FrameSource, or a pointer to one (std::unique_ptr<FrameSource>)
/// Store:     FeatureStore; its features type F (traits::features_t) is what the matcher and
///            the estimator are given of each frame
/// Matcher:   WindowMatcher over F (descriptor matches, lifted here, or correspondences)
/// Selector:  FrameSelector
/// Estimator: RigidEstimator over F
template <class Source, class Store, class Matcher, class Selector, class Estimator = RansacSvdEstimator>
#ifdef IFS_HAS_CONCEPTS
  requires contract::FeatureStore<Store> && contract::WindowMatcher<Matcher, traits::features_t<Store>> &&
           contract::FrameSelector<Selector> && contract::RigidEstimator<Estimator, traits::features_t<Store>>
#endif
class Pipeline {
  static_assert(traits::check_feature_store<Store>());
  static_assert(traits::check_window_matcher<Matcher, traits::features_t<Store>>());
  static_assert(traits::check_frame_selector<Selector>());
  static_assert(traits::check_rigid_estimator<Estimator, traits::features_t<Store>>());

 public:
  /// What the store keeps of each frame (FrameFeatures or derived from it).
  using Features = traits::features_t<Store>;

  Source source;
  Store store;
  Matcher matcher;
  Selector selector;
  Estimator estimator;
  PipelineSettings settings;
  /// Runs body(0), ..., body(n - 1), possibly at once on other threads; empty (the default):
  /// in turn, here. With it, a window's registrations to its origin are made up front,
  /// concurrently, where the selector asks for every one (evaluates_every_position: IFS) and
  /// the matcher allows it (matches_concurrently); the estimator's estimate() must then be
  /// safe to call concurrently (the built-in ones are). The output is the same either way.
  std::function<void(std::size_t, const std::function<void(std::size_t)>&)> parallel;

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
    if constexpr (traits::has_observe_v<Matcher, Features>) matcher.observe(*e.features);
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

  /// Registers `candidate` to `origin` with the pipeline's matcher and estimator, as every
  /// window registration does, outside the pipeline's bookkeeping (not counted in times()).
  RigidResult register_features(const Features& origin, const Features& candidate) {
    return register_timed(origin, candidate, nullptr, nullptr);
  }
  /// The same, completed where the estimator deferred work (its complete(), where it has one):
  /// for registrations kept as edges (the back-end's).
  RigidResult register_edge(const Features& origin, const Features& candidate) {
    return completed(register_features(origin, candidate), origin, candidate);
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
    std::shared_ptr<const Features> features;
    std::optional<Evaluation> last_eval;  ///< registration to the current origin
    std::size_t last_reference = 0;       ///< the frame index that registration was made to
    RigidResult last_result;              ///< of that registration (for the chosen one: its edge)
    Pose pose = Pose::Identity();         ///< T_world_camera, once it is a keyframe
    bool selected = false;
    int segment = -1;
  };
  // A keyframe a window is registered to: the origin, or the keyframe before it (kept for
  // backtracking; its features outlive its release from the store).
  struct Reference {
    std::size_t frame_index = 0;
    std::shared_ptr<const Features> features;
    Pose pose = Pose::Identity();
  };
  static Reference reference_of(const Entry& e) { return {e.frame.index, e.features, e.pose}; }

  std::optional<Frame> next_frame() {
    if constexpr (traits::is_source_pointer_v<Source>) {
      static_assert(traits::check_frame_source<std::remove_reference_t<decltype(*source)>>());
      return source->next();
    } else {
      static_assert(traits::check_frame_source<Source>());
      return source.next();
    }
  }

  std::size_t max_buffer() const { return settings.buffer_limit(); }

  bool is_ready() {
    if (buffer_.empty()) return false;
    if constexpr (traits::has_ready_v<Selector>) {
      Window w = make_window(buffer_.size());
      return selector.ready(w, settings.window_size);
    } else {
      return buffer_.size() >= settings.window_size;
    }
  }

  // The window of the first n buffered frames, registered to `ref` (the origin, or the keyframe
  // before it when backtracking).
  Window make_window(std::size_t n, const Reference& ref) {
    anchors_.clear();
    std::vector<WindowFrame> frames;
    frames.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& f = *buffer_[i].features;
      frames.push_back({buffer_[i].frame.index, buffer_[i].frame.timestamp_s, f.sharpness, f.size()});
    }
    return Window(
        ref.frame_index, std::move(frames),
        [this, features = ref.features, pose = ref.pose](std::size_t pos) { return register_position(*features, pose, pos); },
        [this](std::size_t a, std::size_t b) { return register_pair(a, b); });
  }
  Window make_window(std::size_t n) { return make_window(n, reference_of(*origin_)); }

  Evaluation register_position(const Features& ref, const Pose& ref_pose, std::size_t pos) {
    Entry& cand = buffer_[pos];
    const Pose predicted = predict(ref.frame_index, cand.frame.index);
    cand.last_result = register_timed(ref, *cand.features, &times_, &predicted);
    check_motion(cand.last_result, ref.frame_index, ref_pose, cand.frame.index);
    cand.last_eval = Evaluation{cand.last_result.valid, cand.last_result.inliers, cand.last_result.T_origin_candidate};
    cand.last_reference = ref.frame_index;
    if (cand.last_result.valid) anchors_.emplace_back(cand.frame.index, cand.last_result.T_origin_candidate);
    return *cand.last_eval;
  }

  // The predicted motion from the reference frame `ref_index` to frame `index`: the window's
  // nearest earlier registered frame (or the reference itself), carried forward at the
  // constant velocity of the last keyframe step (no velocity at a segment's start: standing).
  Pose predict(std::size_t ref_index, std::size_t index) const {
    std::size_t from = ref_index;
    Pose base = Pose::Identity();
    for (const auto& [i, T] : anchors_)
      if (i < index && i >= from) from = i, base = T;
    if (!velocity_) return base;
    return base * scale_motion(*velocity_, double(index - from));
  }

  // Window::relate: frame b of the window registered to frame a (a selector's check).
  Evaluation register_pair(std::size_t a, std::size_t b) {
    const RigidResult r = register_timed(*buffer_[a].features, *buffer_[b].features, &times_, nullptr);
    return Evaluation{r.valid, r.inliers, r.T_origin_candidate};
  }

  RigidResult estimate(const Correspondences& c, const Features& origin, const Features& candidate) const {
    if constexpr (traits::has_frame_estimate_v<Estimator, Features>)
      return estimator.estimate(c, origin, candidate);
    else
      return estimator.estimate(c);
  }

  // The registrations of the first n buffered frames to `ref` that the selector is about to ask
  // for, made now on `parallel` (see there); register_timed takes them from prefetched_.
  void prefetch(std::size_t n, const Reference& ref) {
    prefetched_.clear();
    if (!parallel || n < 2 || !traits::selector_evaluates_every_position(selector) ||
        !traits::matcher_matches_concurrently(matcher))
      return;
    std::vector<Prefetched> done(n);
    parallel(n, [&](std::size_t i) { done[i] = unguided(*ref.features, *buffer_[i].features); });
    for (std::size_t i = 0; i < n; ++i) {
      // Timed now (summed over the threads), so that the selector's own time stays its own.
      times_.matching_s += done[i].matching_s;
      times_.ransac_s += done[i].estimation_s;
      prefetched_.emplace(std::make_pair(ref.frame_index, buffer_[i].frame.index), std::move(done[i]));
    }
  }

  struct Prefetched {
    RigidResult r;
    double matching_s = 0.0, estimation_s = 0.0;
  };
  // Matching, then the estimator on the matches: the registration before any guided retry.
  Prefetched unguided(const Features& origin, const Features& candidate) {
    Prefetched p;
    const auto t0 = Clock::now();
    Correspondences c;
    if constexpr (traits::gives_correspondences_v<Matcher, Features>) {
      c = matcher.match(origin, candidate);
    } else {
      const std::vector<Match> matches = matcher.match(origin, candidate);
      c = lift_matches(origin, candidate, matches);
    }
    const auto t1 = Clock::now();
    p.r = estimate(c, origin, candidate);
    p.matching_s = std::chrono::duration<double>(t1 - t0).count();
    p.estimation_s = seconds_since(t1);
    return p;
  }

  // Registers candidate to origin; with a prediction, a result below the guided trigger is
  // retried on guided matches (descriptor matchers only) and the better-supported one kept.
  // Untimed (times null: register_features, which another thread may call) it neither reads
  // nor changes the pipeline's state.
  RigidResult register_timed(const Features& origin, const Features& candidate, StageTimes* times,
                             const Pose* prediction) {
    Prefetched p;  // a prefetched result's stage times were counted when it was made
    bool found = false;
    if (times) {
      if (auto it = prefetched_.find({origin.frame_index, candidate.frame_index}); it != prefetched_.end()) {
        p = std::move(it->second);
        prefetched_.erase(it);
        found = true;
      }
    }
    if (!found) p = unguided(origin, candidate);
    const auto t1 = Clock::now();
    RigidResult r = std::move(p.r);
    if constexpr (!traits::gives_correspondences_v<Matcher, Features>) {
      const GuidedSettings& g = settings.guided;
      if (prediction && g.enabled && (!r.valid || r.inliers < g.trigger_inliers)) {
        RigidResult guided = estimate(guided_correspondences(origin, candidate, *prediction, g), origin, candidate);
        if (guided.valid && (!r.valid || guided.inliers > r.inliers)) {
          r = std::move(guided);
          r.guided = true;
        }
      }
    }
    check_rotation_rate(r, origin, candidate);
    if (times) {
      const double retry_s = seconds_since(t1);
      if (!found) times->matching_s += p.matching_s, times->ransac_s += p.estimation_s;
      times->ransac_s += retry_s;
      ++times->registrations;
      times->registration.add(p.matching_s + p.estimation_s + retry_s);
    }
    return r;
  }

  RigidResult completed(RigidResult r, const Features& origin, const Features& candidate) const {
    if constexpr (traits::has_complete_v<Estimator, Features>) r = estimator.complete(r, origin, candidate);
    return r;
  }

  // PipelineSettings::max_rotation_rate_dps: a valid result turning faster than the bound over
  // the time between its frames becomes invalid.
  void check_rotation_rate(RigidResult& r, const Features& origin, const Features& candidate) const {
    const double rate = settings.max_rotation_rate_dps;
    const double dt = std::abs(candidate.timestamp_s - origin.timestamp_s);
    if (!r.valid || rate <= 0.0 || !(dt > 0.0)) return;
    const double deg = rotation_angle_rad(r.T_origin_candidate.linear()) * detail::kDegPerRad;
    if (deg > rate * dt) {
      r.valid = false;
      r.failure = "implausible rotation rate";
    }
  }

  // The track's velocity [m per frame, world]: the displacement of the last keyframe from the
  // earliest kept (the last one at least motion_gate_horizon frames before it, or the segment's
  // first), when they span at least a third of the horizon; nullopt before that.
  std::optional<Eigen::Vector3d> track_velocity() const {
    if (track_.size() < 2) return std::nullopt;
    const std::size_t span = track_.back().first - track_.front().first;
    if (3 * span < settings.motion_gate_horizon) return std::nullopt;
    return Eigen::Vector3d((track_.back().second - track_.front().second) / double(span));
  }

  // PipelineSettings::motion_gate_m: a valid result placing the candidate far from where the
  // track's velocity predicts it becomes invalid.
  void check_motion(RigidResult& r, std::size_t ref_index, const Pose& ref_pose, std::size_t index) const {
    if (!r.valid || !(settings.motion_gate_m > 0.0) || index <= ref_index) return;
    const std::optional<Eigen::Vector3d> v = track_velocity();
    if (!v) return;
    const Eigen::Vector3d predicted = *v * double(index - ref_index);
    const Eigen::Vector3d moved = ref_pose.linear() * r.T_origin_candidate.translation();
    if ((moved - predicted).norm() > settings.motion_gate_m + settings.motion_gate_fraction * predicted.norm()) {
      r.valid = false;
      r.failure = "far from the track's velocity";
    }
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
    {
      const auto t0 = Clock::now();
      chosen.last_result = completed(std::move(chosen.last_result), *ref.features, *chosen.features);
      if constexpr (traits::has_refine_v<Estimator, Features>)
        chosen.last_result = estimator.refine(chosen.last_result, *ref.features, *chosen.features);
      const double refine_s = seconds_since(t0);
      times_.ransac_s += refine_s;
      if constexpr (traits::has_complete_v<Estimator, Features> || traits::has_refine_v<Estimator, Features>)
        times_.refinement.add(refine_s);
    }
    chosen.pose = ref.pose * chosen.last_result.T_origin_candidate;
    if (track_.empty()) track_.emplace_back(ref.frame_index, ref.pose.translation());
    track_.emplace_back(chosen.frame.index, chosen.pose.translation());
    // The earliest kept keyframe is the last one at least motion_gate_horizon frames back, so a
    // keyframe step longer than the horizon still leaves two to measure the velocity by.
    while (track_.size() > 2 && track_.back().first - track_[1].first >= settings.motion_gate_horizon) track_.pop_front();
    if (chosen.frame.index > ref.frame_index)
      velocity_ = scale_motion(chosen.last_result.T_origin_candidate, 1.0 / double(chosen.frame.index - ref.frame_index));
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
    const std::size_t n = traits::has_ready_v<Selector> ? buffer_.size() : std::min(buffer_.size(), settings.window_size);
    Window w = make_window(n);
    prefetch(n, reference_of(*origin_));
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
      prefetch(n, *previous_);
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
    if constexpr (traits::has_estimate_dense_v<Estimator, Features>) {
      if (settings.dense_fallback && traits::dense_available(estimator)) {
        if (const std::optional<std::size_t> p = dense_choice(n, out)) {
          if (pending_start_) {
            emit_keyframe(out, true);
            pending_start_ = false;
          }
          advance(out, *p, reference_of(*origin_), /*backtracked=*/false);
          return;
        }
      }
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

  // The dense fallback on the first n buffered frames (PipelineSettings::dense_fallback): each
  // registered densely to the origin from its prediction; the furthest valid one whose overlap
  // is within 10% of the best. A result that left directions unobserved is valid only when the
  // prediction knows a motion to keep along them (a constant velocity). Recorded as a window with rule kDense (inliers: 0, the features
  // gave none; the dense pairs are in the keyframe's registration).
  std::optional<std::size_t> dense_choice(std::size_t n, StepOutput& out) {
    const Reference ref = reference_of(*origin_);
    anchors_.clear();
    WindowRecord rec;
    rec.origin_frame_index = ref.frame_index;
    std::vector<double> overlap(n, -1.0);
    double best = 0.0;
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < n; ++i) {
      Entry& cand = buffer_[i];
      const Pose predicted = predict(ref.frame_index, cand.frame.index);
      const auto t_reg = Clock::now();
      RigidResult r = estimator.estimate_dense(*ref.features, *cand.features, predicted);
      check_rotation_rate(r, *ref.features, *cand.features);
      ++times_.registrations;
      times_.registration.add(seconds_since(t_reg));
      if (r.valid && r.degenerate_dof > 0 && !velocity_) {
        // The unobserved directions would keep a prediction that knows no motion (a segment's
        // start): zero motion along a corridor's axis is a guess, not a registration.
        r.valid = false;
        r.failure = "degenerate geometry and no motion known";
      }
      rec.frame_indices.push_back(cand.frame.index);
      rec.inliers.push_back(0);
      rec.valid.push_back(r.valid);
      if (r.valid) {
        overlap[i] = r.correspondences > 0 ? double(r.inliers) / double(r.correspondences) : 0.0;
        best = std::max(best, overlap[i]);
        anchors_.emplace_back(cand.frame.index, r.T_origin_candidate);
      }
      cand.last_result = std::move(r);
      cand.last_result.inliers = 0;  // feature inliers: none (the histogram's count)
      cand.last_eval = Evaluation{cand.last_result.valid, 0, cand.last_result.T_origin_candidate};
      cand.last_reference = ref.frame_index;
    }
    times_.ransac_s += seconds_since(t0);
    std::optional<std::size_t> chosen;
    for (std::size_t i = n; i-- > 0;)
      if (overlap[i] >= 0.0 && overlap[i] >= 0.9 * best) {
        chosen = i;
        break;
      }
    rec.selection.rule = chosen ? Selection::Rule::kDense : Selection::Rule::kNone;
    rec.selection.chosen = chosen;
    if (chosen) rec.chosen_frame_index = buffer_[*chosen].frame.index;
    out.windows.push_back(std::move(rec));
    return chosen;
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
    velocity_.reset();  // a segment starts with no motion known
    track_.clear();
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
    if (!as_origin && !r.selected && e.last_eval && e.last_eval->valid) {
      r.reference_frame_index = e.last_reference;
      r.T_reference_frame = e.last_eval->T_origin_candidate;
    }
    r.sharpness = e.features ? e.features->sharpness : 0.0;
    r.features = e.features ? e.features->size() : 0;
    r.segment = e.selected ? e.segment : (origin_ ? segment_ : -1);
    out.frames.push_back(r);
    store.release(e.frame.index);
    e.frame = Frame{};
  }

  bool selector_backtracks() const { return traits::selector_backtracks(selector); }
  std::string selector_name() const { return traits::name_of(selector); }

  std::deque<Entry> buffer_;
  std::optional<Entry> origin_;
  std::optional<Reference> previous_;
  Pose last_pose_ = Pose::Identity();
  std::optional<Pose> velocity_;  ///< motion per frame of the last keyframe step
  std::deque<std::pair<std::size_t, Eigen::Vector3d>> track_;  ///< the segment's keyframes since the last one at least motion_gate_horizon frames back: index, position
  std::map<std::pair<std::size_t, std::size_t>, Prefetched> prefetched_;  ///< (reference, frame) -> its registration
  std::vector<std::pair<std::size_t, Pose>> anchors_;  ///< the current window's registered frames: index, T_ref_frame
  int segment_ = 0;
  bool pending_start_ = false;
  StageTimes times_;
};

}  // namespace ifs
