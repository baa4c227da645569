// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The gait phase read off a sharpness signal (eval/gait_phase.hpp): an exact periodic pattern,
// a gait-blurred signal of known period and phase on a drifting scene, and a signal without gait.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/eval/gait_phase.hpp>
#include "test_util.hpp"

namespace ifs {
namespace {

using test::kPi;


// The sharpest frame of frames first..last (the earlier of equals).
std::size_t argmax(const std::vector<double>& s, std::size_t first, std::size_t last) {
  std::size_t best = first;
  for (std::size_t i = first; i <= last; ++i)
    if (s[i] > s[best]) best = i;
  return best;
}

// The groups cover every frame once, in order, and half_cycle / phase agree with them.
void expect_consistent(const GaitPhases& g, std::size_t n) {
  ASSERT_EQ(g.half_cycle.size(), n);
  ASSERT_EQ(g.phase.size(), n);
  ASSERT_FALSE(g.half_cycles.empty());
  EXPECT_EQ(g.half_cycles.front().first, 0u);
  EXPECT_EQ(g.half_cycles.back().last, n - 1);
  for (std::size_t k = 0; k < g.half_cycles.size(); ++k) {
    const HalfCycle& c = g.half_cycles[k];
    if (k > 0) {
      EXPECT_EQ(c.first, g.half_cycles[k - 1].last + 1);
    }
    for (std::size_t i = c.first; i <= c.last; ++i) {
      EXPECT_EQ(g.half_cycle[i], k);
      EXPECT_GE(g.phase[i], 0.0);
      EXPECT_LE(g.phase[i], 1.0);
      if (i > c.first) {
        EXPECT_GT(g.phase[i], g.phase[i - 1]) << i;
      }
    }
    if (c.complete) {
      EXPECT_EQ(g.phase[c.first], 0.0);
    }
  }
}

TEST(GaitPhase, AnExactPatternIsCutAtItsMinimaAndPickedAtItsPeaks) {
  // 1 3 9 3, six times: the minima (the 1s) start the half-cycles, the 9s are the picks; the
  // first frame is a 1 but the recording's first frame is never a boundary (its minimum could lie
  // before it), so frames 0-3 are an end part, picked at its 9 (not at its open end).
  std::vector<double> s;
  for (int k = 0; k < 6; ++k) s.insert(s.end(), {1.0, 3.0, 9.0, 3.0});
  const GaitPhases g = gait_phases(s);
  expect_consistent(g, s.size());
  EXPECT_TRUE(g.periodic);
  EXPECT_NEAR(g.half_cycle_frames, 4.0, 0.05);
  EXPECT_EQ(g.boundaries, (std::vector<std::size_t>{4, 8, 12, 16, 20}));
  EXPECT_EQ(g.picks(), (std::vector<std::size_t>{2, 6, 10, 14, 18, 22}));
  ASSERT_EQ(g.half_cycles.size(), 6u);
  EXPECT_FALSE(g.half_cycles.front().complete);
  EXPECT_FALSE(g.half_cycles.back().complete);
  for (std::size_t k = 1; k + 1 < 6; ++k) EXPECT_TRUE(g.half_cycles[k].complete) << k;
  for (std::size_t i = 4; i < 8; ++i) EXPECT_DOUBLE_EQ(g.phase[i], double(i - 4) / 4.0);
  // The end parts' phases count in periods from the minimum they touch.
  EXPECT_NEAR(g.phase[2], 1.0 - 2.0 / g.half_cycle_frames, 1e-12);
  EXPECT_NEAR(g.phase[21], 1.0 / g.half_cycle_frames, 1e-12);
}

TEST(GaitPhase, GaitBlurOnADriftingSceneGivesOnePickPerHalfCycleAtTheSharpPoint) {
  // The blur model of sim/gait_blur.hpp, sampled at 30 fps: blur ~ |cos(w t + p)|, the
  // sharpness falling with the blur; the scene's own sharpness drifts by a factor of 2 over the
  // recording, and a deterministic ripple of 5% stands for pixel noise. Half-cycle 1 / (2 f).
  const double fps = 30.0, f_hz = 2.05, p = 0.7;
  const std::size_t n = 240;
  const double half = fps / (2.0 * f_hz);  // 7.32 frames
  std::vector<double> s(n);
  std::uint64_t h = 12345;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i) / fps;
    const double blur = std::abs(std::cos(2.0 * kPi * f_hz * t + p));
    h = h * 6364136223846793005ull + 1442695040888963407ull;
    const double ripple = 1.0 + 0.05 * (double(h >> 11) / double(1ull << 53) - 0.5);
    s[i] = 150.0 * (1.0 + 0.5 * std::sin(2.0 * kPi * double(i) / double(n))) / (1.0 + 6.0 * blur) * ripple;
  }
  const GaitPhases g = gait_phases(s);
  expect_consistent(g, n);
  ASSERT_TRUE(g.periodic);
  EXPECT_NEAR(g.half_cycle_frames, half, 0.15);
  EXPECT_GT(g.periodicity, 0.5);
  // The sharp points (cos = 0) and the most blurred ones (|cos| = 1), in frames.
  std::vector<double> sharp, blurred;
  for (int k = -2; k < 80; ++k) {
    const double a = (kPi / 2.0 + k * kPi - p) / (2.0 * kPi * f_hz) * fps, b = (k * kPi - p) / (2.0 * kPi * f_hz) * fps;
    if (a >= 0.0 && a <= double(n - 1)) sharp.push_back(a);
    if (b >= 1.0 && b <= double(n - 2)) blurred.push_back(b);
  }
  auto nearest = [](const std::vector<double>& v, double x) {
    double d = 1e9;
    for (double y : v) d = std::min(d, std::abs(y - x));
    return d;
  };
  // Every boundary is at a blur maximum and every blur maximum (but for one at the very ends) has one.
  for (std::size_t b : g.boundaries) EXPECT_LE(nearest(blurred, double(b)), 1.0) << b;
  EXPECT_GE(g.boundaries.size() + 1, blurred.size());
  EXPECT_LE(g.boundaries.size(), blurred.size());
  // One pick per half-cycle, its sharpest frame, within a frame of the sharp point; every sharp
  // point has its pick.
  for (const HalfCycle& c : g.half_cycles) {
    if (c.complete) {
      ASSERT_TRUE(c.pick);
    }
    if (!c.pick) continue;
    EXPECT_EQ(*c.pick, argmax(s, c.first, c.last));
    EXPECT_LE(nearest(sharp, double(*c.pick)), 1.0) << *c.pick;
  }
  const std::vector<std::size_t> picks = g.picks();
  for (double a : sharp) {
    int near = 0;
    for (std::size_t q : picks) near += std::abs(double(q) - a) <= 1.0;
    if (a >= 1.0 && a <= double(n - 2)) {
      EXPECT_EQ(near, 1) << "sharp point at frame " << a;
    }
  }
}

