// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// WindowMatcherConformance: the WindowMatcher contract (pipeline/contracts.hpp) checked on a synthetic stream of known landmarks.
//
//   INSTANTIATE_TYPED_TEST_SUITE_P(Mine, WindowMatcherConformance, ::testing::Types<MyMatcher>);
//
// The stream is seven views of the synthetic room (synthetic.hpp) along synthetic_camera. Each
// view's exact features hold the landmarks it sees, rows shuffled, plus distractor rows with
// descriptors of no landmark. A matcher with observe() sees every view once, in order, before
// any match. Checked, origin view 0 against views 1, 3 and 6: descriptor matches index rows that
// exist (query: the origin's, train: the candidate's), correspondences come in pairs; most
// matches are true (the same landmark, or a pair the known motion maps within 2 cm); the same
// frames give the same result, from the matcher again and from another one fed the same stream;
// a frame without features gives nothing.
//
// Optional setup hooks (setup.hpp):
//   using features_type = F;   default FrameData for a matcher over FrameData only (image
//                              matchers: KLT), else FrameFeatures
//   static F features(const Frame& view, const FrameFeatures& exact);   the view's features;
//                              default `exact`, plus for FrameData the frame (for KLT)
//   static constexpr ifs::Descriptors::Kind descriptor_kind;   default kBinary (32 bytes)
//   static constexpr double min_true_fraction;   default 0.5
//   static constexpr std::size_t min_matches;    default 10 (per pair)
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/pipeline/contracts.hpp>
#include <ifs/registration/dense.hpp>
#include <ifs/registration/rigid.hpp>
#include <ifs/testing/setup.hpp>
#include <ifs/testing/synthetic.hpp>

