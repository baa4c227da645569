// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The gait phase of a recording read off its sharpness signal, and the pick that imitates a
// person choosing keyframes by eye (the IFS paper's "human-assisted" baseline): a sensor on a
// dog's harness rolls with the stride, so the image is sharp at the roll's inflection points and
// most blurred midway between them. The sharpness therefore rises and falls once per gait
// half-cycle; gait_phases() cuts the frames at the sharpness minima and picks the sharpest frame
// between two of them. The standard library only (the sharpness itself is image_sharpness in
// ifs::opencv).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <ifs/core/error.hpp>

namespace ifs {

struct GaitPhaseSettings {
  /// The half-cycle (the sharpness signal's period) is searched between these [frames]. A
  /// trotting dog strides at 1.5-3 Hz: 5-10 frames a half-cycle at 30 fps.
  std::size_t min_half_cycle_frames = 3;
  std::size_t max_half_cycle_frames = 30;
  /// The normalised autocorrelation of the detrended log sharpness at the period must reach
  /// this, else the signal has no gait (the cart, a tripod) and fixed groups are used.
  double min_periodicity = 0.2;
  /// ... and the detrended log sharpness must spread this much (its standard deviation; 0.1:
  /// about +-10 % about the trend). Gait blur moves the sharpness by a factor of 2 or more;
  /// pixel noise and texture aliasing on a smooth cart by 1-2 %, which can be periodic too.
  double min_modulation = 0.1;
  /// The group length when no gait is found [frames]: a third of a second at 30 fps.
  std::size_t fallback_half_cycle_frames = 10;
};

/// One gait half-cycle: the frames first..last (positions in the signal), from one sharpness
/// minimum to the frame before the next.
struct HalfCycle {
  std::size_t first = 0, last = 0;
  /// Bounded by minima at both ends; false for the part before the first minimum and the part
  /// from the last one on (without gait: the fixed groups are complete but the last).
  bool complete = false;
  /// Its sharpest frame (the imitated pick); none for an end part too short to hold the sharp
  /// point (see gait_phases).
  std::optional<std::size_t> pick;
};

struct GaitPhases {
  bool periodic = false;          ///< a gait period was found in the sharpness
  double half_cycle_frames = 0.0; ///< the period found (fractional), or the fallback length
  double periodicity = 0.0;       ///< the normalised autocorrelation at that period
  double modulation = 0.0;        ///< standard deviation of the detrended log sharpness
  std::vector<double> smoothed;   ///< the signal the minima were taken on: log sharpness, box-smoothed
  std::vector<std::size_t> boundaries;  ///< positions of the minima (each starts a half-cycle)
  std::vector<HalfCycle> half_cycles;   ///< in order, covering every frame once
  std::vector<std::size_t> half_cycle;  ///< per frame: the index of its half-cycle
  std::vector<double> phase;            ///< per frame: 0 at the minimum starting its half-cycle, to 1 at the next

  /// The picked positions, ascending (one per half-cycle that has a pick).
  std::vector<std::size_t> picks() const {
    std::vector<std::size_t> p;
    for (const HalfCycle& h : half_cycles)
      if (h.pick) p.push_back(*h.pick);
    return p;
  }
};

/// The normalised autocorrelation of `x` at lag `lag`: sum x_i x_{i+lag} / (n - lag) over
/// sum x_i^2 / n (x is expected to have zero mean). 0 for a lag at or past the end or a zero signal.
inline double autocorrelation(const std::vector<double>& x, std::size_t lag) {
  const std::size_t n = x.size();
  if (lag >= n) return 0.0;
  double e = 0.0, c = 0.0;
  for (std::size_t i = 0; i < n; ++i) e += x[i] * x[i];
  for (std::size_t i = 0; i + lag < n; ++i) c += x[i] * x[i + lag];
  if (!(e > 0.0)) return 0.0;
  return (c / double(n - lag)) / (e / double(n));
}

/// Centred moving average of `x` over i-r..i+r (truncated at the ends).
inline std::vector<double> moving_average(const std::vector<double>& x, std::size_t r) {
  const std::size_t n = x.size();
  std::vector<double> prefix(n + 1, 0.0), out(n);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i >= r ? i - r : 0, b = std::min(n - 1, i + r);
    out[i] = (prefix[b + 1] - prefix[a]) / double(b - a + 1);
  }
  return out;
}

