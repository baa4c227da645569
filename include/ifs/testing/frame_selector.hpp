// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// FrameSelectorConformance: the FrameSelector contract (pipeline/contracts.hpp) checked on synthetic windows of known registrations.
//
//   INSTANTIATE_TYPED_TEST_SUITE_P(Mine, FrameSelectorConformance, ::testing::Types<MySelector>);
//
// The windows hold frames whose registrations (valid or not, inlier counts, poses) are drawn
// from fixed seeds; some windows can relate their frames (Window::relate), some cannot. Checked:
// a selector only chooses a position it registered with a valid result; it chooses nothing when
// no position registers or the window is empty; it never relates frames of a window that cannot
// relate them; the same window gives the same selection and the same registrations; ready(),
// where it has one, stays true as the window grows. Setup hook: make() only (see setup.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/pipeline/contracts.hpp>
#include <ifs/pipeline/window.hpp>
#include <ifs/testing/setup.hpp>
#include <ifs/testing/synthetic.hpp>

namespace ifs::testing {

/// A window with known registrations: position i registers as evals[i]; relate(a, b) is
/// valid for about two pairs in three, with the pose the two registrations imply.
struct WindowSpec {
  std::size_t origin_frame_index = 100;
  std::vector<WindowFrame> frames;
  std::vector<Evaluation> evals;
  bool can_relate = false;
  std::uint64_t seed = 0;

  /// The window; `log`, when given, records each registration asked for (positions; a pair
  /// as 1000 * (a + 1) + b).
  Window window(std::shared_ptr<std::vector<std::size_t>> log = nullptr) const {
    auto evals_copy = evals;
    auto reg = [evals_copy, log](std::size_t pos) {
      if (log) log->push_back(pos);
      return evals_copy.at(pos);
    };
    Window::PairFn pair;
    if (can_relate)
      pair = [evals_copy, log, s = seed](std::size_t a, std::size_t b) {
        if (log) log->push_back(1000 * (a + 1) + b);
        Rng rng(s ^ (a * 7919 + b * 104729));
        Evaluation e;
        e.valid = evals_copy[a].valid && evals_copy[b].valid && rng.uniform() < 0.67;
        e.inliers = e.valid ? int(12 + rng.below(150)) : int(rng.below(12));
        e.T_origin_candidate = evals_copy[a].T_origin_candidate.inverse() * evals_copy[b].T_origin_candidate;
        if (rng.uniform() < 0.3) e.T_origin_candidate = e.T_origin_candidate * motion({0.2, 0.0, 0.0}, 5.0, {0, 0, 1});
        return e;
      };
    return Window(origin_frame_index, frames, reg, pair);
  }
  /// The first n positions only.
  WindowSpec prefix(std::size_t n) const {
    WindowSpec s = *this;
    s.frames.resize(std::min(n, frames.size()));
    s.evals.resize(s.frames.size());
    return s;
  }
};

/// A window of n frames after the origin (frame indices with gaps of 1 or 2), each position
/// registering validly with probability `valid_fraction`; invalid ones may have many inliers.
inline WindowSpec random_window(std::uint64_t seed, std::size_t n, double valid_fraction, bool can_relate) {
  Rng rng(seed);
  WindowSpec s;
  s.origin_frame_index = 100 + rng.below(50);
  s.can_relate = can_relate;
  s.seed = seed;
  std::size_t index = s.origin_frame_index;
  for (std::size_t i = 0; i < n; ++i) {
    index += 1 + (rng.uniform() < 0.2 ? 1 : 0);
    WindowFrame f;
    f.frame_index = index;
    f.timestamp_s = double(index) / 30.0;
    f.sharpness = rng.uniform(5.0, 100.0);
    f.features = 50 + rng.below(500);
    s.frames.push_back(f);
    Evaluation e;
    e.valid = rng.uniform() < valid_fraction;
    e.inliers = e.valid ? int(12 + rng.below(200)) : int(rng.below(250));
    e.T_origin_candidate = motion({0.01 * double(i), 0.002 * double(i), 0.0}, 0.3 * double(i), {0, 1, 0});
    s.evals.push_back(e);
  }
  return s;
}

/// Random windows of every size up to 35 and several valid fractions, relating or not.
inline std::vector<WindowSpec> selector_windows(double valid_fraction_scale = 1.0) {
  std::vector<WindowSpec> out;
  std::uint64_t seed = 1;
  for (std::size_t n = 1; n <= 35; n += (n < 8 ? 1 : 3))
    for (double p : {0.1, 0.5, 0.9, 1.0})
      for (bool relate : {false, true}) out.push_back(random_window(seed++, n, p * valid_fraction_scale, relate));
  return out;
}

inline std::string describe(const WindowSpec& s) {
  return "window of " + std::to_string(s.frames.size()) + " after frame " + std::to_string(s.origin_frame_index) +
         (s.can_relate ? " (can relate)" : "") + ", seed " + std::to_string(s.seed);
}

}  // namespace ifs::testing

