// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The pipeline's seams (FrameSource, FeatureStore, WindowMatcher, FrameSelector, RigidEstimator)
// and the ICP NeighbourIndex: each contract stated once, optional hooks included.
//
// Each contract is a set of public traits in ifs::traits (C++17), checked by
// traits::check_<contract><T>() with one readable static_assert message per missing member;
// under C++20 the same traits are the concepts ifs::contract::<Contract>. This header includes
// no implementation; the conformance suites (ifs/testing/*.hpp) check every built-in policy against it.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <ifs/core/config.hpp>
#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/core/trajectory.hpp>
#include <ifs/pipeline/window.hpp>
#include <ifs/registration/rigid.hpp>
#include <ifs/registration/rigid_result.hpp>

namespace ifs::traits {

namespace detail {
struct Nonesuch {};
template <class Default, class, template <class...> class Op, class... Args>
struct Detector {
  using type = Default;
};
template <class Default, template <class...> class Op, class... Args>
struct Detector<Default, std::void_t<Op<Args...>>, Op, Args...> {
  using type = Op<Args...>;
};
}  // namespace detail

/// Op<Args...>, or detail::Nonesuch when it is ill-formed.
template <template <class...> class Op, class... Args>
using detected_t = typename detail::Detector<detail::Nonesuch, void, Op, Args...>::type;
template <class Expected, template <class...> class Op, class... Args>
inline constexpr bool detected_exact_v = std::is_same_v<Expected, detected_t<Op, Args...>>;
template <class To, template <class...> class Op, class... Args>
inline constexpr bool detected_convertible_v =
    !std::is_same_v<detail::Nonesuch, detected_t<Op, Args...>> && std::is_convertible_v<detected_t<Op, Args...>, To>;

// ---- FrameSource ------------------------------------------------------------------------------
// Required:
//   std::optional<Frame> next();               the next frame, nullopt at the end; throws
//                                              InputError for a frame that cannot be read;
//                                              timestamps do not decrease
//   std::optional<std::size_t> size() const;   frames it yields, when known
//   const Trajectory* ground_truth() const;    T_world_camera by timestamp, or nullptr
// Optional: std::string kind() const (a short name: "7scenes", "tum", "oni"); double fps() const.
// A pipeline's source may also be a pointer (raw or smart) to such a type, or PushOnly.
template <class S> using source_next_t = decltype(std::declval<S&>().next());
template <class S> using source_size_t = decltype(std::declval<const S&>().size());
template <class S> using source_ground_truth_t = decltype(std::declval<const S&>().ground_truth());
template <class S> inline constexpr bool has_next_frame_v = detected_exact_v<std::optional<Frame>, source_next_t, S>;
template <class S>
inline constexpr bool has_source_size_v = detected_convertible_v<std::optional<std::size_t>, source_size_t, S>;
template <class S>
inline constexpr bool has_ground_truth_v = detected_convertible_v<const Trajectory*, source_ground_truth_t, S>;
template <class S>
inline constexpr bool is_frame_source_v = has_next_frame_v<S> && has_source_size_v<S> && has_ground_truth_v<S>;
template <class P> using arrow_t = decltype(std::declval<P&>().operator->());
/// A raw or smart pointer to a source (the pipeline calls source->next()).
template <class P>
inline constexpr bool is_source_pointer_v =
    std::is_pointer_v<P> || !std::is_same_v<detail::Nonesuch, detected_t<arrow_t, P>>;

// ---- FeatureStore -----------------------------------------------------------------------------
// Required:
//   std::shared_ptr<const F> add(const Frame& f);   extract once and keep (a second add of the
//                                                   same frame index returns what is kept); F is
//                                                   FrameFeatures or derived from it (what the
//                                                   matcher and estimator also need of a frame:
//                                                   registration/dense.hpp's DenseFeatures)
//   void release(std::size_t frame_index);          the window has passed the frame
//   std::size_t size() const;                       frames kept
// features_t<S> is F.
template <class S> using store_add_t = decltype(std::declval<S&>().add(std::declval<const Frame&>()));
template <class S> using store_release_t = decltype(std::declval<S&>().release(std::size_t{}));
template <class S> using store_size_t = decltype(std::declval<const S&>().size());
template <class S, class = void>
struct FeaturesOf {
  using type = detail::Nonesuch;
};
template <class S>
struct FeaturesOf<S, std::void_t<store_add_t<S>>> {
  using type = std::decay_t<decltype(*std::declval<store_add_t<S>>())>;
};
/// The per-frame type a FeatureStore keeps.
template <class S> using features_t = typename FeaturesOf<S>::type;
template <class S>
inline constexpr bool has_store_add_v =
    std::is_base_of_v<FrameFeatures, features_t<S>> &&
    std::is_convertible_v<detected_t<store_add_t, S>, std::shared_ptr<const features_t<S>>>;
template <class S> inline constexpr bool has_store_release_v = !std::is_same_v<detail::Nonesuch, detected_t<store_release_t, S>>;
template <class S> inline constexpr bool has_store_size_v = detected_convertible_v<std::size_t, store_size_t, S>;
template <class S>
inline constexpr bool is_feature_store_v = has_store_add_v<S> && has_store_release_v<S> && has_store_size_v<S>;

// ---- WindowMatcher ----------------------------------------------------------------------------
// Required (F: the store's features):
//   R match(const F& origin, const F& candidate);   R is either
//       std::vector<Match>   descriptor matches (Match::query: origin's row, train: candidate's);
//                            the pipeline lifts them to 3D with lift_matches, or
//       Correspondences      3D-3D pairs the matcher made itself (KLT tracks)
// Optional:
//   void observe(const F& f);   sees every frame once, in stream order, as the store adds it
//                               (frames the selector will skip included): KLT chains
//   static constexpr bool matches_concurrently;   (default false; a data member in run-time
//                               wrappers) match() is const and safe to call from several
//                               threads at once: Pipeline::parallel may then use it
// match may be non-const; a matcher is used by one pipeline at a time.
template <class M, class F> using matcher_match_t = decltype(std::declval<M&>().match(std::declval<const F&>(), std::declval<const F&>()));
template <class M, class F> using matcher_observe_t = decltype(std::declval<M&>().observe(std::declval<const F&>()));
template <class M> using matches_concurrently_t = decltype(M::matches_concurrently);
template <class M>
bool matcher_matches_concurrently(const M& matcher) {
  if constexpr (!std::is_same_v<detail::Nonesuch, detected_t<matches_concurrently_t, M>>)
    return bool(matcher.matches_concurrently);
  else
    return false;
}
template <class M, class F = FrameFeatures>
inline constexpr bool gives_matches_v = detected_exact_v<std::vector<Match>, matcher_match_t, M, F>;
template <class M, class F = FrameFeatures>
inline constexpr bool gives_correspondences_v = detected_exact_v<Correspondences, matcher_match_t, M, F>;
template <class M, class F = FrameFeatures>
inline constexpr bool has_observe_v = !std::is_same_v<detail::Nonesuch, detected_t<matcher_observe_t, M, F>>;
template <class M, class F = FrameFeatures>
inline constexpr bool is_window_matcher_v = gives_matches_v<M, F> || gives_correspondences_v<M, F>;

// ---- FrameSelector ----------------------------------------------------------------------------
// Required:
//   Selection select(Window& w) const;   chooses the next origin among the window's positions; it
//                                        may only choose one whose evaluate() is valid, registers
//                                        only the positions it needs, and may verify a choice
//                                        with Window::relate when the window can_relate()
// Optional:
//   bool ready(const Window& w, std::size_t window_size) const;   enough frames buffered to
//                                        decide (default: w.size() >= window_size); a selector
//                                        with ready() decides on every buffered frame
//   std::string name() const;            (default "custom"), for messages
//   static constexpr bool backtracks;    (default true; a data member in run-time wrappers)
//                                        whether the pipeline may ask it to
//                                        decide on the window of the keyframe before a dead end
//                                        (PipelineSettings::backtrack); a hand-picked list says false
template <class S> using selector_select_t = decltype(std::declval<const S&>().select(std::declval<Window&>()));
template <class S>
using selector_ready_t = decltype(std::declval<const S&>().ready(std::declval<const Window&>(), std::size_t{}));
template <class T> using name_t = decltype(std::declval<const T&>().name());
template <class S> using backtracks_t = decltype(S::backtracks);
template <class S> inline constexpr bool has_select_v = detected_exact_v<Selection, selector_select_t, S>;
template <class S> inline constexpr bool has_ready_v = detected_convertible_v<bool, selector_ready_t, S>;
template <class T> inline constexpr bool has_name_v = detected_convertible_v<std::string, name_t, T>;
template <class S> inline constexpr bool is_frame_selector_v = has_select_v<S>;
/// The selector's `backtracks` (a static constexpr or, for run-time wrappers, a data member),
/// true when it has none.
template <class S>
bool selector_backtracks(const S& selector) {
  if constexpr (!std::is_same_v<detail::Nonesuch, detected_t<backtracks_t, S>>)
    return bool(selector.backtracks);
  else
    return true;
}
//   static constexpr bool evaluates_every_position;   (default false; a data member in run-time
//                                        wrappers) whether select() registers every position of
//                                        the window (IFS does): the pipeline may then make those
//                                        registrations up front, concurrently (Pipeline::parallel)
template <class S> using evaluates_every_position_t = decltype(S::evaluates_every_position);
template <class S>
bool selector_evaluates_every_position(const S& selector) {
  if constexpr (!std::is_same_v<detail::Nonesuch, detected_t<evaluates_every_position_t, S>>)
    return bool(selector.evaluates_every_position);
  else
    return false;
}
/// The policy's name(), or "custom".
template <class T>
std::string name_of(const T& policy) {
  if constexpr (has_name_v<T>)
    return policy.name();
  else
    return "custom";
}

// ---- RigidEstimator ---------------------------------------------------------------------------
// Required, at least one of (F: the store's features; the pipeline prefers the second):
//   RigidResult estimate(const Correspondences& c) const;                  from 3D-3D pairs
//   RigidResult estimate(const Correspondences& c, const F& origin,
//                        const F& candidate) const;                        with the frames' own
//                                                                          data too (dense clouds)
// The result's T_origin_candidate maps candidate points into the origin frame; `valid` false
// with `failure` saying why; `inliers` is what a selector's histogram counts.
template <class E> using estimate_t = decltype(std::declval<const E&>().estimate(std::declval<const Correspondences&>()));
template <class E, class F>
using estimate_frames_t = decltype(std::declval<const E&>().estimate(
    std::declval<const Correspondences&>(), std::declval<const F&>(), std::declval<const F&>()));
template <class E> inline constexpr bool has_estimate_v = detected_exact_v<RigidResult, estimate_t, E>;
template <class E, class F = FrameFeatures>
inline constexpr bool has_frame_estimate_v = detected_exact_v<RigidResult, estimate_frames_t, E, F>;
template <class E, class F = FrameFeatures>
inline constexpr bool is_rigid_estimator_v = has_estimate_v<E> || has_frame_estimate_v<E, F>;
// Optional hooks:
//   RigidResult complete(const RigidResult& r, const F& origin, const F& candidate) const;
//            the work estimate() deferred (it may return a cheaper result that is enough for
//            the selector: validity and inlier count), done for every registration kept (keyframe
//            steps, the back-end's edges): what estimate() would have returned without deferral
//   RigidResult refine(const RigidResult& r, const F& origin, const F& candidate) const;
//            the chosen keyframe step only (once per keyframe, not per window frame): a
//            costlier estimate started from r (dense alignment), or r itself
//   RigidResult estimate_dense(const F& origin, const F& candidate, const Pose& initial) const;
//            a registration without feature matches, started from `initial` (a motion
//            prediction): the pipeline's dead-end fallback when no frame of a window has
//            feature support (PipelineSettings::dense_fallback)
template <class E, class F>
using refine_t = decltype(std::declval<const E&>().refine(std::declval<const RigidResult&>(), std::declval<const F&>(),
                                                          std::declval<const F&>()));
template <class E, class F>
using complete_t = decltype(std::declval<const E&>().complete(std::declval<const RigidResult&>(), std::declval<const F&>(),
                                                              std::declval<const F&>()));
template <class E, class F>
using estimate_dense_t = decltype(std::declval<const E&>().estimate_dense(std::declval<const F&>(), std::declval<const F&>(),
                                                                          std::declval<const Pose&>()));
template <class E, class F = FrameFeatures>
inline constexpr bool has_refine_v = detected_exact_v<RigidResult, refine_t, E, F>;
template <class E, class F = FrameFeatures>
inline constexpr bool has_complete_v = detected_exact_v<RigidResult, complete_t, E, F>;
template <class E, class F = FrameFeatures>
inline constexpr bool has_estimate_dense_v = detected_exact_v<RigidResult, estimate_dense_t, E, F>;
//   bool dense_available() const;   run-time wrappers: whether estimate_dense() is real
template <class E> using dense_available_t = decltype(std::declval<const E&>().dense_available());
template <class E>
bool dense_available(const E& estimator) {
  if constexpr (detected_exact_v<bool, dense_available_t, E>)
    return estimator.dense_available();
  else
    return true;
}

// ---- NeighbourIndex (the ICP estimators' nearest-neighbour search) ------------------------------
// Required (default constructible):
//   void build(const std::vector<Eigen::Vector3d>& points);   the points outlive the index
//   std::size_t size() const;
//   int nearest(const Eigen::Vector3d& q, double max_d2, double& d2) const;   exact nearest within
//            the squared radius (inclusive), -1 when none; ties to the lower index
//   std::vector<int> knn(const Eigen::Vector3d& q, int k) const;   k nearest, nearest first,
//            ties to the lower index
// Optional (detail::has_nearest_hint_v, registration/kdtree.hpp; KdTree3 has it):
//   int nearest(const Eigen::Vector3d& q, double max_d2, double& d2, int hint) const;   the same
//            answer, from a starting guess (an index, or -1): ICP passes each point's previous
//            neighbour
template <class I> using index_build_t = decltype(std::declval<I&>().build(std::declval<const std::vector<Eigen::Vector3d>&>()));
template <class I> using index_size_t = decltype(std::declval<const I&>().size());
template <class I>
using index_nearest_t = decltype(std::declval<const I&>().nearest(std::declval<const Eigen::Vector3d&>(), 1.0, std::declval<double&>()));
template <class I> using index_knn_t = decltype(std::declval<const I&>().knn(std::declval<const Eigen::Vector3d&>(), 1));
template <class I>
inline constexpr bool is_neighbour_index_v =
    std::is_default_constructible_v<I> && !std::is_same_v<detail::Nonesuch, detected_t<index_build_t, I>> &&
    detected_convertible_v<std::size_t, index_size_t, I> && detected_convertible_v<int, index_nearest_t, I> &&
    detected_convertible_v<std::vector<int>, index_knn_t, I>;

// ---- checks with readable messages (C++17 and C++20 alike) -------------------------------------
template <class S>
constexpr bool check_frame_source() {
  static_assert(has_next_frame_v<S>, "ifs FrameSource: needs `std::optional<Frame> next()`");
  static_assert(has_source_size_v<S>, "ifs FrameSource: needs `std::optional<std::size_t> size() const`");
  static_assert(has_ground_truth_v<S>, "ifs FrameSource: needs `const Trajectory* ground_truth() const`");
  return is_frame_source_v<S>;
}
template <class S>
constexpr bool check_feature_store() {
  static_assert(has_store_add_v<S>,
                "ifs FeatureStore: needs `std::shared_ptr<const F> add(const Frame&)`, F derived from FrameFeatures");
  static_assert(has_store_release_v<S>, "ifs FeatureStore: needs `void release(std::size_t frame_index)`");
  static_assert(has_store_size_v<S>, "ifs FeatureStore: needs `std::size_t size() const`");
  return is_feature_store_v<S>;
}
template <class M, class F = FrameFeatures>
constexpr bool check_window_matcher() {
  static_assert(is_window_matcher_v<M, F>,
                "ifs WindowMatcher: needs `std::vector<Match> match(const F& origin, const F& candidate)` or "
                "`Correspondences match(const F& origin, const F& candidate)` (F: the store's features)");
  return is_window_matcher_v<M, F>;
}
template <class S>
constexpr bool check_frame_selector() {
  static_assert(has_select_v<S>, "ifs FrameSelector: needs `Selection select(Window&) const`");
  return is_frame_selector_v<S>;
}
template <class E, class F = FrameFeatures>
constexpr bool check_rigid_estimator() {
  static_assert(is_rigid_estimator_v<E, F>,
                "ifs RigidEstimator: needs `RigidResult estimate(const Correspondences&) const` or "
                "`RigidResult estimate(const Correspondences&, const F& origin, const F& candidate) const`");
  return is_rigid_estimator_v<E, F>;
}
template <class I>
constexpr bool check_neighbour_index() {
  static_assert(is_neighbour_index_v<I>,
                "ifs NeighbourIndex: needs default construction, build(points), size(), "
                "nearest(q, max_d2, d2) and knn(q, k)");
  return is_neighbour_index_v<I>;
}

}  // namespace ifs::traits

#ifdef IFS_HAS_CONCEPTS
/// The contracts as C++20 concepts: the traits above, so the two cannot disagree.
namespace ifs::contract {
template <class S>
concept FrameSource = traits::has_next_frame_v<S> && traits::has_source_size_v<S> && traits::has_ground_truth_v<S>;
template <class S>
concept FeatureStore = traits::has_store_add_v<S> && traits::has_store_release_v<S> && traits::has_store_size_v<S>;
template <class M, class F = FrameFeatures>
concept WindowMatcher = traits::is_window_matcher_v<M, F>;
template <class S>
concept FrameSelector = traits::has_select_v<S>;
template <class E, class F = FrameFeatures>
concept RigidEstimator = traits::is_rigid_estimator_v<E, F>;
template <class I>
concept NeighbourIndex = traits::is_neighbour_index_v<I>;
}  // namespace ifs::contract
#endif
