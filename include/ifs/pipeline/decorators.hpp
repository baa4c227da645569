// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Frame-source decorators: RangeSource (a range and stride of frames), DepthRangeSource.
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include <ifs/core/error.hpp>
#include <ifs/pipeline/frame_source.hpp>

namespace ifs {

/// Keeps positions first..last (0-based, inclusive) of every k-th frame: the positions
/// first, first + k, ... <= last. Positions count the frames the inner source yields.
struct RangeOptions {
  std::size_t first = 0;
  std::size_t last = std::numeric_limits<std::size_t>::max();
  std::size_t stride = 1;
};

class RangeSource : public SourceDecorator {
 public:
  RangeSource(std::unique_ptr<FrameSource> inner, RangeOptions o) : SourceDecorator(std::move(inner)), o_(o) {
    if (o_.stride == 0) throw InvalidArgument("stride must be at least 1");
    if (o_.last < o_.first) throw InvalidArgument("--last must not be smaller than --first");
  }

  /// The inner source's frames outside the range are skipped without being decoded (where it
  /// defers its decoding: next_deferred).
  std::optional<Frame> next() override {
    std::optional<DeferredFrame> d = next_deferred();
    if (!d) return std::nullopt;
    return (*d)();
  }
  std::optional<DeferredFrame> next_deferred() override {
    while (pos_ <= o_.last) {
      std::optional<DeferredFrame> d = inner().next_deferred();
      if (!d) return std::nullopt;
      const std::size_t p = pos_++;
      if (p >= o_.first && (p - o_.first) % o_.stride == 0) return d;
    }
    return std::nullopt;
  }

  std::optional<std::size_t> size() const override {
    const auto n = inner().size();
    if (!n) return std::nullopt;
    if (*n == 0 || o_.first >= *n) return std::size_t{0};
    const std::size_t last = std::min(o_.last, *n - 1);
    return (last - o_.first) / o_.stride + 1;
  }

 private:
  RangeOptions o_;
  std::size_t pos_ = 0;
};

/// Invalidates depth outside [min_depth_m, max_depth_m] (sets it to 0). Copies the depth.
class DepthRangeSource : public FrameTransform {
 public:
  DepthRangeSource(std::unique_ptr<FrameSource> inner, double min_depth_m, double max_depth_m)
      : FrameTransform(std::move(inner)), min_m_(min_depth_m), max_m_(max_depth_m) {
    if (!(min_m_ >= 0.0) || !(max_m_ > min_m_))
      throw InvalidArgument("depth range needs 0 <= --min-depth < --max-depth");
  }

 protected:
  Frame apply(Frame f) const override {
    if (f.depth.empty()) return f;
    const int w = f.depth.width(), h = f.depth.height();
    FramePixels px;
    px.color = Image<std::uint8_t>::copy_of(f.color);
    if (f.depth.is_raw()) {
      px.depth_raw = Image<std::uint16_t>(w, h);
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          const float d = f.depth.at_m(u, v);
          px.depth_raw(u, v) = (d >= min_m_ && d <= max_m_) ? f.depth.raw(u, v) : 0;
        }
    } else {
      px.depth_m = Image<float>(w, h);
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          const float d = f.depth.at_m(u, v);
          px.depth_m(u, v) = (d >= min_m_ && d <= max_m_) ? d : 0.0f;
        }
    }
    Frame out = make_owning_frame(std::move(px), f.color_order, f.depth.metres_per_unit, f.intrinsics, f.index,
                                  f.timestamp_s);
    out.color_intrinsics = f.color_intrinsics;
    return out;
  }

 private:
  double min_m_, max_m_;
};

}  // namespace ifs
