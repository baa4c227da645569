// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The one rule that picks a model's TSDF settings from the frames it fuses: `ifs run`'s mesh
// (run_odometry) and `ifs mesh` both call mesh_tsdf_settings, so a mesh made afterwards from a
// trajectory is made exactly as the run's own.
#pragma once

#include <algorithm>
#include <type_traits>
#include <cstddef>
#include <utility>
#include <vector>

#include <ifs/core/error.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/core/image.hpp>
#include <ifs/mapping/tsdf.hpp>

namespace ifs {

/// The pixels a model keeps of a keyframe until it is fused at its final pose: every `step`-th
/// pixel of the depth and the colour in u and v, with intrinsics to match (pixel (u, v) of the
/// result is pixel (step u, step v) of `frame`; depth values are never mixed across an edge).
/// The result owns its pixels; step 1 gives `frame` itself. Throws InvalidArgument for step < 1.
inline Frame model_frame(const Frame& frame, int step) {
  if (step < 1) throw InvalidArgument("model_frame: the pixel step must be at least 1");
  if (step == 1) return frame;
  const auto scaled = [step](PinholeIntrinsics k, int w, int h) {
    if (!k.valid()) return k;
    k.fx /= step, k.fy /= step, k.cx /= step, k.cy /= step;
    k.width = w, k.height = h;
    return k;
  };
  const auto every = [step](auto view) {
    using T = std::remove_const_t<std::remove_reference_t<decltype(*view.data)>>;
    Image<T> out((view.width + step - 1) / step, (view.height + step - 1) / step, view.channels);
    for (int v = 0; v < out.height(); ++v)
      for (int u = 0; u < out.width(); ++u)
        for (int c = 0; c < view.channels; ++c) out(u, v, c) = view(u * step, v * step, c);
    return out;
  };
  FramePixels px;
  if (!frame.color.empty()) px.color = every(frame.color);
  if (frame.depth.is_raw())
    px.depth_raw = every(frame.depth.raw);
  else if (!frame.depth.metres.empty())
    px.depth_m = every(frame.depth.metres);
  const int w = frame.depth.empty() ? 0 : (frame.depth.width() + step - 1) / step;
  const int h = frame.depth.empty() ? 0 : (frame.depth.height() + step - 1) / step;
  Frame out = make_owning_frame(std::move(px), frame.color_order, frame.depth.metres_per_unit,
                                scaled(frame.intrinsics, w, h), frame.index, frame.timestamp_s);
  out.color_intrinsics = scaled(frame.color_intrinsics, (frame.color.width + step - 1) / step,
                                (frame.color.height + step - 1) / step);
  return out;
}

/// Appends the valid depths [m] of every 8th pixel (in u and v) of `frame` to `samples`.
inline void add_depth_samples(const Frame& frame, std::vector<float>& samples) {
  if (frame.depth.empty()) return;
  for (int v = 0; v < frame.depth.height(); v += 8)
    for (int u = 0; u < frame.depth.width(); u += 8)
      if (const float d = frame.depth.at_m(u, v); d > 0.0f) samples.push_back(d);
}

/// The 2nd and 98th percentiles of `samples` [m] (order statistics at n * 2 / 100 and
/// n * 98 / 100); (0.3, 4.0) when there are fewer than 50 samples.
inline std::pair<double, double> depth_range_of(std::vector<float> samples) {
  if (samples.size() < 50) return {0.3, 4.0};
  const std::size_t n = samples.size(), lo = n * 2 / 100, hi = n * 98 / 100;
  std::nth_element(samples.begin(), samples.begin() + std::ptrdiff_t(hi), samples.end());
  const float z_hi = samples[hi];
  std::nth_element(samples.begin(), samples.begin() + std::ptrdiff_t(lo), samples.begin() + std::ptrdiff_t(hi));
  return {samples[lo], z_hi};
}

/// A model's TSDF settings from the depth samples of the frames it fuses (add_depth_samples):
/// TsdfSettings::for_depth_range over their 2nd-98th percentile depths (depth_range_of; at least
/// 0.1 m, and the far end at least 0.1 m beyond the near one), then
///   voxel_m      = `voxel_m` when > 0, else max(the rule's voxel, min_voxel_m);
///   truncation_m = `truncation_m` when > 0, else max(the rule's truncation, 4 voxel_m).
/// PipelineConfig's mesh_voxel_m, mesh_truncation_m and mesh_min_voxel_m are these three.
/// Throws InvalidArgument (TsdfSettings::validate) when the result is invalid, e.g. a given
/// truncation below the voxel.
inline TsdfSettings mesh_tsdf_settings(const std::vector<float>& depth_samples, double voxel_m = 0.0,
                                       double truncation_m = 0.0, double min_voxel_m = 0.02) {
  const auto [lo, hi] = depth_range_of(depth_samples);
  TsdfSettings ts = TsdfSettings::for_depth_range(std::max(0.1, lo), std::max(lo + 0.1, hi));
  ts.voxel_m = voxel_m > 0.0 ? voxel_m : std::max(ts.voxel_m, min_voxel_m);
  ts.truncation_m = truncation_m > 0.0 ? truncation_m : std::max(ts.truncation_m, 4.0 * ts.voxel_m);
  ts.validate();
  return ts;
}

}  // namespace ifs
