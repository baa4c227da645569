// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Hole-aware depth filters (median, bilateral) and a source decorator that applies them.
// Needs ifs::opencv; this header itself includes no OpenCV header.
//
// Holes stay holes: an invalid depth pixel (0, or NaN for float depth) stays invalid, and
// invalid neighbours never contribute to a valid pixel's value, so no depth is invented and
// none is pulled towards 0 at the border of a hole.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <ifs/core/frame.hpp>
#include <ifs/pipeline/frame_source.hpp>

namespace ifs {

enum class DepthFilterKind { kNone, kMedian, kBilateral };

/// "none", "median", "bilateral".
const char* depth_filter_name(DepthFilterKind kind) noexcept;

/// The kind named `name` (case-insensitive, as depth_filter_name spells it).
/// Throws InvalidArgument naming the accepted values for any other name.
DepthFilterKind parse_depth_filter(std::string_view name);

struct DepthFilterSettings {
  DepthFilterKind kind = DepthFilterKind::kNone;
  /// Median: side of the square window (odd, 3..15). The output of a valid pixel is the
  /// median of the valid pixels in its window (the lower median for an even count, so the
  /// value is always one of the measured depths).
  int median_kernel = 5;
  /// Bilateral: side of the square window (odd, 3..15), range sigma [m] (> 0) and spatial
  /// sigma [px] (> 0). Weights exp(-r^2 / 2 sigma_space^2) * exp(-dz^2 / 2 sigma_depth^2) over
  /// the valid pixels of the window; neighbours more than 4 sigma_depth away in depth get
  /// weight 0 (so the filter does not blur across depth edges).
  int bilateral_diameter = 5;
  double sigma_depth_m = 0.03;
  double sigma_space_px = 2.0;
};

/// Throws InvalidArgument for settings outside the ranges documented above.
void check_depth_filter_settings(const DepthFilterSettings& s);

/// The settings a filter spec names (the form of `--depth-filter`):
///   "none";
///   "median" or "median:K" (K the kernel: odd, 3..15);
///   "bilateral" or "bilateral:D[,SIGMA_DEPTH_M[,SIGMA_SPACE_PX]]" (D the diameter: odd,
///   3..15; the sigmas > 0, in metres and pixels).
/// The kind's name is case-insensitive; parameters left out keep DepthFilterSettings'
/// defaults, so "median" is "median:5" and "bilateral" "bilateral:5,0.03,2". Throws
/// InvalidArgument naming the spec, what is wrong and the accepted form and ranges.
DepthFilterSettings parse_depth_filter_spec(std::string_view spec);

/// The spec of `s` with every parameter written out ("none", "median:5",
/// "bilateral:5,0.03,2"); parse_depth_filter_spec reads it back to the same settings.
std::string depth_filter_spec(const DepthFilterSettings& s);

/// The frame with its depth filtered as `s` says. The result owns its depth (raw uint16 at
/// the same scale when the input is raw, float metres when it is float metres); index,
/// timestamp, intrinsics, color_intrinsics and color order are kept, and the color pixels
/// are untouched (shared with an owning input, copied from a non-owning one). kNone, or a
/// frame without depth, returns the frame as it is. Throws InvalidArgument for bad settings.
Frame filter_depth(const Frame& frame, const DepthFilterSettings& s);

/// Applies filter_depth to every frame of the inner source.
class DepthFilterSource : public FrameTransform {
 public:
  /// Throws InvalidArgument for bad settings.
  DepthFilterSource(std::unique_ptr<FrameSource> inner, DepthFilterSettings s);

  const DepthFilterSettings& settings() const noexcept { return s_; }

 protected:
  Frame apply(Frame f) const override;

 private:
  DepthFilterSettings s_;
};

}  // namespace ifs
