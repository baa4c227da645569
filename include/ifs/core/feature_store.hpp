// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Features are extracted once per frame and kept while the window passes over the frame.
#pragma once

#include <cstddef>
#include <map>
#include <memory>

#include <ifs/core/error.hpp>
#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>

namespace ifs {

/// FeatureStore contract (a pipeline's Store provides):
///   std::shared_ptr<const FrameFeatures> add(const Frame& f);   // required: extract once, keep
///   void release(std::size_t frame_index);                      // required: the window has passed
///   std::size_t size() const;                                   // required: frames kept
///
/// WindowFeatureStore keeps what its Extractor produced for each frame until the pipeline
/// releases it, so memory is bounded by the window, never by the sequence length.
/// Extractor contract: `FrameFeatures extract(const Frame&) const;`
template <class Extractor>
class WindowFeatureStore {
 public:
  Extractor extractor;

  WindowFeatureStore() = default;
  explicit WindowFeatureStore(Extractor e) : extractor(std::move(e)) {}

  std::shared_ptr<const FrameFeatures> add(const Frame& f) {
    if (auto it = kept_.find(f.index); it != kept_.end()) return it->second;
    auto feats = std::make_shared<FrameFeatures>(extractor.extract(f));
    feats->frame_index = f.index;
    feats->timestamp_s = f.timestamp_s;
    kept_.emplace(f.index, feats);
    return feats;
  }

  void release(std::size_t frame_index) { kept_.erase(frame_index); }
  std::size_t size() const noexcept { return kept_.size(); }

  /// Bytes held by the kept features (keypoints, points, descriptors).
  std::size_t bytes() const {
    std::size_t b = 0;
    for (const auto& [i, f] : kept_)
      b += f->keypoints.size() * sizeof(Eigen::Vector2f) + f->points.size() * sizeof(Eigen::Vector3d) +
           f->descriptors.bytes.size() + f->descriptors.floats.size() * sizeof(float);
    return b;
  }

 private:
  std::map<std::size_t, std::shared_ptr<const FrameFeatures>> kept_;
};

}  // namespace ifs
