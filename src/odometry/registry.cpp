// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The registries of built-in selectors and estimators: one line each.
#include <ifs/odometry/registry.hpp>

#include <string>

#include <ifs/core/error.hpp>
#include <ifs/io/keyframe_list.hpp>
#include <ifs/pipeline/selectors.hpp>
#include <ifs/registration/dense.hpp>
#include <ifs/registration/icp.hpp>
#include <ifs/registration/ransac.hpp>

namespace ifs {

namespace {

StrideSelector stride_selector(const PipelineConfig& c) {
  if (c.selector_stride == 0) throw InvalidArgument("--selector-stride must be at least 1");
  return StrideSelector{c.selector_stride};
}

ManualSelector manual_selector(const PipelineConfig& c) {
  if (c.keyframes_file.empty()) throw InvalidArgument("--selector manual needs --keyframes FILE (frame indices)");
  return ManualSelector{read_keyframe_list(c.keyframes_file)};
}

// `option value: expected lo to hi` unless lo <= value <= hi.
void require_in_range(const char* option, int value, int lo, int hi) {
  if (value < lo || value > hi)
    throw InvalidArgument(std::string(option) + " " + std::to_string(value) + ": expected " + std::to_string(lo) + " to " +
                          std::to_string(hi));
}

// A dense estimator (ICP from identity) or, as `hybrid`, RANSAC refined by it.
template <class Dense>
EstimatorParts dense_parts(const PipelineConfig& c, DenseMode mode) {
  Dense d;
  d.settings.cloud.max_points = c.dense_points;
  d.settings.depth_weighted = c.depth_weighted;
  EstimatorParts parts;
  DenseEstimator<Dense> e(d, RansacSvdEstimator(c.ransac_settings()), mode);
  // The hybrid refines the registrations the pipeline keeps (keyframe steps, the back-end's
  // edges), not every one the selector looks at; it needs clouds for those and for its dense
  // fallbacks only.
  e.defer_refinement = mode == DenseMode::kHybrid;
  parts.estimator = AnyRigidEstimator(std::move(e));
  parts.make_cloud = [d](const Frame& f) { return std::make_shared<const PreparedCloud>(d.make_cloud(f)); };
  parts.lazy_cloud = mode == DenseMode::kHybrid;
  return parts;
}

// `auto`: RANSAC on features for every window registration, the chosen step refined by
// point-to-plane ICP, dense alone from the motion prediction where features fail; up to
// PipelineConfig::max_unobserved_dof directions the geometry leaves unobserved (a corridor's
// axis) keep the features' or the prediction's motion.
EstimatorParts auto_parts(const PipelineConfig& c) {
  // The ranges the CLI checks too (PipelineConfig's limits).
  require_in_range("--max-unobserved-dof", c.max_unobserved_dof, 0, PipelineConfig::kMaxUnobservedDofLimit);
  require_in_range("--dense-override-dof", c.dense_override_dof, PipelineConfig::kDenseOverrideDofMin,
                   PipelineConfig::kDenseOverrideDofMax);
  IcpPointToPlane d;
  d.settings.cloud.max_points = c.dense_points;
  d.settings.max_degenerate_dof = c.max_unobserved_dof;
  d.settings.min_constraint_eigenvalue = c.degenerate_eigenvalue;
  d.settings.depth_weighted = c.depth_weighted;
  DenseEstimator<IcpPointToPlane> e(d, RansacSvdEstimator(c.ransac_settings()), DenseMode::kFeaturesFirst);
  e.gate.refine_below_inliers = c.refine_below_inliers;
  e.gate.override_max_dof = c.dense_override_dof;
  EstimatorParts parts;
  parts.estimator = AnyRigidEstimator(std::move(e));
  parts.make_cloud = [d](const Frame& f) { return std::make_shared<const PreparedCloud>(d.make_cloud(f)); };
  parts.lazy_cloud = true;  // clouds only for weak keyframe steps and dense fallbacks
  return parts;
}

EstimatorParts hybrid_parts(const PipelineConfig& c) {
  if (c.dense == "icp") return dense_parts<IcpPointToPoint>(c, DenseMode::kHybrid);
  if (c.dense == "plane-icp") return dense_parts<IcpPointToPlane>(c, DenseMode::kHybrid);
  if (c.dense == "gicp") return dense_parts<GeneralizedIcp>(c, DenseMode::kHybrid);
  throw InvalidArgument("--dense '" + c.dense + "': expected icp, plane-icp or gicp");
}

}  // namespace

const std::vector<SelectorEntry>& selector_registry() {
  static const std::vector<SelectorEntry> entries = {
      {"ifs", [](const PipelineConfig& c) { return AnyFrameSelector(IfsSelector{c.verify}); }},
      {"consecutive", [](const PipelineConfig&) { return AnyFrameSelector(ConsecutiveSelector{}); }},
      {"stride", [](const PipelineConfig& c) { return AnyFrameSelector(stride_selector(c)); }},
      {"manual", [](const PipelineConfig& c) { return AnyFrameSelector(manual_selector(c)); }},
      {"sharpness", [](const PipelineConfig& c) { return AnyFrameSelector(SharpnessSelector{c.sharpness_level}); }},
  };
  return entries;
}

const std::vector<EstimatorEntry>& estimator_registry() {
  static const std::vector<EstimatorEntry> entries = {
      {"auto", auto_parts},
      {"ransac", [](const PipelineConfig& c) { return EstimatorParts{AnyRigidEstimator(RansacSvdEstimator(c.ransac_settings())), {}}; }},
      {"icp", [](const PipelineConfig& c) { return dense_parts<IcpPointToPoint>(c, DenseMode::kDenseOnly); }},
      {"plane-icp", [](const PipelineConfig& c) { return dense_parts<IcpPointToPlane>(c, DenseMode::kDenseOnly); }},
      {"gicp", [](const PipelineConfig& c) { return dense_parts<GeneralizedIcp>(c, DenseMode::kDenseOnly); }},
      {"hybrid", hybrid_parts},
  };
  return entries;
}

}  // namespace ifs
