// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The Eigen-only WindowMatchers and FeatureStores enrolled in their conformance suites.
#include <ifs/pipeline/any.hpp>
#include <ifs/pipeline/feature_store.hpp>
#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/registration/dense.hpp>
#include <ifs/testing/feature_store.hpp>
#include <ifs/testing/synthetic.hpp>
#include <ifs/testing/window_matcher.hpp>

namespace {

struct BruteForceFloat {
  using policy_type = ifs::BruteForceMatcher;
  static ifs::BruteForceMatcher make() { return {}; }
  static constexpr ifs::Descriptors::Kind descriptor_kind = ifs::Descriptors::Kind::kFloat;
};
struct BruteForceMutual {
  using policy_type = ifs::BruteForceMatcher;
  static ifs::BruteForceMatcher make() {
    ifs::MatcherSettings s;
    s.mutual = true;
    return ifs::BruteForceMatcher(s);
  }
};
struct AnyBruteForce {
  using policy_type = ifs::AnyWindowMatcher;
  static ifs::AnyWindowMatcher make() { return ifs::AnyWindowMatcher(ifs::BruteForceMatcher{}); }
};

using GridStore = ifs::WindowFeatureStore<ifs::testing::GridExtractor>;
using GridDenseStore = ifs::WindowFeatureStore<ifs::WithDenseCloud<ifs::testing::GridExtractor, ifs::IcpPointToPlane>>;
struct AnyGridStore {
  using policy_type = ifs::AnyFeatureStore;
  static ifs::AnyFeatureStore make() { return ifs::AnyFeatureStore(GridDenseStore{}); }
};

}  // namespace

using BruteForceWindowMatcherTypes = ::testing::Types<ifs::BruteForceMatcher, BruteForceFloat, BruteForceMutual>;
INSTANTIATE_TYPED_TEST_SUITE_P(BruteForce, WindowMatcherConformance, BruteForceWindowMatcherTypes);
INSTANTIATE_TYPED_TEST_SUITE_P(Any, WindowMatcherConformance, ::testing::Types<AnyBruteForce>);
using WindowFeatureStoreTypes = ::testing::Types<GridStore, GridDenseStore>;
INSTANTIATE_TYPED_TEST_SUITE_P(Window, FeatureStoreConformance, WindowFeatureStoreTypes);
INSTANTIATE_TYPED_TEST_SUITE_P(Any, FeatureStoreConformance, ::testing::Types<AnyGridStore>);
