// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Frames damaged in known ways, for the odometry tests: every depth pixel invalid, or the frame
// mirrored left-right (a world no rigid motion reaches). Owning copies; the input is untouched.
#pragma once

#include <utility>

#include <ifs/core/frame.hpp>

namespace ifs::test {

/// An owning frame of `px` with everything else of `f` (order, scale, intrinsics, index, time).
inline Frame like(const Frame& f, FramePixels px) {
  Frame out = make_owning_frame(std::move(px), f.color_order, f.depth.metres_per_unit, f.intrinsics, f.index,
                                f.timestamp_s);
  out.color_intrinsics = f.color_intrinsics;
  return out;
}

/// `f` with every depth pixel invalid (the colour kept).
inline Frame without_depth(const Frame& f) {
  FramePixels px;
  px.color = Image<std::uint8_t>::copy_of(f.color);
  px.depth_raw = Image<std::uint16_t>(f.depth.width(), f.depth.height(), 1, 0);
  return like(f, std::move(px));
}

/// `f` (raw depth) mirrored left-right, colour and depth.
inline Frame mirrored(const Frame& f) {
  FramePixels px;
  px.color = Image<std::uint8_t>::copy_of(f.color);
  px.depth_raw = Image<std::uint16_t>::copy_of(f.depth.raw);
  auto flip = [](auto& im) {
    for (int v = 0; v < im.height(); ++v)
      for (int u = 0; u < im.width() / 2; ++u)
        for (int k = 0; k < im.channels(); ++k) std::swap(im(u, v, k), im(im.width() - 1 - u, v, k));
  };
  flip(px.color);
  flip(px.depth_raw);
  return like(f, std::move(px));
}

}  // namespace ifs::test
