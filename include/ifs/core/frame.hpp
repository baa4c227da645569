// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Frame, one RGB-D frame as views (DepthView, color order), owning or wrapping the caller's memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>

#include <ifs/core/camera.hpp>
#include <ifs/core/image.hpp>

namespace ifs {

/// Channel order of an 8-bit, 3-channel color image.
enum class ColorOrder { kRGB, kBGR };

/// A depth image, either raw integers with a scale (Kinect millimetres: 0.001 m per unit,
/// TUM: 1/5000) or float metres. A value of 0 (or NaN for float) is invalid.
struct DepthView {
  ImageView<const std::uint16_t> raw;  ///< set when the depth is raw integers
  ImageView<const float> metres;       ///< set when the depth is float metres
  double metres_per_unit = 0.001;      ///< scale of `raw`

  bool empty() const noexcept { return raw.empty() && metres.empty(); }
  bool is_raw() const noexcept { return !raw.empty(); }
  int width() const noexcept { return is_raw() ? raw.width : metres.width; }
  int height() const noexcept { return is_raw() ? raw.height : metres.height; }

  /// Depth at pixel (u, v) in metres; 0 when invalid. Precondition: (u, v) inside the image.
  float at_m(int u, int v) const noexcept {
    if (is_raw()) return float(raw(u, v) * metres_per_unit);
    const float d = metres(u, v);
    return d > 0.0f ? d : 0.0f;  // NaN compares false
  }
};

/// One RGB-D frame. The image views either point into `storage` (an owning frame) or into
/// memory the caller keeps alive (a non-owning frame that wraps, say, a cv::Mat).
/// Copying a Frame is cheap: views and a shared_ptr.
struct Frame {
  std::size_t index = 0;    ///< position in the recording (7-Scenes: the file number)
  double timestamp_s = 0.0; ///< capture time [s]
  ImageView<const std::uint8_t> color;  ///< 8-bit, 3 channels
  ColorOrder color_order = ColorOrder::kRGB;
  DepthView depth;
  PinholeIntrinsics intrinsics;  ///< of the depth image
  /// Of the color image when it is not registered to the depth image (7-Scenes' raw Kinect
  /// frames); invalid (the default) when color is registered to depth. Pixels map between the
  /// two through the rays (the baseline between the cameras is ignored): color_to_depth_pixel.
  PinholeIntrinsics color_intrinsics;
  std::shared_ptr<const void> storage;  ///< keeps the pixels alive; null for a non-owning frame

  bool owning() const noexcept { return storage != nullptr; }

  /// Bytes of the pixels its views show: colour and depth (raw or metres).
  std::size_t pixel_bytes() const noexcept {
    return std::size_t(color.width) * std::size_t(color.height) * std::size_t(color.channels) * sizeof(std::uint8_t) +
           std::size_t(depth.raw.width) * std::size_t(depth.raw.height) * sizeof(std::uint16_t) +
           std::size_t(depth.metres.width) * std::size_t(depth.metres.height) * sizeof(float);
  }

  bool color_registered() const noexcept { return !color_intrinsics.valid(); }

  /// The depth-image pixel seen along the ray of color pixel (u, v).
  Eigen::Vector2d color_to_depth_pixel(double u, double v) const noexcept {
    if (color_registered()) return {u, v};
    const auto& c = color_intrinsics;
    return {intrinsics.cx + intrinsics.fx * (u - c.cx) / c.fx, intrinsics.cy + intrinsics.fy * (v - c.cy) / c.fy};
  }
  /// The color-image pixel seen along the ray of depth pixel (u, v).
  Eigen::Vector2d depth_to_color_pixel(double u, double v) const noexcept {
    if (color_registered()) return {u, v};
    const auto& c = color_intrinsics;
    return {c.cx + c.fx * (u - intrinsics.cx) / intrinsics.fx, c.cy + c.fy * (v - intrinsics.cy) / intrinsics.fy};
  }
};

/// The owned pixels of a frame, kept alive through Frame::storage.
struct FramePixels {
  Image<std::uint8_t> color;
  Image<std::uint16_t> depth_raw;
  Image<float> depth_m;
};

/// A frame that owns its pixels: the views point into `pixels`.
/// Precondition: pixels.color has 3 channels; exactly one of depth_raw / depth_m is non-empty.
inline Frame make_owning_frame(FramePixels pixels, ColorOrder order, double metres_per_unit,
                               const PinholeIntrinsics& k, std::size_t index, double timestamp_s) {
  auto p = std::make_shared<FramePixels>(std::move(pixels));
  Frame f;
  f.index = index;
  f.timestamp_s = timestamp_s;
  f.color = p->color.view();
  f.color_order = order;
  if (!p->depth_raw.empty()) {
    f.depth.raw = p->depth_raw.view();
    f.depth.metres_per_unit = metres_per_unit;
  } else {
    f.depth.metres = p->depth_m.view();
  }
  f.intrinsics = k;
  f.storage = std::move(p);
  return f;
}

/// A deep copy that owns its pixels (for a non-owning frame that must outlive its buffers).
inline Frame to_owning(const Frame& f) {
  FramePixels px;
  if (!f.color.empty()) px.color = Image<std::uint8_t>::copy_of(f.color);
  if (f.depth.is_raw())
    px.depth_raw = Image<std::uint16_t>::copy_of(f.depth.raw);
  else if (!f.depth.metres.empty())
    px.depth_m = Image<float>::copy_of(f.depth.metres);
  Frame out = make_owning_frame(std::move(px), f.color_order, f.depth.metres_per_unit, f.intrinsics,
                                f.index, f.timestamp_s);
  out.color_intrinsics = f.color_intrinsics;
  return out;
}

}  // namespace ifs
