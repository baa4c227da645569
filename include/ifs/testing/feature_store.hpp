// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// FeatureStoreConformance: the FeatureStore contract (pipeline/contracts.hpp) checked on rendered synthetic frames.
//
//   INSTANTIATE_TYPED_TEST_SUITE_P(Mine, FeatureStoreConformance, ::testing::Types<MyStore>);
//
// Checked: a second add of a frame index returns what is kept (the same object), also for
// another Frame with that index; size() counts the frames kept; release() lets a frame's
// features go (nothing else holds them once the caller drops its pointer) and a later add
// extracts again; what add() returns stays alive while kept, though the caller drops it; the
// features keep FrameFeatures' invariant (as many keypoints and descriptor rows, when there are
// descriptors, as points); two stores built the same way give the same features of a frame.
//
// Optional setup hook (setup.hpp):
//   static Frame frame(std::size_t i);   frame i of the stream the store is fed (index and
//                                        timestamp increasing); default synthetic_frame(i)
#pragma once

#include <cstddef>
#include <memory>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/pipeline/contracts.hpp>
#include <ifs/testing/setup.hpp>
#include <ifs/testing/synthetic.hpp>

namespace ifs::testing {

/// Frame i of a synthetic stream: the room from synthetic_camera(i), index 10 + i at 30 Hz.
inline Frame synthetic_frame(std::size_t i) {
  return SyntheticScene().render(synthetic_camera(i), 10 + i, double(10 + i) / 30.0);
}

namespace detail {
template <class S> using frame_hook_t = decltype(S::frame(std::size_t{}));
}  // namespace detail

template <class P>
Frame store_frame(std::size_t i) {
  if constexpr (!std::is_same_v<traits::detected_t<detail::frame_hook_t, Setup<P>>, traits::detail::Nonesuch>)
    return Setup<P>::frame(i);
  else
    return synthetic_frame(i);
}

inline bool same_features(const FrameFeatures& a, const FrameFeatures& b) {
  return a.points == b.points && a.keypoints == b.keypoints && a.descriptors.rows == b.descriptors.rows &&
         a.descriptors.cols == b.descriptors.cols && a.descriptors.bytes == b.descriptors.bytes &&
         a.descriptors.floats == b.descriptors.floats;
}

}  // namespace ifs::testing

template <class P>
class FeatureStoreConformance : public ::testing::Test {
 public:
  using Policy = ifs::testing::policy_t<P>;
  static_assert(ifs::traits::check_feature_store<Policy>());
  using Features = ifs::traits::features_t<Policy>;
  static Policy make() { return ifs::testing::make<P>(); }
  static ifs::Frame frame(std::size_t i) { return ifs::testing::store_frame<P>(i); }
};
TYPED_TEST_SUITE_P(FeatureStoreConformance);

TYPED_TEST_P(FeatureStoreConformance, SecondAddReturnsWhatIsKept) {
  auto store = TestFixture::make();
  const ifs::Frame f = TestFixture::frame(0);
  const auto a = store.add(f);
  ASSERT_NE(a, nullptr);
  const auto b = store.add(f);
  EXPECT_EQ(a.get(), b.get()) << "a second add of the frame extracted again";
  const ifs::Frame same_index = TestFixture::frame(0);  // another Frame object, the same index
  EXPECT_EQ(store.add(same_index).get(), a.get());
  EXPECT_EQ(store.size(), 1u);
}

TYPED_TEST_P(FeatureStoreConformance, SizeCountsTheFramesKept) {
  auto store = TestFixture::make();
  EXPECT_EQ(store.size(), 0u);
  std::vector<ifs::Frame> frames;
  for (std::size_t i = 0; i < 4; ++i) {
    frames.push_back(TestFixture::frame(i));
    store.add(frames.back());
    EXPECT_EQ(store.size(), i + 1);
  }
  store.add(frames[2]);
  EXPECT_EQ(store.size(), 4u) << "a second add counted twice";
  store.release(frames[1].index);
  EXPECT_EQ(store.size(), 3u);
  store.release(frames[0].index);
  store.release(frames[3].index);
  EXPECT_EQ(store.size(), 1u);
  store.release(frames[2].index);
  EXPECT_EQ(store.size(), 0u);
}

TYPED_TEST_P(FeatureStoreConformance, ReleaseLetsTheFeaturesGo) {
  using F = typename TestFixture::Features;
  auto store = TestFixture::make();
  const ifs::Frame f = TestFixture::frame(1), g = TestFixture::frame(2);
  std::weak_ptr<const F> wf = store.add(f), wg = store.add(g);
  ASSERT_FALSE(wf.expired()) << "add() returned features the store does not keep";
  ASSERT_FALSE(wg.expired());
  const F copy = *wf.lock();
  store.release(f.index);
  EXPECT_TRUE(wf.expired()) << "release() kept the frame's features alive";
  EXPECT_FALSE(wg.expired()) << "release() of one frame let another go";
  EXPECT_EQ(store.size(), 1u);
  const auto again = store.add(f);
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(store.size(), 2u);
  EXPECT_TRUE(ifs::testing::same_features(*again, copy)) << "the frame extracted again gives other features";
}

TYPED_TEST_P(FeatureStoreConformance, FeaturesKeepTheInvariantAndAreReproducible) {
  auto a = TestFixture::make();
  auto b = TestFixture::make();
  std::size_t points = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const ifs::Frame f = TestFixture::frame(i);
    const auto x = a.add(f), y = b.add(f);
    ASSERT_NE(x, nullptr);
    ASSERT_NE(y, nullptr);
    EXPECT_EQ(x->keypoints.size(), x->points.size()) << "frame " << f.index;
    if (x->descriptors.rows != 0) {
      EXPECT_EQ(std::size_t(x->descriptors.rows), x->points.size()) << "frame " << f.index;
    }
    EXPECT_TRUE(ifs::testing::same_features(*x, *y)) << "frame " << f.index << ": two stores differ";
    points += x->points.size();
  }
  EXPECT_GT(points, 0u) << "no features in any of the textured frames";
}

REGISTER_TYPED_TEST_SUITE_P(FeatureStoreConformance, SecondAddReturnsWhatIsKept, SizeCountsTheFramesKept,
                            ReleaseLetsTheFeaturesGo, FeaturesKeepTheInvariantAndAreReproducible);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(FeatureStoreConformance);
