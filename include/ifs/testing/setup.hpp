// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// How a conformance suite gets its policy: ifs::testing::Setup<P>, the one customisation point of the ifs::testing suites.
//
// A type enrols in a suite with one line at namespace scope of a test file:
//
//   INSTANTIATE_TYPED_TEST_SUITE_P(MySelector, FrameSelectorConformance, ::testing::Types<MySelector>);
//
// The suites (FrameSelectorConformance, RigidEstimatorConformance, WindowMatcherConformance,
// FeatureStoreConformance, FrameSourceConformance, NeighbourIndexConformance) are declared in
// the global namespace, so the line works from any namespace. Several types: name the list
// first (`using Mine = ::testing::Types<A, B>;`), the macro splits on commas. Each type is
//   * the policy itself, built as `P{}` (Setup's primary template), or
//   * a setup struct naming it: `using policy_type = ...; static policy_type make();` plus any
//     of the suite's optional hooks (documented in each suite's header). A setup struct
//     enrols a policy that is not default constructible, or one policy in several
//     configurations (one struct per configuration), or
//   * a policy for which the user specialised `template <> struct ifs::testing::Setup<P>`
//     with the same members.
#pragma once

#include <type_traits>
#include <utility>

#include <ifs/pipeline/contracts.hpp>

namespace ifs::testing {

/// The default: P is the policy, default constructed. A setup struct (one with a nested
/// `policy_type`) is its own Setup.
template <class P, class = void>
struct Setup {
  using policy_type = P;
  static P make() { return P{}; }
};
template <class P>
struct Setup<P, std::void_t<typename P::policy_type>> : P {};

namespace detail {
template <class S> using policy_type_t = typename S::policy_type;
template <class S> using features_type_t = typename S::features_type;
}  // namespace detail

/// The policy a suite tests for type parameter P.
template <class P>
using policy_t = std::conditional_t<
    std::is_same_v<traits::detected_t<detail::policy_type_t, Setup<P>>, traits::detail::Nonesuch>, P,
    traits::detected_t<detail::policy_type_t, Setup<P>>>;

/// Setup<P>::features_type when the setup names one, else Default.
template <class P, class Default>
using features_or_t = std::conditional_t<
    std::is_same_v<traits::detected_t<detail::features_type_t, Setup<P>>, traits::detail::Nonesuch>, Default,
    traits::detected_t<detail::features_type_t, Setup<P>>>;

/// A fresh policy for P.
template <class P>
policy_t<P> make() {
  return Setup<P>::make();
}

/// The value of an optional setup hook `static constexpr T name`, or `fallback`.
#define IFS_TESTING_SETUP_VALUE(P, name, fallback)                                          \
  ([] {                                                                                     \
    if constexpr (::ifs::testing::detail::has_##name<::ifs::testing::Setup<P>>::value)      \
      return ::ifs::testing::Setup<P>::name;                                                \
    else                                                                                    \
      return fallback;                                                                      \
  }())
#define IFS_TESTING_DECLARE_HOOK(name)                                                      \
  template <class S, class = void>                                                          \
  struct has_##name : std::false_type {};                                                   \
  template <class S>                                                                        \
  struct has_##name<S, std::void_t<decltype(S::name)>> : std::true_type {};

namespace detail {
IFS_TESTING_DECLARE_HOOK(translation_tolerance_m)
IFS_TESTING_DECLARE_HOOK(rotation_tolerance_deg)
IFS_TESTING_DECLARE_HOOK(min_true_fraction)
IFS_TESTING_DECLARE_HOOK(min_matches)
IFS_TESTING_DECLARE_HOOK(descriptor_kind)
IFS_TESTING_DECLARE_HOOK(max_frames)
IFS_TESTING_DECLARE_HOOK(min_frames)
}  // namespace detail

}  // namespace ifs::testing
