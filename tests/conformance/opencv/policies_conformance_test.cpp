// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The OpenCV and FLANN matchers, the FeatureExtractor stores and custom_selector's own policies enrolled in their suites.
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/opencv/klt.hpp>
#include <ifs/pipeline/any.hpp>
#include <ifs/pipeline/feature_store.hpp>
#include <ifs/registration/dense.hpp>
#include <ifs/registration/icp.hpp>
#include <ifs/testing/feature_store.hpp>
#include <ifs/testing/frame_selector.hpp>
#include <ifs/testing/rigid_estimator.hpp>
#include <ifs/testing/window_matcher.hpp>
#ifdef IFS_TEST_HAVE_FLANN
#include <ifs/flann/flann_matcher.hpp>
#endif

#include "custom_policies.hpp"  // examples/: SharpestAwaySelector, RmseBoundEstimator, MotionBoundMatcher, CountingStore
#include "opencv/feature_fixtures.hpp"

namespace {

struct AnyKltChain {
  using policy_type = ifs::AnyWindowMatcher;
  static ifs::AnyWindowMatcher make() { return ifs::AnyWindowMatcher(ifs::KltChainMatcher{}); }
};

using OrbStore = ifs::WindowFeatureStore<ifs::FeatureExtractor>;
using DenseFeatureStore = ifs::WindowFeatureStore<ifs::WithDenseCloud<ifs::FeatureExtractor, ifs::GeneralizedIcp>>;
struct OrbStoreOnRealFrames {
  using policy_type = OrbStore;
  static OrbStore make() { return {}; }
  static ifs::Frame frame(std::size_t i) { return ifs::test::seven_scenes_frame(int(3 * i)); }
};
struct SiftDenseStoreKeepingFrames {
  using policy_type = DenseFeatureStore;
  static DenseFeatureStore make() {
    ifs::FeatureSettings s;
    s.type = ifs::FeatureType::kSift;
    s.max_features = 300;
    ifs::WithDenseCloud<ifs::FeatureExtractor, ifs::GeneralizedIcp> x{ifs::FeatureExtractor(s), {}, true};
    return DenseFeatureStore(std::move(x));
  }
};
struct AnyDenseFeatureStore {
  using policy_type = ifs::AnyFeatureStore;
  static ifs::AnyFeatureStore make() { return ifs::AnyFeatureStore(DenseFeatureStore{}); }
};

}  // namespace

// ---- matchers ----
using KltTypes = ::testing::Types<ifs::KltMatcher, ifs::KltChainMatcher, AnyKltChain>;
INSTANTIATE_TYPED_TEST_SUITE_P(Klt, WindowMatcherConformance, KltTypes);
#ifdef IFS_TEST_HAVE_FLANN
namespace {
struct FlannFloat {
  using policy_type = ifs::FlannMatcher;
  static ifs::FlannMatcher make() { return ifs::FlannMatcher(); }
  static constexpr ifs::Descriptors::Kind descriptor_kind = ifs::Descriptors::Kind::kFloat;
};
}  // namespace
using FlannTypes = ::testing::Types<ifs::FlannMatcher, FlannFloat>;
INSTANTIATE_TYPED_TEST_SUITE_P(Flann, WindowMatcherConformance, FlannTypes);
#endif

// ---- stores ----
using ExtractorStoreTypes = ::testing::Types<OrbStore, OrbStoreOnRealFrames, SiftDenseStoreKeepingFrames, AnyDenseFeatureStore>;
INSTANTIATE_TYPED_TEST_SUITE_P(Extractor, FeatureStoreConformance, ExtractorStoreTypes);

// ---- examples/custom_selector.cpp's policies ----
INSTANTIATE_TYPED_TEST_SUITE_P(Example, FrameSelectorConformance, ::testing::Types<SharpestAwaySelector>);
INSTANTIATE_TYPED_TEST_SUITE_P(Example, RigidEstimatorConformance, ::testing::Types<RmseBoundEstimator>);
INSTANTIATE_TYPED_TEST_SUITE_P(Example, WindowMatcherConformance, ::testing::Types<MotionBoundMatcher>);
INSTANTIATE_TYPED_TEST_SUITE_P(Example, FeatureStoreConformance, ::testing::Types<CountingStore>);
