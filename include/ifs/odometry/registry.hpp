// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The built-in selectors and estimators by name: a new one is its own header plus one line here (registry.cpp).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <ifs/core/frame.hpp>
#include <ifs/pipeline/any.hpp>
#include <ifs/pipeline/config.hpp>
#include <ifs/registration/dense.hpp>

namespace ifs {

/// A selector make_pipeline can build: `--selector NAME`.
struct SelectorEntry {
  std::string name;
  std::function<AnyFrameSelector(const PipelineConfig&)> make;
};

/// What an estimator needs besides itself: the per-frame cloud its store must keep (null: none).
struct EstimatorParts {
  AnyRigidEstimator estimator;
  std::function<std::shared_ptr<const PreparedCloud>(const Frame&)> make_cloud;
  /// Make each frame's cloud on first use instead of at extraction (estimators that need clouds
  /// for few frames: `auto`); the frame's pixels are kept until its features are released.
  bool lazy_cloud = false;
};

/// An estimator make_pipeline can build: `--estimator NAME`.
struct EstimatorEntry {
  std::string name;
  std::function<EstimatorParts(const PipelineConfig&)> make;
};

/// The built-in selectors: ifs, consecutive, stride, manual, sharpness.
const std::vector<SelectorEntry>& selector_registry();
/// The built-in estimators: ransac, icp, plane-icp, gicp, hybrid (refined by config.dense).
const std::vector<EstimatorEntry>& estimator_registry();

/// "a, b or c": the names of a registry, for messages.
template <class Entry>
std::string registry_names(const std::vector<Entry>& entries) {
  std::string s;
  for (std::size_t i = 0; i < entries.size(); ++i)
    s += (i == 0 ? "" : i + 1 == entries.size() ? " or " : ", ") + entries[i].name;
  return s;
}

}  // namespace ifs
