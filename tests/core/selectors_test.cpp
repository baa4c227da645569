// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <map>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/pipeline/selectors.hpp>

namespace ifs {
namespace {

std::vector<bool> all_valid(std::size_t n) { return std::vector<bool>(n, true); }

TEST(IfsRule, FindsLocalMaximaAndTheFurthestAboveTheThreshold) {
  // A gait-like histogram: peaks at 2, 6 and 10, a small bump at 13.
  const std::vector<int> h = {30, 35, 40, 20, 3, 15, 25, 12, 2, 10, 22, 9, 4, 6, 1};
  const Selection s = ifs_rule(h, all_valid(h.size()));
  EXPECT_EQ(s.local_maxima, (std::vector<std::size_t>{2, 6, 10, 13}));
  // Mean of counts > 4: {30,35,40,20,15,25,12,10,22,9,6} -> 224 / 11.
  EXPECT_NEAR(s.threshold, 224.0 / 11.0, 1e-12);
  ASSERT_TRUE(s.chosen);
  EXPECT_EQ(*s.chosen, 10u);  // 22 > 20.36; 13 (6) is a maximum but below the threshold
  EXPECT_EQ(s.rule, Selection::Rule::kFurthestMaximum);
}

TEST(IfsRule, CountsOfFourOrLessDoNotEnterTheThreshold) {
  const std::vector<int> h = {4, 4, 10, 4, 4, 4};
  const Selection s = ifs_rule(h, all_valid(h.size()));
  EXPECT_DOUBLE_EQ(s.threshold, 10.0);  // only the 10 is above four
  // 10 is not above the threshold (10): fall back to the best valid frame.
  ASSERT_TRUE(s.chosen);
  EXPECT_EQ(*s.chosen, 2u);
  EXPECT_EQ(s.rule, Selection::Rule::kFallbackBest);
}

TEST(IfsRule, WindowEndsCountAsMaximaAndPlateausTakeTheirFarEnd) {
  const std::vector<int> h = {9, 5, 7, 7, 3, 8};
  const Selection s = ifs_rule(h, all_valid(h.size()));
  EXPECT_EQ(s.local_maxima, (std::vector<std::size_t>{0, 2, 3, 5}));
  EXPECT_NEAR(s.threshold, 36.0 / 5.0, 1e-12);  // 9 5 7 7 8
  ASSERT_TRUE(s.chosen);
  EXPECT_EQ(*s.chosen, 5u);
}

TEST(IfsRule, InvalidRegistrationsAreNeverChosen) {
  const std::vector<int> h = {20, 30, 10, 40};
  std::vector<bool> ok = {true, true, true, false};
  Selection s = ifs_rule(h, ok);
  ASSERT_TRUE(s.chosen);
  EXPECT_EQ(*s.chosen, 1u);  // 40 at 3 is invalid; 30 at 1 is above 25
  ok = {false, false, true, false};
  s = ifs_rule(h, ok);
  ASSERT_TRUE(s.chosen);
  EXPECT_EQ(*s.chosen, 2u);
  EXPECT_EQ(s.rule, Selection::Rule::kFallbackBest);
}

TEST(IfsRule, NothingValidIsATrackingBreak) {
  const std::vector<int> h = {3, 2, 0, 1};
  const Selection s = ifs_rule(h, std::vector<bool>(4, false));
  EXPECT_FALSE(s.chosen);
  EXPECT_EQ(s.rule, Selection::Rule::kNone);
  EXPECT_DOUBLE_EQ(s.threshold, 0.0);
  EXPECT_FALSE(ifs_rule({}, {}).chosen);
  EXPECT_THROW(ifs_rule({1, 2}, {true}), InvalidArgument);
}

// ---- a conformance suite run on every selector ------------------------------------------

// A window whose registrations come from a table; counts how many were asked for.
struct TableWindow {
  TableWindow() = default;
  TableWindow(std::vector<int> i, std::vector<bool> v, std::vector<double> s = {})
      : inliers(std::move(i)), valid(std::move(v)), sharpness(std::move(s)) {}
  std::vector<int> inliers;
  std::vector<bool> valid;
  std::vector<double> sharpness;
  int registered = 0;
  Window make(std::size_t origin_index = 100) {
    std::vector<WindowFrame> f;
    for (std::size_t i = 0; i < inliers.size(); ++i)
      f.push_back({origin_index + 1 + i, 0.1 * double(i), sharpness.empty() ? 1.0 : sharpness[i], 500});
    return Window(origin_index, f, [this](std::size_t p) {
      ++registered;
      return Evaluation{bool(valid[p]), inliers[p]};
    });
  }
};

template <class S>
class SelectorConformance : public ::testing::Test {
 public:
  static S make() { return S{}; }
};
template <>
ManualSelector SelectorConformance<ManualSelector>::make() {
  ManualSelector m;
  for (std::size_t i = 100; i < 140; i += 4) m.keyframes.insert(i);  // 104 is valid below
  return m;
}

using AllSelectors = ::testing::Types<IfsSelector, ConsecutiveSelector, StrideSelector, ManualSelector, SharpnessSelector>;
TYPED_TEST_SUITE(SelectorConformance, AllSelectors);

TYPED_TEST(SelectorConformance, ChoosesOnlyValidRegisteredFrames) {
  const auto sel = TestFixture::make();
  TableWindow t{{50, 60, 0, 40, 80, 70, 0, 30, 20, 90}, {true, true, false, true, true, true, false, true, true, false}};
  Window w = t.make();
  const Selection s = sel.select(w);
  ASSERT_TRUE(s.chosen) << sel.name();
  EXPECT_LT(*s.chosen, w.size());
  ASSERT_TRUE(w.evaluated(*s.chosen));
  EXPECT_TRUE(w.result(*s.chosen)->valid);
}

TYPED_TEST(SelectorConformance, NothingValidGivesNoChoice) {
  const auto sel = TestFixture::make();
  TableWindow t{std::vector<int>(10, 3), std::vector<bool>(10, false)};
  Window w = t.make();
  EXPECT_FALSE(sel.select(w).chosen) << sel.name();
}

TYPED_TEST(SelectorConformance, EmptyWindowGivesNoChoice) {
  const auto sel = TestFixture::make();
  TableWindow t;
  Window w = t.make();
  EXPECT_FALSE(sel.select(w).chosen);
}

TYPED_TEST(SelectorConformance, RegistersEachFrameAtMostOnce) {
  const auto sel = TestFixture::make();
  TableWindow t{{5, 6, 7, 8, 9, 10, 11, 12}, std::vector<bool>(8, true)};
  Window w = t.make();
  sel.select(w);
  sel.select(w);
  EXPECT_LE(t.registered, 8);
  EXPECT_GE(t.registered, 1);
}

TYPED_TEST(SelectorConformance, IsDeterministic) {
  const auto sel = TestFixture::make();
  TableWindow a{{50, 60, 10, 40, 80, 70, 5, 30}, std::vector<bool>(8, true), {1, 5, 2, 8, 3, 9, 1, 4}};
  TableWindow b = a;
  Window wa = a.make(), wb = b.make();
  EXPECT_EQ(sel.select(wa).chosen, sel.select(wb).chosen);
}

// ---- each baseline's own rule ------------------------------------------------------------

TEST(Selectors, ConsecutiveRegistersOnlyTheNextFrame) {
  TableWindow t{{50, 60, 70}, {true, true, true}};
  Window w = t.make();
  const Selection s = ConsecutiveSelector{}.select(w);
  EXPECT_EQ(s.chosen, std::optional<std::size_t>(0));
  EXPECT_EQ(t.registered, 1);
}

TEST(Selectors, StrideTakesTheKthFrameOrTheLast) {
  TableWindow t{{50, 60, 70, 80, 90}, std::vector<bool>(5, true)};
  Window w = t.make();
  EXPECT_EQ(StrideSelector{3}.select(w).chosen, std::optional<std::size_t>(2));
  EXPECT_EQ(StrideSelector{9}.select(w).chosen, std::optional<std::size_t>(4));
}

TEST(Selectors, ManualTakesTheNextListedFrameAndEndsAfterTheList) {
  ManualSelector m;
  m.keyframes = {100, 104, 107};
  TableWindow t{std::vector<int>(8, 50), std::vector<bool>(8, true)};
  Window w = t.make(100);  // frames 101..108
  Selection s = m.select(w);
  EXPECT_EQ(s.chosen, std::optional<std::size_t>(3));  // frame 104
  Window w2 = t.make(107);
  s = m.select(w2);
  EXPECT_FALSE(s.chosen);
  EXPECT_EQ(s.rule, Selection::Rule::kEnd);
  // Not ready until the listed frame is buffered.
  TableWindow few{{50, 50}, {true, true}};
  Window w3 = few.make(100);  // frames 101, 102
  EXPECT_FALSE(m.ready(w3, 30));
}

TEST(Selectors, SharpnessSkipsBlurredFrames) {
  TableWindow t{{50, 60, 70, 80}, std::vector<bool>(4, true), {1.0, 2.0, 10.0, 3.0}};
  Window w = t.make();
  const Selection s = SharpnessSelector{}.select(w);
  EXPECT_DOUBLE_EQ(s.threshold, 4.0);
  EXPECT_EQ(s.chosen, std::optional<std::size_t>(2));
  EXPECT_EQ(t.registered, 1);
}

// ---- IFS verification --------------------------------------------------------------------

// A window over frames that move 0.1 m along x per frame (T_0k = x 0.1 (k + 1)): registrations
// to the origin and between frames return that truth, except where a test corrupts or drops one.
struct MotionWindow {
  explicit MotionWindow(std::vector<int> i) : inliers(std::move(i)) {}
  std::vector<int> inliers;
  std::map<std::size_t, Pose> wrong;                     // position -> wrong T_0k
  std::set<std::pair<std::size_t, std::size_t>> no_pair;  // (a, b) that do not register
  std::vector<std::pair<std::size_t, std::size_t>> asked;  // relate() calls, in order
  static Pose truth(std::size_t k) { return Pose(Eigen::Translation3d(0.1 * double(k + 1), 0.0, 0.0)); }
  Window make(bool relate = true) {
    std::vector<WindowFrame> f;
    for (std::size_t i = 0; i < inliers.size(); ++i) f.push_back({101 + i, 0.1 * double(i), 1.0, 500});
    auto reg = [this](std::size_t p) {
      const auto it = wrong.find(p);
      return Evaluation{inliers[p] >= 12, inliers[p], it != wrong.end() ? it->second : truth(p)};
    };
    if (!relate) return Window(100, f, reg);
    return Window(100, f, reg, [this](std::size_t a, std::size_t b) {
      asked.emplace_back(a, b);
      if (no_pair.count({a, b})) return Evaluation{};
      return Evaluation{true, 40, truth(a).inverse() * truth(b)};
    });
  }
};

// Positions 2 (50 inliers, the best), 6 (30) and 9 (25) are the local maxima above the
// threshold (23.4).
std::vector<int> three_peaks() { return {13, 20, 50, 20, 13, 20, 30, 20, 13, 25}; }

TEST(IfsVerification, ConfirmedFurthestMaximumIsThePapersChoice) {
  MotionWindow m{three_peaks()};
  Window w = m.make();
  const Selection s = IfsSelector{}.select(w);
  EXPECT_EQ(s.chosen, std::optional<std::size_t>(9));
  EXPECT_EQ(s.rule, Selection::Rule::kFurthestMaximum);
  ASSERT_EQ(s.checks.size(), 1u);
  EXPECT_TRUE(s.checks[0].agreed);
  EXPECT_EQ(s.checks[0].witness, 2u);
  EXPECT_NEAR(s.checks[0].translation_m, 0.0, 1e-12);
  EXPECT_EQ(m.asked, (std::vector<std::pair<std::size_t, std::size_t>>{{2, 9}}));
}

TEST(IfsVerification, PeriodShiftedCandidateIsPassedOver) {
  MotionWindow m{three_peaks()};
  m.wrong[9] = Pose(Eigen::Translation3d(0.1 * 10 + 0.3, 0.0, 0.0));  // one texture period (0.3 m) off
  Window w = m.make();
  const Selection s = IfsSelector{}.select(w);
  EXPECT_EQ(s.chosen, std::optional<std::size_t>(6));
  ASSERT_EQ(s.checks.size(), 2u);
  EXPECT_EQ(s.checks[0].candidate, 9u);
  EXPECT_FALSE(s.checks[0].agreed);
  EXPECT_TRUE(s.checks[0].registered);
  EXPECT_NEAR(s.checks[0].translation_m, 0.3, 1e-9);
  EXPECT_TRUE(s.checks[1].agreed);
  // Without verification the same window gives the wrong frame.
  Window w2 = m.make();
  IfsSelector plain;
  plain.verify.enabled = false;
  EXPECT_EQ(plain.select(w2).chosen, std::optional<std::size_t>(9));
}

TEST(IfsVerification, RotationOffByMoreThanTheToleranceIsRejected) {
  MotionWindow m{three_peaks()};
  m.wrong[9] = MotionWindow::truth(9) * Pose(Eigen::AngleAxisd(4.0 * 3.14159265358979 / 180.0, Eigen::Vector3d::UnitY()));
  Window w = m.make();
  const Selection s = IfsSelector{}.select(w);
  EXPECT_EQ(s.chosen, std::optional<std::size_t>(6));
  EXPECT_NEAR(s.checks[0].rotation_deg, 4.0, 1e-6);
  IfsSelector loose;
  loose.verify.rotation_deg = 5.0;
  Window w2 = m.make();
  EXPECT_EQ(loose.select(w2).chosen, std::optional<std::size_t>(9));
}

TEST(IfsVerification, UnverifiableCandidatesFallBackToTheBestSupportedFrame) {
  MotionWindow m{three_peaks()};
  m.no_pair = {{2, 9}, {6, 9}, {2, 6}};
  Window w = m.make();
  const Selection s = IfsSelector{}.select(w);
  EXPECT_EQ(s.chosen, std::optional<std::size_t>(2));
  ASSERT_EQ(s.checks.size(), 2u);
  EXPECT_FALSE(s.checks[0].registered);
  EXPECT_EQ(s.checks[0].tries, 2u);  // witnesses 2 and 6 (both above the threshold, before 9)
  EXPECT_FALSE(s.checks[1].registered);
  EXPECT_EQ(s.checks[1].tries, 1u);  // witness 2 only
}

TEST(IfsVerification, SecondWitnessDecidesWhenTheFirstDoesNotRegister) {
  MotionWindow m{three_peaks()};
  m.no_pair = {{2, 9}};
  Window w = m.make();
  const Selection s = IfsSelector{}.select(w);
  EXPECT_EQ(s.chosen, std::optional<std::size_t>(9));
  ASSERT_EQ(s.checks.size(), 1u);
  EXPECT_EQ(s.checks[0].witness, 6u);
  EXPECT_EQ(s.checks[0].tries, 2u);
  IfsSelector one;
  one.verify.max_witnesses = 1;
  MotionWindow m2 = m;
  Window w2 = m2.make();
  const Selection s2 = one.select(w2);
  EXPECT_EQ(s2.chosen, std::optional<std::size_t>(6));  // 9 unverified with one witness; 6 confirmed by 2
}

TEST(IfsVerification, WindowsThatCannotRelateKeepThePapersRule) {
  MotionWindow m{three_peaks()};
  m.wrong[9] = Pose(Eigen::Translation3d(5.0, 0.0, 0.0));
  Window w = m.make(/*relate=*/false);
  EXPECT_FALSE(w.can_relate());
  EXPECT_THROW(w.relate(0, 1), InvalidArgument);
  const Selection s = IfsSelector{}.select(w);
  EXPECT_EQ(s.chosen, std::optional<std::size_t>(9));
  EXPECT_TRUE(s.checks.empty());
  // The best-supported frame furthest: nothing to check.
  MotionWindow far{{13, 20, 30, 20, 13, 20, 50}};
  Window w2 = far.make();
  const Selection s2 = IfsSelector{}.select(w2);
  EXPECT_EQ(s2.chosen, std::optional<std::size_t>(6));
  EXPECT_TRUE(s2.checks.empty());
  EXPECT_TRUE(far.asked.empty());
}

TEST(IfsVerification, RelateIsMemoisedAndChecksItsPositions) {
  MotionWindow m{three_peaks()};
  Window w = m.make();
  w.relate(2, 9);
  w.relate(2, 9);
  EXPECT_EQ(m.asked.size(), 1u);
  EXPECT_THROW(w.relate(2, 2), InvalidArgument);
  EXPECT_THROW(w.relate(2, 10), InvalidArgument);
}

}  // namespace
}  // namespace ifs
