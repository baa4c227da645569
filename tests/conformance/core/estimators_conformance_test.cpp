// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The built-in RigidEstimators enrolled in RigidEstimatorConformance (ifs/testing/rigid_estimator.hpp).
#include <memory>

#include <ifs/pipeline/any.hpp>
#include <ifs/registration/dense.hpp>
#include <ifs/registration/icp.hpp>
#include <ifs/registration/ransac.hpp>
#include <ifs/testing/rigid_estimator.hpp>

namespace {

/// DenseEstimator<Dense> in one mode (the features: FrameData with the frame's cloud, the
/// suite's default for an estimator with `dense.make_cloud`).
template <class Dense, ifs::DenseMode Mode>
struct DenseIn {
  using policy_type = ifs::DenseEstimator<Dense>;
  static policy_type make() {
    policy_type e;
    e.mode = Mode;
    return e;
  }
};
template <class Dense> using Hybrid = DenseIn<Dense, ifs::DenseMode::kHybrid>;
template <class Dense> using DenseOnly = DenseIn<Dense, ifs::DenseMode::kDenseOnly>;

struct AnyRansac {
  using policy_type = ifs::AnyRigidEstimator;
  static ifs::AnyRigidEstimator make() { return ifs::AnyRigidEstimator(ifs::RansacSvdEstimator{}); }
};
/// AnyRigidEstimator over a dense estimator: the suite cannot see the wrapped `dense`, so the
/// setup says how a view becomes FrameData (as WithDenseCloud<..., GeneralizedIcp> would).
struct AnyHybridGicp {
  using policy_type = ifs::AnyRigidEstimator;
  static ifs::AnyRigidEstimator make() { return ifs::AnyRigidEstimator(Hybrid<ifs::GeneralizedIcp>::make()); }
  static ifs::FrameData features(const ifs::AnyRigidEstimator&, const ifs::Frame& view, const ifs::FrameFeatures& base) {
    ifs::FrameData d(base);
    d.cloud = std::make_shared<const ifs::PreparedCloud>(ifs::GeneralizedIcp{}.make_cloud(view));
    return d;
  }
};

}  // namespace

INSTANTIATE_TYPED_TEST_SUITE_P(Ransac, RigidEstimatorConformance, ::testing::Types<ifs::RansacSvdEstimator>);
using DenseHybridRigidEstimatorTypes = ::testing::Types<Hybrid<ifs::IcpPointToPoint>, Hybrid<ifs::IcpPointToPlane>,
                                                Hybrid<ifs::GeneralizedIcp>>;
INSTANTIATE_TYPED_TEST_SUITE_P(DenseHybrid, RigidEstimatorConformance, DenseHybridRigidEstimatorTypes);
using DenseOnlyRigidEstimatorTypes = ::testing::Types<DenseOnly<ifs::IcpPointToPoint>, DenseOnly<ifs::IcpPointToPlane>,
                                                DenseOnly<ifs::GeneralizedIcp>>;
INSTANTIATE_TYPED_TEST_SUITE_P(DenseOnly, RigidEstimatorConformance, DenseOnlyRigidEstimatorTypes);
using AnyRigidEstimatorTypes = ::testing::Types<AnyRansac, AnyHybridGicp>;
INSTANTIATE_TYPED_TEST_SUITE_P(Any, RigidEstimatorConformance, AnyRigidEstimatorTypes);
