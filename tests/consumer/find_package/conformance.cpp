// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The consumer's own policies enrolled in the installed ifs::testing suites (run at build time, see CMakeLists.txt).
#include <cstddef>
#include <string>

#include <gtest/gtest.h>

#include <ifs/pipeline/window.hpp>
#include <ifs/registration/rigid.hpp>
#include <ifs/registration/rigid_result.hpp>
#include <ifs/testing/frame_selector.hpp>
#include <ifs/testing/rigid_estimator.hpp>

namespace consumer {

/// A selector of the consumer's own: the furthest frame of the window that registers.
struct FurthestValidSelector {
  std::string name() const { return "furthest-valid"; }
  ifs::Selection select(ifs::Window& w) const {
    ifs::Selection s;
    for (std::size_t i = w.size(); i-- > 0;)
      if (w.evaluate(i).valid) {
        s.chosen = i;
        s.rule = ifs::Selection::Rule::kNext;
        break;
      }
    return s;
  }
};

/// An estimator of the consumer's own: one least-squares fit of all pairs (no outlier rejection).
struct KabschEstimator {
  std::size_t min_pairs = 6;
  ifs::RigidResult estimate(const ifs::Correspondences& c) const {
    ifs::RigidResult r;
    r.method = "kabsch";
    r.correspondences = int(c.size());
    if (c.size() < min_pairs) {
      r.failure = "too few correspondences";
      return r;
    }
    const auto T = ifs::fit_rigid(c);
    if (!T) {
      r.failure = "degenerate correspondences";
      return r;
    }
    r.T_origin_candidate = *T;
    r.valid = true;
    r.inliers = int(c.size());
    return r;
  }
};
/// Not default constructible here: a setup struct says how to build it.
struct StrictKabsch {
  using policy_type = KabschEstimator;
  static KabschEstimator make() { return KabschEstimator{12}; }
};

}  // namespace consumer

INSTANTIATE_TYPED_TEST_SUITE_P(Consumer, FrameSelectorConformance, ::testing::Types<consumer::FurthestValidSelector>);
using ConsumerEstimators = ::testing::Types<consumer::KabschEstimator, consumer::StrictKabsch>;
INSTANTIATE_TYPED_TEST_SUITE_P(Consumer, RigidEstimatorConformance, ConsumerEstimators);

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
