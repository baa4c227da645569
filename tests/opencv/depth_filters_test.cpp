// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/pipeline/decorators.hpp>
#include <ifs/core/error.hpp>
#include <ifs/opencv/depth_filters.hpp>
#include <ifs/opencv/folder_sources.hpp>

#include "test_data.hpp"

namespace ifs {
namespace {

std::unique_ptr<FrameSource> seven_scenes_first(std::size_t n) {
  return std::make_unique<RangeSource>(open_7scenes(test::data("7scenes-seq").string()), RangeOptions{0, n - 1, 1});
}

DepthFilterSettings median5() {
  DepthFilterSettings s;
  s.kind = DepthFilterKind::kMedian;
  s.median_kernel = 5;
  return s;
}

DepthFilterSettings bilateral5() {
  DepthFilterSettings s;
  s.kind = DepthFilterKind::kBilateral;
  return s;
}

// RMS of z - mean(4-neighbours) over pixels valid in both images whose 3x3 neighbourhood is
// valid and spans under 20 mm (flat surfaces: the residual is the sensor's noise).
double flat_noise_mm(const DepthView& a, const DepthView& b, const DepthView& measured) {
  double sse = 0.0;
  std::size_t n = 0;
  for (int v = 1; v + 1 < a.height(); ++v)
    for (int u = 1; u + 1 < a.width(); ++u) {
      bool ok = true;
      float lo = std::numeric_limits<float>::max(), hi = 0.0f;
      for (int dv = -1; dv <= 1 && ok; ++dv)
        for (int du = -1; du <= 1 && ok; ++du) {
          const float za = a.at_m(u + du, v + dv), zb = b.at_m(u + du, v + dv);
          ok = za > 0.0f && zb > 0.0f;
          lo = std::min(lo, za);
          hi = std::max(hi, za);
        }
      if (!ok || hi - lo > 0.02f) continue;
      const double r = measured.at_m(u, v) - 0.25 * (measured.at_m(u - 1, v) + measured.at_m(u + 1, v) +
                                                      measured.at_m(u, v - 1) + measured.at_m(u, v + 1));
      sse += r * r;
      ++n;
    }
  return n ? 1000.0 * std::sqrt(sse / double(n)) : 0.0;
}

void expect_holes_kept(const Frame& in, const Frame& out) {
  ASSERT_TRUE(out.depth.is_raw());
  ASSERT_EQ(out.depth.width(), in.depth.width());
  ASSERT_EQ(out.depth.height(), in.depth.height());
  EXPECT_EQ(out.depth.metres_per_unit, in.depth.metres_per_unit);
  std::size_t zeros_in = 0, zeros_out = 0, mismatched = 0;
  for (int v = 0; v < in.depth.height(); ++v)
    for (int u = 0; u < in.depth.width(); ++u) {
      const bool hole_in = in.depth.raw(u, v) == 0, hole_out = out.depth.raw(u, v) == 0;
      zeros_in += hole_in;
      zeros_out += hole_out;
      mismatched += hole_in != hole_out;
    }
  EXPECT_GT(zeros_in, 0u);  // 7-Scenes depth has holes: the test means something
  EXPECT_EQ(zeros_in, zeros_out);
  EXPECT_EQ(mismatched, 0u);
}

void expect_color_untouched(const Frame& in, const Frame& out) {
  ASSERT_EQ(out.color.width, in.color.width);
  ASSERT_EQ(out.color.height, in.color.height);
  ASSERT_EQ(out.color.channels, in.color.channels);
  bool same = true;
  for (int v = 0; v < in.color.height && same; ++v)
    same = std::memcmp(in.color.row(v), out.color.row(v), std::size_t(in.color.width) * in.color.channels) == 0;
  EXPECT_TRUE(same);
  EXPECT_EQ(out.color_order, in.color_order);
  EXPECT_EQ(out.index, in.index);
  EXPECT_EQ(out.timestamp_s, in.timestamp_s);
  EXPECT_EQ(out.intrinsics.fx, in.intrinsics.fx);
  EXPECT_EQ(out.color_intrinsics.fx, in.color_intrinsics.fx);
  EXPECT_EQ(out.color_intrinsics.cx, in.color_intrinsics.cx);
  EXPECT_FALSE(out.color_registered());
}

TEST(DepthFilters, ParseAndNames) {
  EXPECT_EQ(parse_depth_filter("none"), DepthFilterKind::kNone);
  EXPECT_EQ(parse_depth_filter("Median"), DepthFilterKind::kMedian);
  EXPECT_EQ(parse_depth_filter("BILATERAL"), DepthFilterKind::kBilateral);
  EXPECT_THROW(parse_depth_filter("gauss"), InvalidArgument);
  for (auto k : {DepthFilterKind::kNone, DepthFilterKind::kMedian, DepthFilterKind::kBilateral})
    EXPECT_EQ(parse_depth_filter(depth_filter_name(k)), k);
}

TEST(DepthFilters, BadSettingsThrow) {
  auto s = median5();
  s.median_kernel = 4;
  EXPECT_THROW(check_depth_filter_settings(s), InvalidArgument);
  s.median_kernel = 1;
  EXPECT_THROW(check_depth_filter_settings(s), InvalidArgument);
  auto b = bilateral5();
  b.sigma_depth_m = 0.0;
  EXPECT_THROW(check_depth_filter_settings(b), InvalidArgument);
  b = bilateral5();
  b.sigma_space_px = -1.0;
  EXPECT_THROW(check_depth_filter_settings(b), InvalidArgument);
  b = bilateral5();
  b.bilateral_diameter = 17;
  EXPECT_THROW((DepthFilterSource(seven_scenes_first(1), b)), InvalidArgument);
}

// Holes next to valid pixels neither spread nor pull the valid depth: on a constant surface
// with holes, every valid pixel keeps its value exactly.
TEST(DepthFilters, HolesNeverContribute) {
  for (const auto& s : {median5(), bilateral5()}) {
    FramePixels px;
    px.color = Image<std::uint8_t>(16, 12, 3, 7);
    px.depth_raw = Image<std::uint16_t>(16, 12, 1, 1500);
    for (int v = 0; v < 12; ++v)
      for (int u = 0; u < 16; ++u)
        if ((u * 7 + v * 3) % 5 == 0) px.depth_raw(u, v) = 0;
    px.depth_raw(15, 11) = 1500;  // an isolated pixel among holes too
    px.depth_raw(14, 11) = px.depth_raw(15, 10) = px.depth_raw(14, 10) = 0;
    const Frame in = make_owning_frame(std::move(px), ColorOrder::kBGR, 0.001, PinholeIntrinsics{}, 0, 0.0);
    const Frame out = filter_depth(in, s);
    for (int v = 0; v < 12; ++v)
      for (int u = 0; u < 16; ++u) EXPECT_EQ(out.depth.raw(u, v), in.depth.raw(u, v)) << u << "," << v;
  }
}

TEST(DepthFilters, FloatMetresKeepNaNAndZeroHoles) {
  FramePixels px;
  px.color = Image<std::uint8_t>(8, 8, 3, 0);
  px.depth_m = Image<float>(8, 8, 1, 2.0f);
  px.depth_m(3, 3) = std::numeric_limits<float>::quiet_NaN();
  px.depth_m(4, 4) = 0.0f;
  px.depth_m(5, 5) = 2.01f;
  const Frame in = make_owning_frame(std::move(px), ColorOrder::kBGR, 1.0, PinholeIntrinsics{}, 0, 0.0);
  for (const auto& s : {median5(), bilateral5()}) {
    const Frame out = filter_depth(in, s);
    ASSERT_FALSE(out.depth.is_raw());
    EXPECT_EQ(out.depth.at_m(3, 3), 0.0f);
    EXPECT_EQ(out.depth.at_m(4, 4), 0.0f);
    EXPECT_GE(out.depth.at_m(5, 5), 2.0f);
    EXPECT_LE(out.depth.at_m(5, 5), 2.01f);
    EXPECT_NEAR(out.depth.at_m(0, 0), 2.0f, 1e-3f);
  }
}

TEST(DepthFilters, NoneReturnsTheFrame) {
  auto src = seven_scenes_first(1);
  const Frame in = *src->next();
  const Frame out = filter_depth(in, DepthFilterSettings{});
  EXPECT_EQ(out.depth.raw.data, in.depth.raw.data);
}

// Real 7-Scenes depth through the decorator: holes kept, no depth invented, color untouched,
// less noise on flat surfaces; and the time per 640x480 frame.
TEST(DepthFilters, RealSevenScenes) {
  for (const auto& s : {median5(), bilateral5()}) {
    SCOPED_TRACE(depth_filter_name(s.kind));
    DepthFilterSource filtered(seven_scenes_first(2), s);
    auto plain = seven_scenes_first(2);
    for (int i = 0; i < 2; ++i) {
      const auto in = plain->next();
      const auto out = filtered.next();
      ASSERT_TRUE(in && out);
      expect_holes_kept(*in, *out);
      expect_color_untouched(*in, *out);
      const double before = flat_noise_mm(in->depth, out->depth, in->depth);
      const double after = flat_noise_mm(in->depth, out->depth, out->depth);
      std::printf("[ depth filter ] %s frame %zu: flat-surface noise %.2f mm -> %.2f mm\n",
                  depth_filter_name(s.kind), in->index, before, after);
      EXPECT_GT(before, 0.3);
      // Measured on frames 0, 1: median 5x5 3.2 -> 2.6 mm (Kinect depth is quantised, and a median
      // keeps measured values), bilateral 3.2 -> 0.5 mm.
      EXPECT_LT(after, (s.kind == DepthFilterKind::kMedian ? 0.9 : 0.5) * before);
    }
    EXPECT_FALSE(filtered.next());

    // The median equals a brute-force masked (lower) median over the valid window pixels, also
    // where the window has holes or leaves the image (a sample of pixels).
    if (s.kind == DepthFilterKind::kMedian) {
      auto again = seven_scenes_first(1);
      const Frame in = *again->next();
      const Frame out = filter_depth(in, s);
      const int r = s.median_kernel / 2, w = in.depth.width(), h = in.depth.height();
      std::size_t checked = 0, wrong = 0;
      for (int v = 0; v < h; v += 3)
        for (int u = 0; u < w; u += 3) {
          if (in.depth.raw(u, v) == 0) continue;
          std::vector<std::uint16_t> nb;
          for (int y = std::max(0, v - r); y <= std::min(h - 1, v + r); ++y)
            for (int x = std::max(0, u - r); x <= std::min(w - 1, u + r); ++x)
              if (in.depth.raw(x, y) != 0) nb.push_back(in.depth.raw(x, y));
          std::sort(nb.begin(), nb.end());
          wrong += out.depth.raw(u, v) != nb[(nb.size() - 1) / 2];
          ++checked;
        }
      EXPECT_GT(checked, 20000u);
      EXPECT_EQ(wrong, 0u);
    }

    auto one = seven_scenes_first(1);
    const Frame f = *one->next();
    filter_depth(f, s);  // warm-up (thread pool)
    constexpr int kRuns = 10;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < kRuns; ++r) filter_depth(f, s);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / kRuns;
    std::printf("[ depth filter ] %s on 640x480: %.2f ms per frame\n", depth_filter_name(s.kind), ms);
    EXPECT_LT(ms, 100.0);  // goal < 15 ms; loose here so that a loaded machine passes
  }
}

}  // namespace
}  // namespace ifs
