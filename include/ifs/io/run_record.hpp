// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// RunRecord: the files `ifs run` writes into its output folder, one schema, written and read here (ifs::io).
#pragma once

#include <cmath>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <ifs/core/camera.hpp>
#include <ifs/core/trajectory.hpp>
#include <ifs/mapping/pose_graph.hpp>
#include <ifs/pipeline/records.hpp>

namespace ifs {

/// The run.json "schema_version" this library writes and the newest it reads. A run.json
/// without the key (written before the schema) reads as version 0: the same files.
inline constexpr int kRunSchemaVersion = 3;  // 2: the back-end's files, keyframes.txt's piece; 3: frames.tum, frames.csv's pose

/// One line of keyframes.txt.
struct KeyframeRow {
  std::size_t frame_index = 0;
  double timestamp_s = 0.0;
  int segment = 0;
  int inliers = 0;             ///< to the reference keyframe; 0 at a segment start
  double rmse_m = 0.0;         ///< the registration's inlier RMSE
  /// "start" at a segment start, else the estimator path (RigidResult::method), with
  /// "+guided" when the matches were guided by the motion prediction and "/dofN" when N
  /// directions were unobserved (kept from the features or the prediction): "ransac+icp/dof1".
  std::string path = "start";
  std::optional<std::size_t> reference_frame_index;  ///< unset ("-") at a segment start
  /// The registration's one-sigma bound on the keyframe's position relative to its reference
  /// [m] (RigidResult::sigma; for a refined step, the features' own); unset ("-") where the
  /// estimator gives none (dense results) or at a segment start.
  std::optional<double> sigma_m;
  /// The piece (the keyframes connected in the back-end's graph, after re-joining) it belongs
  /// to; unset ("-") when no back-end ran: the segment is the piece then.
  std::optional<int> piece;
};

/// A keyframe event as its keyframes.txt line.
inline KeyframeRow keyframe_row(const KeyframeEvent& k) {
  KeyframeRow r;
  r.frame_index = k.frame.index;
  r.timestamp_s = k.frame.timestamp_s;
  r.segment = k.segment;
  r.inliers = k.segment_start ? 0 : k.registration.inliers;
  r.rmse_m = k.registration.inlier_rmse_m;
  if (!k.segment_start) {
    r.path = k.registration.method;
    if (k.registration.guided) r.path += "+guided";
    if (k.registration.degenerate_dof > 0) r.path += "/dof" + std::to_string(k.registration.degenerate_dof);
  }
  r.reference_frame_index = k.reference_frame_index;
  if (!k.segment_start && std::isfinite(k.registration.sigma.translation_m)) r.sigma_m = k.registration.sigma.translation_m;
  return r;
}

/// One row of loops.csv: a loop or join candidate of the back-end and what became of it.
struct LoopRow {
  std::size_t from = 0;  ///< the query keyframe's frame index
  std::size_t to = 0;    ///< the earlier keyframe's
  std::string source;    ///< proximity | appearance | rejoin-last | rejoin-appearance
  double score = 0.0;
  int inliers = 0;
  double overlap = -1.0;  ///< -1: no dense refinement
  bool accepted = false;
  bool join = false;
  bool removed = false;   ///< accepted, then removed by the last optimisation's consistency check
  std::string reason;     ///< why it was rejected ("" when accepted)
};

/// One row of matrix.csv (`ifs run --full-matrix`): frame `to` registered to frame `from`.
struct MatrixRow {
  int from = 0;
  int to = 0;
  int inliers = 0;
};

/// One segment of run.json: the frames its keyframes span.
struct SegmentSpan {
  int segment = 0;
  std::size_t first_frame = 0;  ///< frame index of its first keyframe
  std::size_t last_frame = 0;   ///< frame index of its last keyframe
  std::size_t keyframes = 0;
  std::size_t frames_spanned = 0;  ///< frames read from first_frame to last_frame
};

/// run.json's "counts".
struct RunCounts {
  std::size_t frames = 0;  ///< frames read
  std::size_t keyframes = 0;
  std::size_t segments = 0;
  std::size_t tracking_breaks = 0;
  std::size_t registrations = 0;
  std::size_t backtracks = 0;
  std::size_t windows = 0;
  std::size_t map_points = 0;
};

/// What run.json derives from the raw data (summarize_run).
struct RunSummary {
  RunCounts counts;
  std::vector<SegmentSpan> segments;      ///< by segment number
  double longest_segment_fraction = 0.0;  ///< frames_spanned of the longest segment / frames read
  double fps = 0.0;                       ///< frames read / total_s (0 when total_s is 0)
};

/// run.json's "ate": the keyframe trajectory against the ground truth (SE(3)-aligned).
struct AteSummary {
  double rmse_m = 0.0;
  double mean_m = 0.0;
  double median_m = 0.0;
  double max_m = 0.0;
  std::size_t pairs = 0;
  std::string alignment = "se3";
};

/// run.json's "backend": what the mapping back-end did.
struct BackendSummary {
  std::size_t loop_candidates = 0;
  std::size_t loops_accepted = 0;   ///< kept loop edges (accepted, not removed)
  std::size_t loops_removed = 0;    ///< by the optimiser's consistency check
  std::size_t joins = 0;            ///< segments re-joined
  std::size_t pieces = 0;           ///< connected pieces after re-joining
  std::size_t local_edges = 0;
  std::size_t optimizations = 0;
  bool optimizer = false;           ///< built with the pose-graph optimiser (ifs::ceres)
  double seconds = 0.0;             ///< the back-end's own time
  std::size_t bytes_per_keyframe = 0;  ///< features and cloud kept per keyframe, on average
  std::size_t graph_bytes = 0;
  std::optional<AteSummary> odometry_ate;  ///< odometry.tum against the ground truth
};

/// run.json's "model": the mesh model (mesh.ply) and what it cost.
struct ModelSummary {
  std::string kind = "mesh";
  double voxel_m = 0.0;
  double truncation_m = 0.0;
  std::size_t keyframes = 0;  ///< integrated
  std::size_t vertices = 0;
  std::size_t triangles = 0;
  std::size_t blocks = 0;
  std::size_t memory_bytes = 0;  ///< of the TSDF volume
  double integrate_s = 0.0;
  double extract_s = 0.0;
};

/// Everything one `ifs run` writes into its output folder but map.ply: trajectory.tum,
/// keyframes.txt, frames.csv, frames.tum, windows.csv, matrix.csv (with --full-matrix) and run.json.
/// A run fills the raw fields; write_run_record derives the rest (summarize_run).
struct RunRecord {
  // ---- raw: what the run fills in
  std::string input;                   ///< the INPUT argument
  std::string kind;                    ///< FrameSource::kind()
  std::string selector;                ///< --selector (named in trajectory.tum's header)
  std::string parameters_json = "{}";  ///< a JSON object: run.json's "parameters" (re-indented there)
  Trajectory trajectory;               ///< keyframe poses T_world_camera
  std::vector<KeyframeRow> keyframes;  ///< in keyframe order (keyframe_row of each event)
  std::vector<FrameRecord> frames;     ///< any order: frames.csv is sorted by frame index (read back without the references)
  /// frames.tum: a pose for every frame placed (place_frames; nullopt: no frames.tum, as in a
  /// folder of schema 2 or before).
  std::optional<Trajectory> frame_trajectory;
  std::vector<WindowRecord> windows;   ///< read back with `valid` empty and Check::tries 0 (not in the file)
  std::vector<TrackingBreak> breaks;
  std::optional<std::vector<MatrixRow>> matrix;  ///< --full-matrix (nullopt: no matrix.csv)
  std::size_t frames_read = 0;
  /// The cameras the run assumed (run.json "intrinsics"; the colour one invalid when colour is
  /// registered to depth); not read back.
  std::optional<PinholeIntrinsics> depth_intrinsics, color_intrinsics;
  std::vector<std::string> notes;  ///< the source's notes (FrameSource::notes); run.json "notes"; not read back
  std::size_t map_points = 0;  ///< 0 without a map
  StageTimes stages;           ///< stage times, registrations, backtracks
  double total_s = 0.0;
  double decode_s = 0.0;
  double peak_rss_mb = 0.0;
  std::optional<AteSummary> ate;              ///< set by evaluate_against_ground_truth when it aligns
  std::optional<double> ground_truth_path_m;  ///< set by evaluate_against_ground_truth
  // ---- the back-end, when it ran: odometry.tum, loops.csv, graph.g2o and run.json's "backend"
  std::optional<Trajectory> odometry;          ///< the front-end's keyframe poses
  std::optional<std::vector<LoopRow>> loops;
  std::optional<BackendSummary> backend;
  std::optional<PoseGraph> graph;              ///< written as graph.g2o; not read back
  std::optional<ModelSummary> model;           ///< the mesh model (mesh.ply is written by the caller)
  /// Files of the folder the caller wrote besides write_run_record's own (map.ply, mesh.ply):
  /// run.json's "files" lists them with the record's, and write_run_record clears the files of
  /// ifs's names (run_output_names) that neither wrote.
  std::vector<std::string> extra_files;
  /// As read: run.json's "files" (empty for a record from before the list).
  std::vector<std::string> files;

