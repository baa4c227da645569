// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The README's "Extending ifs" selector and estimator, verbatim, through the conformance suites.
#include <cstddef>
#include <string>

#include <gtest/gtest.h>

#include <ifs/testing/all.hpp>

// ---- README: Extending ifs (keep identical) ----
#include <ifs/pipeline/window.hpp>

struct FurthestSolidSelector {
  int min_inliers = 40;
  std::string name() const { return "furthest-solid"; }
  ifs::Selection select(ifs::Window& w) const {
    ifs::Selection s;
    for (std::size_t pos = w.size(); pos-- > 0;) {
      const ifs::Evaluation& e = w.evaluate(pos);  // registers pos to the origin, memoised
      if (e.valid && e.inliers >= min_inliers) {
        s.chosen = pos;
        s.rule = ifs::Selection::Rule::kNext;
        return s;
      }
    }
    return s;  // nothing chosen: a tracking break
  }
};

#include <ifs/registration/ransac.hpp>

struct BoundedMotionRansac {
  ifs::RansacSvdEstimator ransac;
  double max_translation_m = 1.0;
  ifs::RigidResult estimate(const ifs::Correspondences& c) const {
    ifs::RigidResult r = ransac.estimate(c);
    if (r.valid && r.T_origin_candidate.translation().norm() > max_translation_m) {
      r.valid = false;
      r.failure = "motion above the bound";
    }
    return r;
  }
};
// ---- end of README ----

INSTANTIATE_TYPED_TEST_SUITE_P(ReadmeSelector, FrameSelectorConformance, ::testing::Types<FurthestSolidSelector>);
INSTANTIATE_TYPED_TEST_SUITE_P(ReadmeEstimator, RigidEstimatorConformance, ::testing::Types<BoundedMotionRansac>);
