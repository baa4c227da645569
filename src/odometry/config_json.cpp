// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// config_to_json: a PipelineConfig as run.json's parameters block.
#include <nlohmann/json.hpp>

#include <ifs/odometry/odometry.hpp>
#include <ifs/opencv/depth_filters.hpp>

namespace ifs {

namespace {
template <class T>
nlohmann::json or_null(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
}  // namespace

std::string config_to_json(const PipelineConfig& c) {
  const SourceConfig& s = c.source;
  const nlohmann::json j = {{"selector", c.selector},
                            {"window", c.window},
                            {"features", c.features},
                            {"max_features", c.max_features},
                            {"max_depth_step", c.max_depth_step},
                            {"orb_fast_threshold", c.orb_fast_threshold},
                            {"orb_detector", c.orb_detector},
                            {"orb_fast_min_threshold", c.orb_fast_min_threshold},
                            {"matcher", c.matcher},
                            {"ratio", c.ratio},
                            {"mutual", c.mutual},
                            {"ransac_threshold_m", c.ransac_threshold_m},
                            {"ransac_iterations", c.ransac_iterations},
                            {"min_inliers", c.min_inliers},
                            {"depth_weighted", c.depth_weighted},
                            {"robust_scale_m", c.robust_scale_m},
                            {"max_sigma_m", c.max_sigma_m},
                            {"ransac_prerejection", c.ransac_prerejection},
                            {"max_rotation_rate_dps", c.max_rotation_rate_dps},
                            {"motion_gate_m", c.motion_gate_m},
                            {"motion_gate_fraction", c.motion_gate_fraction},
                            {"selector_stride", c.selector_stride},
                            {"verify", c.verify.enabled},
                            {"verify_translation_m", c.verify.translation_m},
                            {"verify_rotation_deg", c.verify.rotation_deg},
                            {"verify_witnesses", c.verify.max_witnesses},
                            {"backtrack", c.backtrack},
                            {"keyframes_file", c.keyframes_file},
                            {"sharpness_level", c.sharpness_level},
                            {"first", s.first},
                            {"last", or_null(s.last)},
                            {"stride", s.stride},
                            {"gait_blur", or_null(s.gait_blur)},
                            {"min_depth_m", or_null(s.min_depth_m)},
                            {"max_depth_m", or_null(s.max_depth_m)},
                            {"depth_filter", depth_filter_spec(parse_depth_filter_spec(s.depth_filter))},
                            {"voxel_m", c.voxel_m},
                            {"map", c.map},
                            {"full_matrix", c.full_matrix},
                            {"threads", c.threads},
                            {"estimator", c.estimator},
                            {"correspondence", c.correspondence},
                            {"klt_mode", c.klt_mode},
                            {"dense", c.dense},
                            {"dense_points", c.dense_points},
                            {"degenerate_eigenvalue", c.degenerate_eigenvalue},
                            {"max_unobserved_dof", c.max_unobserved_dof},
                            {"refine_below_inliers", c.refine_below_inliers},
                            {"dense_override_dof", c.dense_override_dof},
                            {"guided", c.guided.enabled},
                            {"guided_trigger_inliers", c.guided.trigger_inliers},
                            {"guided_radius_m", c.guided.radius_m},
                            {"guided_radius_per_m", c.guided.radius_per_m},
                            {"dense_fallback", c.dense_fallback},
                            {"backend_loops", c.backend.loops},
                            {"backend_rejoin", c.backend.rejoin},
                            {"backend_optimize", c.backend.optimize},
                            {"backend_local_edges", c.backend.local_edges},
                            {"loop_every", c.backend.loop_every},
                            {"backend_optimize_every", c.backend.optimize_every},
                            {"loop_min_inliers", c.backend.verify.min_inliers},
                            {"loop_max_refine_deg", c.backend.verify.max_refine_deg},
                            {"backend_edge_floor_m", c.backend.edge_floor_m},
                            {"backend_edge_floor_deg", c.backend.edge_floor_deg},
                            {"model", c.map ? c.model : std::string("none")},
                            {"mesh_voxel_m", c.mesh_voxel_m},
                            {"mesh_pixel_step", c.mesh_pixel_step}};
  return j.dump();
}

}  // namespace ifs
