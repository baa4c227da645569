// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Synthetic, deterministic motion blur that imitates a rescue dog's gait: the sensor rolls
// from side to side with the stride, so the image is sharp at the roll's inflection points
// (where the roll velocity is zero) and most blurred midway.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <ifs/core/error.hpp>
#include <ifs/pipeline/frame_source.hpp>

namespace ifs {

struct GaitBlurSettings {
  enum class Kind {
    kRoll,    ///< rotation about the image centre, as the sensor's roll makes it
    kLinear,  ///< a straight kernel along direction_deg
  };
  Kind kind = Kind::kLinear;
  /// Roll oscillations per second: a trotting dog rolls the harness about once per stride.
  double frequency_hz = 1.5;
  /// Blur length midway between inflection points [px]; 40 px is about 3.6 deg of roll during a
  /// 33 ms exposure at the Kinect's 57 deg over 640 px (a roll rate near 110 deg/s). For kRoll,
  /// the length at the image corners (less towards the centre).
  double max_blur_px = 40.0;
  double direction_deg = 0.0; ///< kLinear: blur direction in the image (0: horizontal)
  double phase_rad = 0.0;     ///< gait phase at t = 0
  double sharp_below_px = 1.0;///< blur shorter than this is not applied (a sharp frame)

  /// Roll angle ~ sin(2 pi f t + phase); its rate, and so the blur length, ~ |cos(...)|.
  double blur_px(double t_s) const {
    constexpr double kTwoPi = 6.283185307179586;
    return max_blur_px * std::abs(std::cos(kTwoPi * frequency_hz * t_s + phase_rad));
  }
};

/// Blurs an interleaved 8-bit image along a direction with a box kernel of `length_px`
/// (fractional lengths weight the two end taps). Pixels beyond the border are clamped.
inline Image<std::uint8_t> directional_blur(ImageView<const std::uint8_t> in, double length_px, double direction_deg) {
  Image<std::uint8_t> out(in.width, in.height, in.channels);
  if (direction_deg == 0.0 && length_px >= 1.0) {
    // Horizontal: a running sum along each row, the same kernel as the general path below.
    const int taps = int(std::ceil(length_px));
    const double frac = length_px - std::floor(length_px);
    const float end_w = (taps > 1 && frac > 1e-9) ? float(0.5 * (1.0 + frac)) : 1.0f;
    const float wsum = taps > 1 ? float(taps - 2) + 2.0f * end_w : 1.0f;
    const int c = in.channels, w = in.width;
    std::vector<float> sums(std::size_t(w) + 1);
    for (int v = 0; v < in.height; ++v) {
      const std::uint8_t* row = in.row(v);
      for (int ch = 0; ch < c; ++ch) {
        // sums[i] = sum of row[0..i-1] (clamped reads are added per pixel below)
        sums[0] = 0.0f;
        for (int u = 0; u < w; ++u) sums[std::size_t(u) + 1] = sums[std::size_t(u)] + row[u * c + ch];
        auto px = [&](int u) { return float(row[std::clamp(u, 0, w - 1) * c + ch]); };
        auto range = [&](int a, int b) {  // sum of clamped pixels a..b inclusive
          float s = 0.0f;
          if (a < 0) s += float(std::min(b, -1) - a + 1) * px(0), a = 0;
          if (b > w - 1) s += float(b - std::max(a, w) + 1) * px(w - 1), b = w - 1;
          if (a <= b) s += sums[std::size_t(b) + 1] - sums[std::size_t(a)];
          return s;
        };
        for (int u = 0; u < w; ++u) {
          // Taps k = 0..taps-1 sit at offsets k - taps / 2 (integer division).
          const int first = -(taps / 2), last = first + taps - 1;
          float acc;
          if (taps == 1) {
            acc = px(u + first);
          } else {
            acc = range(u + first + 1, u + last - 1) + end_w * (px(u + first) + px(u + last));
          }
          out(u, v, ch) = std::uint8_t(std::lround(std::clamp(acc / wsum, 0.0f, 255.0f)));
        }
      }
    }
    return out;
  }
  const int taps = std::max(1, int(std::ceil(length_px)));
  const double dir = direction_deg * 3.14159265358979323846 / 180.0;
  const double dx = std::cos(dir), dy = std::sin(dir);
  const auto ntaps = static_cast<std::size_t>(taps);
  std::vector<int> ox(ntaps), oy(ntaps);
  std::vector<float> wt(ntaps, 1.0f);
  for (int k = 0; k < taps; ++k) {
    const double s = double(k - taps / 2);  // consecutive taps, centred on the pixel
    ox[std::size_t(k)] = int(std::lround(s * dx));
    oy[std::size_t(k)] = int(std::lround(s * dy));
  }
  const double frac = length_px - std::floor(length_px);
  if (taps > 1 && frac > 1e-9) wt.front() = wt.back() = float(0.5 * (1.0 + frac));  // the ends share 1 + frac
  float wsum = 0.0f;
  for (float w : wt) wsum += w;
  const int c = in.channels;
  std::vector<float> acc(static_cast<std::size_t>(c));
  for (int v = 0; v < in.height; ++v)
    for (int u = 0; u < in.width; ++u) {
      std::fill(acc.begin(), acc.end(), 0.0f);
      for (int k = 0; k < taps; ++k) {
        const int uu = std::clamp(u + ox[std::size_t(k)], 0, in.width - 1);
        const int vv = std::clamp(v + oy[std::size_t(k)], 0, in.height - 1);
        const std::uint8_t* p = in.row(vv) + std::ptrdiff_t(uu) * c;
        for (int ch = 0; ch < c; ++ch) acc[std::size_t(ch)] += wt[std::size_t(k)] * p[ch];
      }
      std::uint8_t* q = &out(u, v);
      for (int ch = 0; ch < c; ++ch) q[ch] = std::uint8_t(std::lround(std::clamp(acc[std::size_t(ch)] / wsum, 0.0f, 255.0f)));
    }
  return out;
}

/// Blurs an interleaved 8-bit image by rotating it about its centre through `angle_rad` during
/// the exposure: the average of evenly spaced rotations in [-angle/2, angle/2] (nearest pixel),
/// as many as the blur length at the corners in pixels. Pixels that rotate in from outside the
/// image take the border value.
inline Image<std::uint8_t> roll_blur(ImageView<const std::uint8_t> in, double angle_rad) {
  const double cx = (in.width - 1) / 2.0, cy = (in.height - 1) / 2.0;
  const double r_max = std::sqrt(cx * cx + cy * cy);
  const int taps = std::max(1, int(std::ceil(angle_rad * r_max)));
  const int c = in.channels;
  std::vector<std::uint32_t> acc(std::size_t(in.width) * std::size_t(in.height) * std::size_t(c), 0);
  for (int k = 0; k < taps; ++k) {
    const double a = taps == 1 ? 0.0 : angle_rad * ((k + 0.5) / taps - 0.5);
    const double ca = std::cos(a), sa = std::sin(a);
    for (int v = 0; v < in.height; ++v) {
      const double dy = v - cy;
      // Source pixel of (u, v) under the rotation: linear in u along the row.
      double su = cx + ca * (0 - cx) - sa * dy, sv = cy + sa * (0 - cx) + ca * dy;
      std::uint32_t* row = acc.data() + std::size_t(v) * std::size_t(in.width) * std::size_t(c);
      for (int u = 0; u < in.width; ++u, su += ca, sv += sa) {
        const int iu = std::clamp(int(std::lround(su)), 0, in.width - 1);
        const int iv = std::clamp(int(std::lround(sv)), 0, in.height - 1);
        const std::uint8_t* p = in.row(iv) + std::ptrdiff_t(iu) * c;
        for (int ch = 0; ch < c; ++ch) row[std::size_t(u) * std::size_t(c) + std::size_t(ch)] += p[ch];
      }
    }
  }
  Image<std::uint8_t> out(in.width, in.height, c);
  const std::uint32_t half = std::uint32_t(taps) / 2;
  std::uint8_t* o = out.data();
  for (std::size_t i = 0; i < acc.size(); ++i) o[i] = std::uint8_t((acc[i] + half) / std::uint32_t(taps));
  return out;
}

/// Source decorator: applies gait blur to the color image of every frame (depth untouched),
/// with the blur length given by the frame's timestamp. Deterministic.
class GaitBlurSource : public FrameTransform {
 public:
  GaitBlurSource(std::unique_ptr<FrameSource> inner, GaitBlurSettings s) : FrameTransform(std::move(inner)), s_(s) {
    if (!(s_.frequency_hz > 0.0) || !(s_.max_blur_px >= 0.0))
      throw InvalidArgument("gait blur needs a positive frequency and a non-negative blur length");
  }

  const GaitBlurSettings& settings() const noexcept { return s_; }

 protected:
  // The blur depends on the frame's timestamp alone.
  Frame apply(Frame f) const override {
    if (f.color.empty()) return f;
    const double len = s_.blur_px(f.timestamp_s);
    if (len < s_.sharp_below_px) return f;
    struct Keep {
      std::shared_ptr<const void> original;
      Image<std::uint8_t> color;
    };
    auto keep = std::make_shared<Keep>();
    keep->original = f.storage;
    if (s_.kind == GaitBlurSettings::Kind::kRoll) {
      const double r_max = 0.5 * std::hypot(double(f.color.width - 1), double(f.color.height - 1));
      keep->color = roll_blur(f.color, len / std::max(1.0, r_max));
    } else {
      keep->color = directional_blur(f.color, len, s_.direction_deg);
    }
    f.color = keep->color.view();
    f.storage = std::move(keep);
    return f;
  }

 private:
  GaitBlurSettings s_;
};

}  // namespace ifs
