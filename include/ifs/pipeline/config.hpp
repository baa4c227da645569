// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// PipelineConfig: every option of `ifs run` in one struct, its defaults in one place.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include <ifs/core/error.hpp>
#include <ifs/core/feature_settings.hpp>
#include <ifs/mapping/backend_settings.hpp>
#include <ifs/pipeline/records.hpp>
#include <ifs/pipeline/selectors.hpp>
#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/registration/dense.hpp>
#include <ifs/registration/point_cloud.hpp>
#include <ifs/registration/ransac.hpp>

namespace ifs {

/// How the input is read and decorated (odometry/odometry.hpp's open_input).
struct SourceConfig {
  std::size_t first = 0;                ///< first frame used (0-based position in the sequence)
  std::optional<std::size_t> last;      ///< last frame used (inclusive)
  std::size_t stride = 1;               ///< every k-th frame (>= 1)
  std::optional<double> min_depth_m;    ///< depth nearer than this is dropped
  std::optional<double> max_depth_m;    ///< depth farther than this is dropped
  std::optional<double> fps;            ///< frame rate of folders without timestamps
  std::string intrinsics;               ///< "fx,fy,cx,cy", a TUM camera (fr1|fr2|fr3) or a file; "" the data set's own
  std::optional<double> depth_scale;    ///< raw depth units per metre
  std::string color_intrinsics;         ///< "fx,fy,cx,cy" of an unregistered colour camera, or "registered"
  std::optional<std::string> gait_blur; ///< set: synthetic gait blur; "" the defaults or "FREQ_HZ,MAX_BLUR_PX"
  std::string depth_filter = "none";    ///< none | median[:K] | bilateral[:D,SIGMA_DEPTH_M,SIGMA_SPACE_PX] (opencv/depth_filters.hpp)
};

/// Every option of a run: make_pipeline(config) composes the pipeline it describes and
/// run_odometry runs it; config_to_json writes it as run.json's parameters block.
struct PipelineConfig {
  // The selector (registry names: ifs, consecutive, stride, manual, sharpness).
  std::string selector = "ifs";
  std::size_t window = PipelineSettings{}.window_size;  ///< N: frames after the origin it may be registered to
  std::size_t selector_stride = 5;                      ///< k of `stride`
  std::string keyframes_file;                           ///< frame indices for `manual`
  double sharpness_level = 1.0;                         ///< factor on the window's mean sharpness (`sharpness`)
  VerifySettings verify;                                ///< IFS verification
  bool backtrack = PipelineSettings{}.backtrack;
  // Features and matching.
  std::string features = "orb";  ///< orb | sift | akaze | brisk | surf (where OpenCV has it)
  int max_features = FeatureSettings{}.max_features;
  float max_depth_step = FeatureSettings{}.max_depth_step;
  int orb_fast_threshold = FeatureSettings{}.orb_fast_threshold;
  std::string orb_detector = orb_detector_name(FeatureSettings{}.orb_detector);  ///< grid | opencv
  int orb_fast_min_threshold = FeatureSettings{}.orb_fast_min_threshold;
  std::string matcher = "bf";    ///< bf | flann
  float ratio = MatcherSettings{}.ratio;
  bool mutual = MatcherSettings{}.mutual;
  std::string correspondence = "descriptors";  ///< descriptors | klt
  std::string klt_mode = "chain";              ///< chain | direct
  // Registration (registry names: ransac, icp, plane-icp, gicp, hybrid).
  std::string estimator = "auto";
  std::string dense = "gicp";  ///< the hybrid's refinement: icp | plane-icp | gicp
  int dense_points = CloudSettings{}.max_points;
  /// `auto`: information-matrix eigenvalue (per pair) below which a direction counts as
  /// unobserved. 0.02, not 0.005: the normals of depth 3 m away are noisy enough to give a
  /// plain corridor's axis an eigenvalue of 0.005-0.02, and point-to-plane ICP then slid a
  /// 2 m step to zero along it (tune hallways; see README).
  double degenerate_eigenvalue = 0.02;
  /// `auto`: up to this many unobserved directions are not a failure of point-to-plane ICP; they
  /// keep the features' or the prediction's motion. 3, not 2: with doubled depth noise (the
  /// hallway's noisy variant) the dense fallback found three directions unobserved on every
  /// frame of a window and broke tracking; chosen on the tune hallways (2 and 3 tried), see README.
  int max_unobserved_dof = 3;
  /// The most max_unobserved_dof may be (six would leave ICP nothing to fit), here and in the CLI.
  static constexpr int kMaxUnobservedDofLimit = 5;
  /// `auto`: keyframe steps with fewer RANSAC inliers than this are refined by ICP (0: none).
  int refine_below_inliers = RefineGate{}.refine_below_inliers;
  /// `auto`: ICP's refinement replaces RANSAC's pose beyond the agreement bounds where it leaves
  /// at most this many directions unobserved (RefineGate::override_max_dof; -1: never).
  int dense_override_dof = RefineGate{}.override_max_dof;
  static constexpr int kDenseOverrideDofMin = -1, kDenseOverrideDofMax = 6;  ///< its range, here and in the CLI
  GuidedSettings guided;                               ///< motion-aware matching
  bool dense_fallback = PipelineSettings{}.dense_fallback;
  double ransac_threshold_m = RansacSettings{}.inlier_threshold_m;
  int ransac_iterations = RansacSettings{}.max_iterations;
  int min_inliers = RansacSettings{}.min_inliers;
  /// Kinect depth-noise weights wherever a registration fits: RANSAC's least-squares refit
  /// and the dense estimators (icp, plane-icp, gicp, the hybrid's and auto's refinement),
  /// all with the one DepthNoiseModel (RansacSettings::depth_weighted_refit,
  /// IcpSettings::depth_weighted).
  bool depth_weighted = RansacSettings{}.depth_weighted_refit;
  double robust_scale_m = RansacSettings{}.robust_scale_m;
  bool ransac_prerejection = RansacSettings{}.prerejection;  ///< RansacSettings::prerejection
  /// RANSAC results whose inliers determine the candidate's position worse than this one-sigma
  /// bound [m] are invalid (RansacSettings::max_translation_sigma_m; 0: off). 0.05 was chosen
  /// on the tune hallways (0.03-0.08 tried) and left 7-Scenes unchanged; see README.
  double max_sigma_m = 0.05;
  /// Registrations turning faster than this [deg/s] are invalid
  /// (PipelineSettings::max_rotation_rate_dps; 0: off).
  double max_rotation_rate_dps = PipelineSettings{}.max_rotation_rate_dps;
  /// Feature registrations placing the camera further than motion_gate_m + motion_gate_fraction
  /// x the predicted travel from the track's velocity are invalid
  /// (PipelineSettings::motion_gate_m; 0: off).
  double motion_gate_m = PipelineSettings{}.motion_gate_m;
  double motion_gate_fraction = PipelineSettings{}.motion_gate_fraction;
  /// The mapping back-end (mapping/keyframe_graph.hpp): local edges, loop closure, re-joining
  /// of broken segments and pose-graph optimisation. `backend.loops`, `backend.rejoin` and
  /// `backend.optimize` false together: odometry alone.
  BackendSettings backend;
  bool backend_enabled() const { return backend.loops || backend.rejoin || backend.optimize || backend.local_edges > 0; }
  // Outputs.
  bool map = true;        ///< build a model of the scene from the keyframes (false: none)
  /// The model: "mesh" (a TSDF of the keyframes at their final poses, marching cubes to a
  /// coloured triangle mesh: mesh.ply) or "cloud" (a voxel point cloud: map.ply).
  std::string model = "mesh";
  double voxel_m = 0.02;  ///< the cloud's voxel size
  /// The mesh's TSDF voxel and truncation [m]; 0: chosen from the keyframes' depth range
  /// (TsdfSettings::for_depth_range over their 2nd-98th percentile depths, voxel at least
  /// mesh_min_voxel_m).
  double mesh_voxel_m = 0.0;
  double mesh_truncation_m = 0.0;
  double mesh_min_voxel_m = 0.02;
  /// Every k-th pixel (in u and v) of the keyframes is kept for a model made at the final poses
  /// (model_frame in mapping/mesh_settings.hpp). 2: a quarter of the pixels' memory, and at
  /// 4 m one kept pixel of a 640x480 Kinect frame spans 1.5 cm, under the 2 cm voxel.
  int mesh_pixel_step = 2;
  bool full_matrix = false;  ///< also register every frame to each of the N before it (matrix.csv)
  /// Threads a run may use (0: all cores). With more than one, the back-end works on its own
  /// thread beside the front-end and the mesh is integrated on all of them; the output is the
  /// same for any value (the back-end takes the keyframes in order and the front-end never
  /// waits on its results).
  unsigned threads = 0;
  // The input.
  SourceConfig source;

