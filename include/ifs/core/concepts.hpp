// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The component contracts of the pipeline as C++20 concepts. Under C++17 this header declares
// nothing: the contracts are then the comments at each component (frame_source.hpp,
// feature_store.hpp, pipeline.hpp, selectors.hpp, ransac.hpp, icp.hpp) and are checked when
// the pipeline (or ICP estimator) template is instantiated.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/core/frame_source.hpp>
#include <ifs/core/point_cloud.hpp>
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

/// The nearest-neighbour search of the ICP estimators (icp.hpp): exact nearest within a
/// squared radius and k nearest, ties to the lower index; the points outlive the index.
template <class I>
concept NeighbourIndexLike = std::default_initializable<I> &&
    requires(I i, const I ci, const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& q, double& d2) {
  i.build(pts);
  { ci.size() } -> std::convertible_to<std::size_t>;
  { ci.nearest(q, 1.0, d2) } -> std::convertible_to<int>;
  { ci.knn(q, 1) } -> std::convertible_to<std::vector<int>>;
};

static_assert(FrameSelectorLike<IfsSelector> && FrameSelectorLike<ConsecutiveSelector> &&
              FrameSelectorLike<StrideSelector> && FrameSelectorLike<ManualSelector> &&
              FrameSelectorLike<SharpnessSelector>);
static_assert(RigidEstimatorLike<RansacSvdEstimator>);
static_assert(NeighbourIndexLike<KdTree3>);

}  // namespace ifs
#endif
