// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The Eigen-only FrameSources (the harness's synthetic sequence, the decorators, gait blur) and NeighbourIndexes enrolled.
#include <memory>

#include <ifs/pipeline/decorators.hpp>
#include <ifs/sim/gait_blur.hpp>
#include <ifs/testing/frame_source.hpp>
#include <ifs/testing/neighbour_index.hpp>
#include <ifs/testing/synthetic.hpp>

namespace {

std::unique_ptr<ifs::FrameSource> synthetic(std::size_t n = 12) { return std::make_unique<ifs::testing::SyntheticSequence>(n); }

struct Synthetic {
  using policy_type = ifs::testing::SyntheticSequence;
  static ifs::testing::SyntheticSequence make() { return ifs::testing::SyntheticSequence(9); }
};
struct Range {
  using policy_type = ifs::RangeSource;
  static ifs::RangeSource make() { return ifs::RangeSource(synthetic(), {2, 9, 3}); }
};
struct RangePastTheEnd {
  using policy_type = std::unique_ptr<ifs::FrameSource>;
  static policy_type make() { return std::make_unique<ifs::RangeSource>(synthetic(5), ifs::RangeOptions{3, 100, 1}); }
  static constexpr std::size_t min_frames = 2;
};
struct DepthRange {
  using policy_type = ifs::DepthRangeSource;
  static ifs::DepthRangeSource make() { return ifs::DepthRangeSource(synthetic(6), 0.5, 2.5); }
};
struct GaitLinear {
  using policy_type = std::unique_ptr<ifs::FrameSource>;
  static policy_type make() { return std::make_unique<ifs::GaitBlurSource>(synthetic(6), ifs::GaitBlurSettings{}); }
};
struct GaitRoll {
  using policy_type = std::unique_ptr<ifs::FrameSource>;
  static policy_type make() {
    ifs::GaitBlurSettings s;
    s.kind = ifs::GaitBlurSettings::Kind::kRoll;
    s.max_blur_px = 12.0;
    return std::make_unique<ifs::GaitBlurSource>(synthetic(4), s);
  }
};

}  // namespace

INSTANTIATE_TYPED_TEST_SUITE_P(Synthetic, FrameSourceConformance, ::testing::Types<Synthetic>);
using DecoratorsFrameSourceTypes = ::testing::Types<Range, RangePastTheEnd, DepthRange>;
INSTANTIATE_TYPED_TEST_SUITE_P(Decorators, FrameSourceConformance, DecoratorsFrameSourceTypes);
using GaitBlurFrameSourceTypes = ::testing::Types<GaitLinear, GaitRoll>;
INSTANTIATE_TYPED_TEST_SUITE_P(GaitBlur, FrameSourceConformance, GaitBlurFrameSourceTypes);
// KdTree3 enrols in tests/core/neighbour_index_test.cpp; here the harness's own reference.
INSTANTIATE_TYPED_TEST_SUITE_P(Reference, NeighbourIndexConformance, ::testing::Types<ifs::testing::BruteForceNeighbours>);