namespace ifs::testing {

namespace detail {
template <class S> using matcher_features_hook_t = decltype(S::features(std::declval<const Frame&>(), std::declval<const FrameFeatures&>()));
}  // namespace detail

template <class P, class M = policy_t<P>>
using matcher_features_t = features_or_t<
    P, std::conditional_t<traits::is_window_matcher_v<M, FrameData> && !traits::is_window_matcher_v<M, FrameFeatures>, FrameData,
                          FrameFeatures>>;

/// One view of the matcher stream: its features as the matcher gets them, the landmark of each
/// row (SIZE_MAX: a distractor) and its camera.
template <class F>
struct MatcherView {
  std::shared_ptr<const F> features;
  std::vector<std::size_t> ids;
  Pose T_world_camera = Pose::Identity();
};

/// Rows shuffled and `distractors` rows of no landmark appended (keypoints and points anywhere).
inline LabelledFeatures shuffled_with_distractors(LabelledFeatures in, std::uint64_t seed, std::size_t distractors) {
  Rng rng(seed);
  std::vector<std::size_t> order(in.ids.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
  LabelledFeatures out;
  out.features.frame_index = in.features.frame_index;
  out.features.timestamp_s = in.features.timestamp_s;
  out.features.descriptors.kind = in.features.descriptors.kind;
  for (std::size_t i : order) {
    out.features.points.push_back(in.features.points[i]);
    out.features.keypoints.push_back(in.features.keypoints[i]);
    append_descriptor(out.features.descriptors, in.ids[i]);
    out.ids.push_back(in.ids[i]);
  }
  for (std::size_t k = 0; k < distractors; ++k) {
    out.features.points.emplace_back(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(1, 3));
    out.features.keypoints.emplace_back(float(rng.uniform(0, 319)), float(rng.uniform(0, 239)));
    append_descriptor(out.features.descriptors, 1000000 + seed * 1000 + k);
    out.ids.push_back(std::numeric_limits<std::size_t>::max());
  }
  out.features.detected = out.features.points.size();
  return out;
}

/// The seven views of the stream for P's matcher.
template <class P>
std::vector<MatcherView<matcher_features_t<P>>> matcher_stream() {
  using F = matcher_features_t<P>;
  const auto kind = IFS_TESTING_SETUP_VALUE(P, descriptor_kind, Descriptors::Kind::kBinary);
  const SyntheticScene scene;
  const std::vector<Eigen::Vector3d> landmarks = scene.landmarks(synthetic_camera(0), 300, 11);
  std::vector<MatcherView<F>> out;
  for (std::size_t i = 0; i < 7; ++i) {
    MatcherView<F> v;
    v.T_world_camera = synthetic_camera(i);
    const Frame frame = scene.render(v.T_world_camera, i, double(i) / 30.0);
    LabelledFeatures l = shuffled_with_distractors(labelled_features(scene, landmarks, v.T_world_camera, i, kind), 100 + i, 40);
    l.features.timestamp_s = frame.timestamp_s;
    v.ids = l.ids;
    if constexpr (!std::is_same_v<traits::detected_t<detail::matcher_features_hook_t, Setup<P>>, traits::detail::Nonesuch>) {
      v.features = std::make_shared<const F>(Setup<P>::features(frame, l.features));
    } else {
      F f{};
      static_cast<FrameFeatures&>(f) = l.features;
      if constexpr (std::is_base_of_v<FrameData, F>) f.frame = std::make_shared<const Frame>(frame);
      v.features = std::make_shared<const F>(std::move(f));
    }
    out.push_back(std::move(v));
  }
  return out;
}

/// A matcher's result in one form: correspondences (lifted for descriptor matches) and, for
/// descriptor matches, the matches.
struct MatchOutcome {
  bool descriptor = false;
  std::vector<Match> matches;
  Correspondences correspondences;
};

template <class M, class F>
MatchOutcome match_once(M& m, const F& origin, const F& candidate) {
  MatchOutcome out;
  if constexpr (traits::gives_matches_v<M, F>) {
    out.descriptor = true;
    out.matches = m.match(origin, candidate);
  } else {
    out.correspondences = m.match(origin, candidate);
  }
  return out;
}

template <class M, class F>
void observe_all(M& m, const std::vector<MatcherView<F>>& views) {
  if constexpr (traits::has_observe_v<M, F>)
    for (const auto& v : views) m.observe(*v.features);
}

inline bool same_outcome(const MatchOutcome& a, const MatchOutcome& b) {
  if (a.matches.size() != b.matches.size() || a.correspondences.size() != b.correspondences.size()) return false;
  for (std::size_t i = 0; i < a.matches.size(); ++i)
    if (a.matches[i].query != b.matches[i].query || a.matches[i].train != b.matches[i].train ||
        a.matches[i].distance != b.matches[i].distance)
      return false;
  return a.correspondences.origin == b.correspondences.origin && a.correspondences.candidate == b.correspondences.candidate;
}

}  // namespace ifs::testing

template <class P>
class WindowMatcherConformance : public ::testing::Test {
 public:
  using Policy = ifs::testing::policy_t<P>;
  using Features = ifs::testing::matcher_features_t<P>;
  static_assert(ifs::traits::check_window_matcher<Policy, Features>());
  static Policy make() { return ifs::testing::make<P>(); }
  static constexpr std::size_t kCandidates[] = {1, 3, 6};
};
TYPED_TEST_SUITE_P(WindowMatcherConformance);

TYPED_TEST_P(WindowMatcherConformance, MatchesIndexRowsThatExist) {
  auto m = TestFixture::make();
  const auto views = ifs::testing::matcher_stream<TypeParam>();
  ifs::testing::observe_all(m, views);
  for (std::size_t k : TestFixture::kCandidates) {
    const auto& o = *views[0].features;
    const auto& c = *views[k].features;
    const ifs::testing::MatchOutcome r = ifs::testing::match_once(m, o, c);
    for (const ifs::Match& x : r.matches) {
      ASSERT_GE(x.query, 0) << "view " << k;
      ASSERT_LT(std::size_t(x.query), o.size()) << "view " << k << ": query row beyond the origin's";
      ASSERT_LT(x.query, o.descriptors.rows) << "view " << k;
      ASSERT_GE(x.train, 0) << "view " << k;
      ASSERT_LT(std::size_t(x.train), c.size()) << "view " << k << ": train row beyond the candidate's";
      ASSERT_LT(x.train, c.descriptors.rows) << "view " << k;
    }
    EXPECT_EQ(r.correspondences.origin.size(), r.correspondences.candidate.size()) << "view " << k;
  }
}

TYPED_TEST_P(WindowMatcherConformance, MostMatchesAreTrue) {
  auto m = TestFixture::make();
  const auto views = ifs::testing::matcher_stream<TypeParam>();
  ifs::testing::observe_all(m, views);
  const double min_fraction = IFS_TESTING_SETUP_VALUE(TypeParam, min_true_fraction, 0.5);
  const std::size_t min_matches = IFS_TESTING_SETUP_VALUE(TypeParam, min_matches, std::size_t(10));
  for (std::size_t k : TestFixture::kCandidates) {
    const ifs::testing::MatchOutcome r = ifs::testing::match_once(m, *views[0].features, *views[k].features);
    std::size_t n = 0, good = 0;
    if (r.descriptor) {
      for (const ifs::Match& x : r.matches) {
        ++n;
        const std::size_t a = views[0].ids[std::size_t(x.query)], b = views[k].ids[std::size_t(x.train)];
        good += a == b && a != std::numeric_limits<std::size_t>::max();
      }
    } else {
      const ifs::Pose T = views[0].T_world_camera.inverse() * views[k].T_world_camera;  // T_origin_candidate
      for (std::size_t i = 0; i < r.correspondences.size(); ++i, ++n)
        good += (r.correspondences.origin[i] - T * r.correspondences.candidate[i]).norm() < 0.02;
    }
    EXPECT_GE(n, min_matches) << "view " << k << ": too few matches";
    EXPECT_GE(double(good), min_fraction * double(n)) << "view " << k << ": " << good << " of " << n << " matches true";
  }
}

TYPED_TEST_P(WindowMatcherConformance, SameFramesSameResult) {
  auto m = TestFixture::make();
  auto other = TestFixture::make();
  const auto views = ifs::testing::matcher_stream<TypeParam>();
  ifs::testing::observe_all(m, views);
  ifs::testing::observe_all(other, views);
  for (std::size_t k : TestFixture::kCandidates) {
    const auto& o = *views[0].features;
    const auto& c = *views[k].features;
    const ifs::testing::MatchOutcome a = ifs::testing::match_once(m, o, c);
    EXPECT_TRUE(ifs::testing::same_outcome(a, ifs::testing::match_once(m, o, c))) << "view " << k << ", asked again";
    EXPECT_TRUE(ifs::testing::same_outcome(a, ifs::testing::match_once(other, o, c))) << "view " << k << ", another matcher";
  }
}

TYPED_TEST_P(WindowMatcherConformance, NoFeaturesNoMatches) {
  using F = typename TestFixture::Features;
  auto m = TestFixture::make();
  const auto views = ifs::testing::matcher_stream<TypeParam>();
  const F none = [&] {
    F f{};
    f.descriptors.kind = views[0].features->descriptors.kind;  // the kind of the stream's, with no rows
    f.frame_index = 100;
    return f;
  }();
  const auto& full = *views[0].features;
  for (const auto& [o, c, what] : {std::make_tuple(&none, &none, "two frames"), std::make_tuple(&full, &none, "the candidate"),
                                   std::make_tuple(&none, &full, "the origin")}) {
    ifs::testing::MatchOutcome r;
    EXPECT_NO_THROW(r = ifs::testing::match_once(m, *o, *c)) << "no features in " << what;
    EXPECT_TRUE(r.matches.empty() && r.correspondences.size() == 0) << "matches with no features in " << what;
  }
}

REGISTER_TYPED_TEST_SUITE_P(WindowMatcherConformance, MatchesIndexRowsThatExist, MostMatchesAreTrue, SameFramesSameResult,
                            NoFeaturesNoMatches);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(WindowMatcherConformance);