  // ---- derived: write_run_record writes summarize_run(record), whatever this holds;
  // read_run_record reads it from run.json as written.
  RunSummary summary;
  int schema_version = kRunSchemaVersion;  ///< as read (0: before the schema); written: kRunSchemaVersion
};

/// Every file name `ifs run` may write into its folder (trajectory.tum, ..., map.ply, mesh.ply,
/// run.json): the files write_run_record clears when this run did not write them, so that a
/// reused folder holds no output of an earlier, different run. Never other files.
const std::vector<std::string>& run_output_names();

/// Segments (frames each spans), counts, longest_segment_fraction and fps from the raw fields.
RunSummary summarize_run(const RunRecord& rec);

/// With a non-empty ground truth: ground_truth_path_m (over the time span of the frames read,
/// rec.frames, when there are any), and the ATE of the trajectory (TUM
/// association within 0.02 s, SE(3)) when at least 3 keyframes associate (and of the odometry,
/// backend->odometry_ate, when the record has both). Nothing otherwise.
void evaluate_against_ground_truth(RunRecord& rec, const Trajectory& gt);

/// The text write_run_record writes as run.json. Throws InvalidArgument when parameters_json
/// is not a JSON object.
std::string run_json_text(const RunRecord& rec);

/// Writes the record's files into `dir` (created when missing), each checked and flushed.
/// Throws InputError naming the folder or the file that cannot be written, InvalidArgument
/// for parameters_json that is not a JSON object.
void write_run_record(const std::string& dir, const RunRecord& rec);

/// Reads a run folder (matrix.csv only when it is there). Throws InputError naming the file
/// (and the line) for a missing or malformed file, and for a run.json schema_version newer
/// than kRunSchemaVersion.
RunRecord read_run_record(const std::string& dir);

}  // namespace ifs