/// The gait phase of a sharpness signal (one value a frame, in stream order; higher: sharper)
/// and the imitated pick. The rule, step by step:
///  1. x = log sharpness (blur scales it; the log makes the scene's own slow changes additive).
///  2. The half-cycle P: the first local maximum of the autocorrelation of x minus its moving
///     average (over +-max_half_cycle frames) at lags min..max_half_cycle that reaches half the
///     highest such maximum, refined to a fraction by a parabola through its neighbours. At most
///     a third of the frames: three half-cycles at least. Below min_periodicity, or with the
///     detrended x spreading less than min_modulation: no gait.
///  3. x box-smoothed over +-max(1, floor(P / 6)) frames ("light smoothing").
///  4. The minima: frames whose smoothed value is below the frame before, not above the frame
///     after, and lowest within +-floor(P / 2) frames (ties go to the earlier one); never the
///     first or last frame (a minimum there could lie outside the recording).
///  5. Half-cycles run from one minimum to the frame before the next; the frames before the
///     first minimum and from the last minimum on form end parts. Phase: (i - start) / length in
///     a complete half-cycle; in the end parts measured in P from the minimum they touch
///     (clamped to 0..1).
///  6. The pick: the sharpest frame (the raw signal, the earlier of equals) of each half-cycle;
///     an end part is picked only when its sharpest frame is not the recording's first or last
///     frame (else the sharp point may lie outside it).
/// Without gait: groups of fallback_half_cycle_frames from the first frame, each picked.
/// Throws InvalidArgument for a non-finite or negative value or inconsistent settings.
inline GaitPhases gait_phases(const std::vector<double>& sharpness, const GaitPhaseSettings& s = {}) {
  if (s.min_half_cycle_frames < 2 || s.max_half_cycle_frames < s.min_half_cycle_frames)
    throw InvalidArgument("gait phase: need 2 <= min_half_cycle_frames <= max_half_cycle_frames");
  if (s.fallback_half_cycle_frames < 1) throw InvalidArgument("gait phase: fallback_half_cycle_frames must be >= 1");
  for (double v : sharpness)
    if (!std::isfinite(v) || v < 0.0) throw InvalidArgument("gait phase: sharpness must be finite and >= 0");
  GaitPhases g;
  const std::size_t n = sharpness.size();
  if (n == 0) return g;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = std::log(std::max(sharpness[i], 1e-9));

  // 2. The period.
  const std::size_t lmin = s.min_half_cycle_frames, lmax = std::min(s.max_half_cycle_frames, n / 3);
  if (lmax >= lmin) {
    const std::vector<double> trend = moving_average(x, s.max_half_cycle_frames);
    std::vector<double> d(n);
    double ss = 0.0;
    for (std::size_t i = 0; i < n; ++i) d[i] = x[i] - trend[i], ss += d[i] * d[i];
    g.modulation = std::sqrt(ss / double(n));
    std::vector<double> r(lmax + 2);
    for (std::size_t l = lmin - 1; l <= lmax + 1; ++l) r[l] = autocorrelation(d, l);
    std::vector<std::size_t> peaks;
    double best = 0.0;
    for (std::size_t l = lmin; l <= lmax; ++l)
      if (r[l] > r[l - 1] && r[l] >= r[l + 1]) peaks.push_back(l), best = std::max(best, r[l]);
    for (std::size_t l : peaks) {
      if (r[l] < 0.5 * best) continue;
      const double den = r[l - 1] - 2.0 * r[l] + r[l + 1];
      const double off = den < 0.0 ? std::clamp(0.5 * (r[l - 1] - r[l + 1]) / den, -0.5, 0.5) : 0.0;
      g.half_cycle_frames = double(l) + off;
      g.periodicity = r[l];
      g.periodic = r[l] >= s.min_periodicity && g.modulation >= s.min_modulation;
      break;
    }
  }

  // 3.-4. Light smoothing and the minima.
  const double p = g.periodic ? g.half_cycle_frames : double(s.fallback_half_cycle_frames);
  g.smoothed = moving_average(x, std::max<std::size_t>(1, std::size_t(p / 6.0)));
  const std::vector<double>& m = g.smoothed;
  if (g.periodic) {
    const std::size_t h = std::max<std::size_t>(1, std::size_t(p / 2.0));
    for (std::size_t i = 1; i + 1 < n; ++i) {
      if (!(m[i] < m[i - 1] && m[i] <= m[i + 1])) continue;
      bool lowest = true;
      for (std::size_t j = i >= h ? i - h : 0; j <= std::min(n - 1, i + h) && lowest; ++j)
        lowest = j < i ? m[i] < m[j] : m[i] <= m[j];
      if (lowest) g.boundaries.push_back(i);
    }
  } else {
    g.half_cycle_frames = p;
    for (std::size_t i = 0; i < n; i += s.fallback_half_cycle_frames) g.boundaries.push_back(i);
  }

  // 5.-6. Half-cycles, phases and picks.
  std::vector<std::size_t> starts;
  if (g.boundaries.empty() || g.boundaries.front() != 0) starts.push_back(0);
  starts.insert(starts.end(), g.boundaries.begin(), g.boundaries.end());
  g.half_cycle.assign(n, 0);
  g.phase.assign(n, 0.0);
  for (std::size_t k = 0; k < starts.size(); ++k) {
    HalfCycle c;
    c.first = starts[k];
    c.last = k + 1 < starts.size() ? starts[k + 1] - 1 : n - 1;
    const bool starts_at_minimum = !g.boundaries.empty() && c.first >= g.boundaries.front();
    const bool ends_at_minimum = k + 1 < starts.size();
    c.complete = starts_at_minimum && ends_at_minimum;
    std::size_t best = c.first;
    for (std::size_t i = c.first; i <= c.last; ++i) {
      g.half_cycle[i] = k;
      double ph;
      if (c.complete)
        ph = double(i - c.first) / double(c.last + 1 - c.first);
      else if (ends_at_minimum)  // the part before the first minimum
        ph = 1.0 - double(c.last + 1 - i) / p;
      else if (starts_at_minimum)  // the part from the last minimum on
        ph = double(i - c.first) / p;
      else  // no minimum at all
        ph = double(i) / double(n);
      g.phase[i] = std::clamp(ph, 0.0, 1.0);
      if (sharpness[i] > sharpness[best]) best = i;
    }
    const bool at_open_end = (!starts_at_minimum && best == 0) || (!ends_at_minimum && best == n - 1);
    if (c.complete || !g.periodic || !at_open_end) c.pick = best;
    g.half_cycles.push_back(c);
  }
  return g;
}

}  // namespace ifs
