// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The built-in FrameSelectors enrolled in FrameSelectorConformance (ifs/testing/frame_selector.hpp).
#include <cstddef>

#include <ifs/pipeline/any.hpp>
#include <ifs/pipeline/selectors.hpp>
#include <ifs/testing/frame_selector.hpp>

namespace {

/// Every third frame index listed (the windows start after frames 100-150).
struct ManualEveryThird {
  using policy_type = ifs::ManualSelector;
  static ifs::ManualSelector make() {
    ifs::ManualSelector s;
    for (std::size_t i = 0; i < 400; i += 3) s.keyframes.insert(i);
    return s;
  }
};
struct IfsWithoutVerification {
  using policy_type = ifs::IfsSelector;
  static ifs::IfsSelector make() {
    ifs::IfsSelector s;
    s.verify.enabled = false;
    return s;
  }
};
struct StrideOne {
  using policy_type = ifs::StrideSelector;
  static ifs::StrideSelector make() { return ifs::StrideSelector{1}; }
};
struct AnyIfs {
  using policy_type = ifs::AnyFrameSelector;
  static ifs::AnyFrameSelector make() { return ifs::AnyFrameSelector(ifs::IfsSelector{}); }
};
struct AnyManual {
  using policy_type = ifs::AnyFrameSelector;
  static ifs::AnyFrameSelector make() { return ifs::AnyFrameSelector(ManualEveryThird::make()); }
};
struct AnyStride {
  using policy_type = ifs::AnyFrameSelector;
  static ifs::AnyFrameSelector make() { return ifs::AnyFrameSelector(ifs::StrideSelector{}); }
};

}  // namespace

using IfsFrameSelectorTypes = ::testing::Types<ifs::IfsSelector, IfsWithoutVerification>;
INSTANTIATE_TYPED_TEST_SUITE_P(Ifs, FrameSelectorConformance, IfsFrameSelectorTypes);
INSTANTIATE_TYPED_TEST_SUITE_P(Consecutive, FrameSelectorConformance, ::testing::Types<ifs::ConsecutiveSelector>);
using StrideFrameSelectorTypes = ::testing::Types<ifs::StrideSelector, StrideOne>;
INSTANTIATE_TYPED_TEST_SUITE_P(Stride, FrameSelectorConformance, StrideFrameSelectorTypes);
INSTANTIATE_TYPED_TEST_SUITE_P(Manual, FrameSelectorConformance, ::testing::Types<ManualEveryThird>);
INSTANTIATE_TYPED_TEST_SUITE_P(Sharpness, FrameSelectorConformance, ::testing::Types<ifs::SharpnessSelector>);
using AnyFrameSelectorTypes = ::testing::Types<AnyIfs, AnyManual, AnyStride>;
INSTANTIATE_TYPED_TEST_SUITE_P(Any, FrameSelectorConformance, AnyFrameSelectorTypes);
