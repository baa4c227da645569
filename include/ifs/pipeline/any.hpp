// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// One run-time wrapper per seam (FeatureStore, WindowMatcher, FrameSelector, RigidEstimator),
// all over FrameData, so that a pipeline composed at run time (make_pipeline) instantiates
// Pipeline once: RuntimePipeline. (The FrameSource seam's run-time form is FrameSource itself.)
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <ifs/core/error.hpp>
#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/pipeline/contracts.hpp>
#include <ifs/pipeline/pipeline.hpp>
#include <ifs/pipeline/window.hpp>
#include <ifs/registration/dense.hpp>
#include <ifs/registration/rigid.hpp>
#include <ifs/registration/rigid_result.hpp>

namespace ifs {

/// Any FeatureStore whose features are FrameData (or whose extractor's are FrameFeatures:
/// they are wrapped into FrameData).
class AnyFeatureStore {
 public:
  AnyFeatureStore() = default;
  template <class Store, class = std::enable_if_t<!std::is_same_v<std::decay_t<Store>, AnyFeatureStore>>>
  explicit AnyFeatureStore(Store store) : self_(std::make_shared<Model<Store>>(std::move(store))) {
    static_assert(traits::check_feature_store<Store>());
    static_assert(std::is_same_v<traits::features_t<Store>, FrameData>, "AnyFeatureStore: the store's features must be FrameData");
  }
  std::shared_ptr<const FrameData> add(const Frame& f) { return checked().add(f); }
  void release(std::size_t frame_index) { checked().release(frame_index); }
  std::size_t size() const { return self_ ? self_->size() : 0; }
  /// Whether the wrapped store extracts apart from keeping (extract(), add(frame, features)):
  /// then frames' features can be made on other threads.
  bool extracts_apart() const { return self_ && self_->extracts_apart(); }
  /// The wrapped store's extract(f); InvalidArgument where it has none (extracts_apart()).
  std::shared_ptr<const FrameData> extract(const Frame& f) const {
    if (!self_) throw InvalidArgument("AnyFeatureStore: empty (no store assigned)");
    return self_->extract(f);
  }
  /// The wrapped store's add(f, features); InvalidArgument where it has none.
  std::shared_ptr<const FrameData> add(const Frame& f, std::shared_ptr<const FrameData> features) {
    return checked().add(f, std::move(features));
  }

 private:
  template <class S>
  using extract_t = decltype(std::declval<const S&>().extract(std::declval<const Frame&>()));
  struct Concept {
    virtual ~Concept() = default;
    virtual std::shared_ptr<const FrameData> add(const Frame& f) = 0;
    virtual void release(std::size_t i) = 0;
    virtual std::size_t size() const = 0;
    virtual bool extracts_apart() const = 0;
    virtual std::shared_ptr<const FrameData> extract(const Frame& f) const = 0;
    virtual std::shared_ptr<const FrameData> add(const Frame& f, std::shared_ptr<const FrameData> features) = 0;
  };
  template <class Store>
  struct Model final : Concept {
    static constexpr bool kApart = traits::detected_exact_v<std::shared_ptr<const FrameData>, extract_t, Store>;
    explicit Model(Store s) : store(std::move(s)) {}
    std::shared_ptr<const FrameData> add(const Frame& f) override { return store.add(f); }
    void release(std::size_t i) override { store.release(i); }
    std::size_t size() const override { return store.size(); }
    bool extracts_apart() const override { return kApart; }
    std::shared_ptr<const FrameData> extract(const Frame& f) const override {
      if constexpr (kApart) return store.extract(f);
      else throw InvalidArgument("AnyFeatureStore: the store has no extract()");
    }
    std::shared_ptr<const FrameData> add(const Frame& f, std::shared_ptr<const FrameData> features) override {
      if constexpr (kApart) return store.add(f, std::move(features));
      else throw InvalidArgument("AnyFeatureStore: the store has no add(frame, features)");
    }
    Store store;
  };
  Concept& checked() {
    if (!self_) throw InvalidArgument("AnyFeatureStore: empty (no store assigned)");
    return *self_;
  }
  std::shared_ptr<Concept> self_;
};

/// Any WindowMatcher over FrameData (or FrameFeatures): descriptor matches are lifted to 3D
/// here, so the wrapper always gives Correspondences; observe() reaches matchers that have it.
/// Copies share the wrapped matcher.
class AnyWindowMatcher {
 public:
  AnyWindowMatcher() = default;
  template <class M, class = std::enable_if_t<!std::is_same_v<std::decay_t<M>, AnyWindowMatcher>>>
  explicit AnyWindowMatcher(M matcher) : matches_concurrently(traits::matcher_matches_concurrently(matcher)) {
    static_assert(traits::check_window_matcher<M, FrameData>());
    auto m = std::make_shared<M>(std::move(matcher));
    match_ = [m](const FrameData& o, const FrameData& c) -> Correspondences {
      if constexpr (traits::gives_correspondences_v<M, FrameData>)
        return m->match(o, c);
      else
        return lift_matches(o, c, m->match(o, c));
    };
    if constexpr (traits::has_observe_v<M, FrameData>) observe_ = [m](const FrameData& f) { m->observe(f); };
  }
  Correspondences match(const FrameData& origin, const FrameData& candidate) const {
    if (!match_) throw InvalidArgument("AnyWindowMatcher: empty (no matcher assigned)");
    return match_(origin, candidate);
  }
  void observe(const FrameData& f) const {
    if (observe_) observe_(f);
  }
  bool matches_concurrently = false;  ///< the wrapped matcher's