template <class P>
class FrameSelectorConformance : public ::testing::Test {
 public:
  using Policy = ifs::testing::policy_t<P>;
  static_assert(ifs::traits::check_frame_selector<Policy>());
  static Policy make() { return ifs::testing::make<P>(); }
};
TYPED_TEST_SUITE_P(FrameSelectorConformance);

TYPED_TEST_P(FrameSelectorConformance, OnlyChoosesAPositionItRegisteredValidly) {
  const auto selector = TestFixture::make();
  int chosen = 0;
  for (const auto& spec : ifs::testing::selector_windows()) {
    ifs::Window w = spec.window();
    const ifs::Selection s = selector.select(w);  // a window that cannot relate throws if asked to
    if (!s.chosen) continue;
    ++chosen;
    ASSERT_LT(*s.chosen, w.size()) << ifs::testing::describe(spec);
    ASSERT_TRUE(w.evaluated(*s.chosen)) << ifs::testing::describe(spec) << ": chose position " << *s.chosen
                                        << " without registering it";
    ASSERT_TRUE(w.result(*s.chosen)->valid) << ifs::testing::describe(spec) << ": chose position " << *s.chosen
                                            << ", whose registration is invalid";
  }
  EXPECT_GT(chosen, 0) << "the selector chose no position in any window";
}

TYPED_TEST_P(FrameSelectorConformance, ChoosesNothingWhenNothingRegisters) {
  const auto selector = TestFixture::make();
  for (const auto& spec : ifs::testing::selector_windows(0.0)) {
    ifs::Window w = spec.window();
    const ifs::Selection s = selector.select(w);
    EXPECT_FALSE(s.chosen.has_value()) << ifs::testing::describe(spec) << ": chose " << *s.chosen;
  }
  ifs::Window empty(7, {}, [](std::size_t) { return ifs::Evaluation{}; });
  EXPECT_FALSE(selector.select(empty).chosen.has_value()) << "chose a position in an empty window";
}

TYPED_TEST_P(FrameSelectorConformance, SameWindowSameSelection) {
  const auto selector = TestFixture::make();
  const auto copy = TestFixture::make();  // a second one, built the same way
  for (const auto& spec : ifs::testing::selector_windows()) {
    auto log_a = std::make_shared<std::vector<std::size_t>>(), log_b = std::make_shared<std::vector<std::size_t>>();
    ifs::Window wa = spec.window(log_a), wb = spec.window(log_b);
    const ifs::Selection a = selector.select(wa), b = copy.select(wb);
    EXPECT_EQ(a.chosen, b.chosen) << ifs::testing::describe(spec);
    EXPECT_EQ(a.rule, b.rule) << ifs::testing::describe(spec);
    EXPECT_EQ(*log_a, *log_b) << ifs::testing::describe(spec) << ": different registrations asked for";
    ifs::Window wc = spec.window();
    EXPECT_EQ(selector.select(wc).chosen, a.chosen) << ifs::testing::describe(spec) << ": second selection differs";
  }
}

TYPED_TEST_P(FrameSelectorConformance, ReadyStaysTrueAsTheWindowGrows) {
  using S = typename TestFixture::Policy;
  if constexpr (!ifs::traits::has_ready_v<S>) {
    GTEST_SKIP() << "no ready(): the pipeline waits for window_size frames";
  } else {
    const auto selector = TestFixture::make();
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const ifs::testing::WindowSpec spec = ifs::testing::random_window(seed, 40, 0.7, seed % 2 == 0);
      for (std::size_t window_size : {std::size_t(1), std::size_t(5), std::size_t(30)}) {
        bool was_ready = false;
        for (std::size_t n = 0; n <= spec.frames.size(); ++n) {
          const ifs::Window w = spec.prefix(n).window();
          const bool ready = selector.ready(w, window_size);
          EXPECT_TRUE(ready || !was_ready) << ifs::testing::describe(spec) << ": ready with " << n - 1
                                           << " frames, not with " << n << " (window_size " << window_size << ")";
          was_ready = was_ready || ready;
        }
      }
    }
  }
}

REGISTER_TYPED_TEST_SUITE_P(FrameSelectorConformance, OnlyChoosesAPositionItRegisteredValidly,
                            ChoosesNothingWhenNothingRegisters, SameWindowSameSelection,
                            ReadyStaysTrueAsTheWindowGrows);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(FrameSelectorConformance);
