// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// WindowFeatureStore: features extracted once per frame, kept while the window passes over it.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include <ifs/core/error.hpp>
#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>

namespace ifs {

/// The built-in FeatureStore: keeps what its Extractor produced for each frame until the
/// pipeline releases it, so memory is bounded by the window, never by the sequence length.
/// Extractor: `F extract(const Frame&) const`, F FrameFeatures or derived from it (the store's
/// features type; registration/dense.hpp's WithDenseCloud gives DenseFeatures).
template <class Extractor>
class WindowFeatureStore {
 public:
  using Features = std::decay_t<decltype(std::declval<const Extractor&>().extract(std::declval<const Frame&>()))>;
  static_assert(std::is_base_of_v<FrameFeatures, Features>, "the extractor must return FrameFeatures or a type derived from it");

  Extractor extractor;

  WindowFeatureStore() = default;
  explicit WindowFeatureStore(Extractor e) : extractor(std::move(e)) {}

  std::shared_ptr<const Features> add(const Frame& f) {
    if (auto it = kept_.find(f.index); it != kept_.end()) return it->second;
    return add(f, extract(f));
  }

  /// The features add(f) would keep, made without touching the store: several threads may
  /// extract at once where the extractor's extract() allows it (the built-in ones do).
  std::shared_ptr<const Features> extract(const Frame& f) const {
    auto feats = std::make_shared<Features>(extractor.extract(f));
    feats->frame_index = f.index;
    feats->timestamp_s = f.timestamp_s;
    return feats;
  }

  /// Keeps `features` (from extract(f)) for frame `f`, unless the store has the frame already;
  /// returns what it keeps. Throws InvalidArgument for null or another frame's features.
  std::shared_ptr<const Features> add(const Frame& f, std::shared_ptr<const Features> features) {
    if (!features || features->frame_index != f.index)
      throw InvalidArgument("WindowFeatureStore::add: the features are not frame " + std::to_string(f.index) + "'s");
    return kept_.emplace(f.index, std::move(features)).first->second;
  }

  void release(std::size_t frame_index) { kept_.erase(frame_index); }
  std::size_t size() const noexcept { return kept_.size(); }

  /// Bytes held by the kept features (keypoints, points, descriptors: feature_bytes).
  std::size_t bytes() const {
    std::size_t b = 0;
    for (const auto& [i, f] : kept_) b += feature_bytes(*f);
    return b;
  }

 private:
  std::map<std::size_t, std::shared_ptr<const Features>> kept_;
};

}  // namespace ifs