 private:
  std::function<Correspondences(const FrameData&, const FrameData&)> match_;
  std::function<void(const FrameData&)> observe_;
};

/// Any FrameSelector. Its optional hooks become run-time values: ready() forwards to the
/// selector's or is the default rule; `backtracks` and name() are the selector's.
class AnyFrameSelector {
 public:
  AnyFrameSelector() = default;
  template <class S, class = std::enable_if_t<!std::is_same_v<std::decay_t<S>, AnyFrameSelector>>>
  explicit AnyFrameSelector(S selector)
      : backtracks(traits::selector_backtracks(selector)),
        evaluates_every_position(traits::selector_evaluates_every_position(selector)),
        name_(traits::name_of(selector)) {
    static_assert(traits::check_frame_selector<S>());
    auto s = std::make_shared<const S>(std::move(selector));
    select_ = [s](Window& w) { return s->select(w); };
    if constexpr (traits::has_ready_v<S>)
      ready_ = [s](const Window& w, std::size_t n) { return bool(s->ready(w, n)); };
    else
      ready_ = [](const Window& w, std::size_t n) { return w.size() >= n; };
  }
  Selection select(Window& w) const {
    if (!select_) throw InvalidArgument("AnyFrameSelector: empty (no selector assigned)");
    return select_(w);
  }
  bool ready(const Window& w, std::size_t window_size) const { return ready_ ? ready_(w, window_size) : w.size() >= window_size; }
  std::string name() const { return name_; }

  bool backtracks = true;
  bool evaluates_every_position = false;

 private:
  std::function<Selection(Window&)> select_;
  std::function<bool(const Window&, std::size_t)> ready_;
  std::string name_ = "custom";
};

/// Any RigidEstimator over FrameData (or one that needs the correspondences only).
class AnyRigidEstimator {
 public:
  AnyRigidEstimator() = default;
  template <class E, class = std::enable_if_t<!std::is_same_v<std::decay_t<E>, AnyRigidEstimator>>>
  explicit AnyRigidEstimator(E estimator) {
    static_assert(traits::check_rigid_estimator<E, FrameData>());
    auto e = std::make_shared<const E>(std::move(estimator));
    estimate_ = [e](const Correspondences& c, const FrameData& o, const FrameData& k) {
      if constexpr (traits::has_frame_estimate_v<E, FrameData>)
        return e->estimate(c, o, k);
      else
        return e->estimate(c);
    };
    if constexpr (traits::has_complete_v<E, FrameData>)
      complete_ = [e](const RigidResult& r, const FrameData& o, const FrameData& k) { return e->complete(r, o, k); };
    if constexpr (traits::has_refine_v<E, FrameData>)
      refine_ = [e](const RigidResult& r, const FrameData& o, const FrameData& k) { return e->refine(r, o, k); };
    if constexpr (traits::has_estimate_dense_v<E, FrameData>)
      dense_ = [e](const FrameData& o, const FrameData& k, const Pose& initial) { return e->estimate_dense(o, k, initial); };
  }
  RigidResult estimate(const Correspondences& c, const FrameData& origin, const FrameData& candidate) const {
    if (!estimate_) throw InvalidArgument("AnyRigidEstimator: empty (no estimator assigned)");
    return estimate_(c, origin, candidate);
  }
  /// The wrapped estimator's complete(), or `r` unchanged when it has none.
  RigidResult complete(const RigidResult& r, const FrameData& origin, const FrameData& candidate) const {
    return complete_ ? complete_(r, origin, candidate) : r;
  }
  /// The wrapped estimator's refine(), or `r` unchanged when it has none.
  RigidResult refine(const RigidResult& r, const FrameData& origin, const FrameData& candidate) const {
    return refine_ ? refine_(r, origin, candidate) : r;
  }
  /// Whether the wrapped estimator has estimate_dense() (the pipeline's dense fallback needs it).
  bool dense_available() const noexcept { return bool(dense_); }
  /// The wrapped estimator's estimate_dense(), or an invalid result when it has none.
  RigidResult estimate_dense(const FrameData& origin, const FrameData& candidate, const Pose& initial) const {
    if (dense_) return dense_(origin, candidate, initial);
    RigidResult r;
    r.failure = "the estimator has no dense registration";
    return r;
  }

 private:
  std::function<RigidResult(const Correspondences&, const FrameData&, const FrameData&)> estimate_;
  std::function<RigidResult(const RigidResult&, const FrameData&, const FrameData&)> complete_;
  std::function<RigidResult(const RigidResult&, const FrameData&, const FrameData&)> refine_;
  std::function<RigidResult(const FrameData&, const FrameData&, const Pose&)> dense_;
};

/// The pipeline composed at run time: one instantiation for every configuration.
using RuntimePipeline = Pipeline<PushOnly, AnyFeatureStore, AnyWindowMatcher, AnyFrameSelector, AnyRigidEstimator>;

}  // namespace ifs