  /// The pipeline's own settings.
  PipelineSettings pipeline_settings() const {
    PipelineSettings ps;
    ps.window_size = window;
    ps.keep_keyframe_pixels = map;  // either model needs them
    ps.backtrack = backtrack;
    ps.guided = guided;
    ps.dense_fallback = dense_fallback;
    ps.max_rotation_rate_dps = max_rotation_rate_dps;
    ps.motion_gate_m = motion_gate_m;
    ps.motion_gate_fraction = motion_gate_fraction;
    return ps;
  }
  /// RANSAC's settings.
  RansacSettings ransac_settings() const {
    RansacSettings rs;
    rs.inlier_threshold_m = ransac_threshold_m;
    rs.max_iterations = ransac_iterations;
    rs.min_inliers = min_inliers;
    rs.depth_weighted_refit = depth_weighted;
    rs.robust_scale_m = robust_scale_m;
    rs.max_translation_sigma_m = max_sigma_m;
    rs.prerejection = ransac_prerejection;
    return rs;
  }
  /// The matcher's settings.
  MatcherSettings matcher_settings() const {
    MatcherSettings ms;
    ms.ratio = ratio;
    ms.mutual = mutual;
    return ms;
  }
  /// The feature extractor's settings (the type is parsed by the OpenCV adaptor). Throws
  /// InvalidArgument for an unknown orb_detector.
  FeatureSettings feature_settings() const {
    FeatureSettings fs;
    fs.max_features = max_features;
    fs.max_depth_step = max_depth_step;
    fs.orb_fast_threshold = orb_fast_threshold;
    fs.orb_detector = parse_orb_detector(orb_detector);
    fs.orb_fast_min_threshold = orb_fast_min_threshold;
    return fs;
  }
};

/// The presets `ifs run --preset NAME` starts from (options given with it override):
///   "default"  the library's defaults (PipelineConfig{}).
///   "paper"    the configuration the papers' rows were measured with before the robust defaults
///              (ifs 0.1): OpenCV's ORB detector, RANSAC alone (no dense refinement or fallback),
///              no guided matching, no check of how well the inliers determine the motion nor of
///              the rotation rate, and no back-end (odometry alone; the plans name the
///              loop-closing rows' options themselves). Plans that reproduce the papers' tables name it, so their
///              rows do not move when the defaults change.
/// Throws InvalidArgument naming the presets for any other name.
inline PipelineConfig apply_preset(PipelineConfig c, const std::string& name) {
  if (name == "default") {
    const SourceConfig source = c.source;
    c = PipelineConfig{};
    c.source = source;
    return c;
  }
  if (name == "paper") {
    c.orb_detector = orb_detector_name(OrbDetector::kOpenCv);
    c.orb_fast_threshold = 20;
    c.estimator = "ransac";
    c.guided.enabled = false;
    c.dense_fallback = false;
    c.max_sigma_m = 0.0;
    c.ransac_prerejection = false;
    c.max_rotation_rate_dps = 0.0;
    c.motion_gate_m = 0.0;
    c.dense_override_dof = -1;
    c.backend.loops = c.backend.rejoin = c.backend.optimize = false;
    c.backend.local_edges = 0;
    return c;
  }
  throw InvalidArgument("--preset '" + name + "': expected default or paper");
}

}  // namespace ifs