TEST(GaitPhase, WithoutGaitTheFramesAreCutIntoFixedGroups) {
  // A sharpness that only pixel noise moves (a smooth cart, a tripod: a deterministic 10%
  // ripple): no period reaches the periodicity required, so groups of the fallback length, each
  // with its sharpest frame.
  std::vector<double> s;
  std::uint64_t h = 99;
  for (int i = 0; i < 95; ++i) {
    h = h * 6364136223846793005ull + 1442695040888963407ull;
    s.push_back(100.0 * (1.0 + 0.1 * (double(h >> 11) / double(1ull << 53) - 0.5)));
  }
  GaitPhaseSettings st;
  st.fallback_half_cycle_frames = 10;
  const GaitPhases g = gait_phases(s, st);
  EXPECT_LT(g.periodicity, st.min_periodicity);
  expect_consistent(g, s.size());
  EXPECT_FALSE(g.periodic);
  EXPECT_DOUBLE_EQ(g.half_cycle_frames, 10.0);
  ASSERT_EQ(g.half_cycles.size(), 10u);  // 9 of 10 frames and one of 5
  for (std::size_t k = 0; k < g.half_cycles.size(); ++k) {
    const HalfCycle& c = g.half_cycles[k];
    EXPECT_EQ(c.first, 10 * k);
    ASSERT_TRUE(c.pick);
    EXPECT_EQ(*c.pick, argmax(s, c.first, c.last));
    EXPECT_EQ(c.complete, k + 1 < g.half_cycles.size());
  }
}

TEST(GaitPhase, APeriodicRippleOfAFewPercentIsNoGait) {
  // A smooth cart's sharpness: a 2 % ripple with a clean 4-frame period (texture aliasing), far
  // from the factor of 2 gait blur makes. Periodic, but too weak to be a gait.
  std::vector<double> s;
  for (int i = 0; i < 120; ++i) s.push_back(300.0 * (1.0 + 0.02 * std::sin(2.0 * kPi * i / 4.0)));
  const GaitPhases g = gait_phases(s);
  EXPECT_GT(g.periodicity, 0.5);
  EXPECT_NEAR(g.modulation, 0.02 / std::sqrt(2.0), 0.003);
  EXPECT_FALSE(g.periodic);
  EXPECT_EQ(g.half_cycles.size(), 12u);  // the fixed groups of 10
  // The same ripple at 40 % is one.
  for (double& v : s) v = 300.0 * (1.0 + 20.0 * (v / 300.0 - 1.0));
  const GaitPhases big = gait_phases(s);
  EXPECT_TRUE(big.periodic);
  EXPECT_NEAR(big.half_cycle_frames, 4.0, 0.05);
}

TEST(GaitPhase, BadInputIsRefusedAndNoFramesGiveNothing) {
  EXPECT_THROW(gait_phases({1.0, std::numeric_limits<double>::quiet_NaN(), 2.0}), InvalidArgument);
  EXPECT_THROW(gait_phases({1.0, -2.0, 2.0}), InvalidArgument);
  GaitPhaseSettings st;
  st.min_half_cycle_frames = 8;
  st.max_half_cycle_frames = 4;
  EXPECT_THROW(gait_phases({1.0, 2.0}, st), InvalidArgument);
  const GaitPhases none = gait_phases({});
  EXPECT_TRUE(none.half_cycles.empty());
  EXPECT_TRUE(none.picks().empty());
  // One frame: one group, its only frame picked.
  const GaitPhases one = gait_phases({5.0});
  ASSERT_EQ(one.half_cycles.size(), 1u);
  EXPECT_EQ(one.picks(), std::vector<std::size_t>{0});
}

}  // namespace
}  // namespace ifs
