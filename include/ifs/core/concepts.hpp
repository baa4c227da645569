// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The component contracts of the pipeline as C++20 concepts. Under C++17 this header declares
// nothing: the contracts are then the comments at each component (frame_source.hpp,
// feature_store.hpp, pipeline.hpp, selectors.hpp, ransac.hpp) and are checked when the
// pipeline template is instantiated.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/core/frame_source.hpp>
#include <ifs/core/ransac.hpp>
#include <ifs/core/rigid.hpp>
#include <ifs/core/selectors.hpp>

#ifdef IFS_HAS_CONCEPTS
#include <concepts>

namespace ifs {

/// Extracts features once per frame and keeps them until the pipeline releases the frame.
template <class S>
concept FeatureStoreLike = requires(S s, const S cs, const Frame& f, std::size_t i) {
  { s.add(f) } -> std::convertible_to<std::shared_ptr<const FrameFeatures>>;
  s.release(i);
  { cs.size() } -> std::convertible_to<std::size_t>;
};

/// Matches the origin's descriptors (Match::query) to a candidate's (Match::train).
template <class M>
concept WindowMatcherLike = requires(const M m, const FrameFeatures& a, const FrameFeatures& b) {
  { m.match(a, b) } -> std::convertible_to<std::vector<Match>>;
};

/// Chooses the next origin among the window's frames, registering only those it needs.
template <class S>
concept FrameSelectorLike = requires(const S s, Window& w) {
  { s.select(w) } -> std::same_as<Selection>;
};

/// Estimates T_origin_candidate from 3D-3D correspondences.
template <class E>
concept RigidEstimatorLike = requires(const E e, const Correspondences& c) {
  { e.estimate(c) } -> std::same_as<RigidResult>;
};

static_assert(FrameSelectorLike<IfsSelector> && FrameSelectorLike<ConsecutiveSelector> &&
              FrameSelectorLike<StrideSelector> && FrameSelectorLike<ManualSelector> &&
              FrameSelectorLike<SharpnessSelector>);
static_assert(RigidEstimatorLike<RansacSvdEstimator>);

}  // namespace ifs
#endif
