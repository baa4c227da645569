// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// What `ifs run` does, as a library: open an input, compose the pipeline a PipelineConfig describes, run it.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ifs/core/camera.hpp>
#include <ifs/core/trajectory.hpp>
#include <ifs/mapping/keyframe_graph.hpp>
#include <ifs/mapping/pose_graph.hpp>
#include <ifs/mapping/tsdf.hpp>
#include <ifs/pipeline/any.hpp>
#include <ifs/pipeline/config.hpp>
#include <ifs/pipeline/frame_poses.hpp>
#include <ifs/pipeline/frame_source.hpp>
#include <ifs/pipeline/point_map.hpp>
#include <ifs/pipeline/records.hpp>

namespace ifs {

/// Opens `input` (an .oni recording, or a 7-Scenes / TUM / pose-list folder recognised by its
/// contents) with the decorators `source` asks for (range, gait blur, depth filter, depth range).
/// Throws InputError naming the input when it is of no known kind, InvalidArgument for bad options.
std::unique_ptr<FrameSource> open_input(const std::string& input, const SourceConfig& source);

/// The pipeline `config` describes, composed from the registries (odometry/registry.hpp).
/// Throws InvalidArgument naming the option for a bad value (an unknown selector, estimator,
/// matcher, feature type...) and InputError for an unreadable keyframe list.
RuntimePipeline make_pipeline(const PipelineConfig& config);

/// What a long run tells its caller while it goes (the library never prints).
struct OdometryCallbacks {
  /// After each frame: frames read so far, and the source's size when known.
  std::function<void(std::size_t done, std::optional<std::size_t> total)> progress;
  /// Each step's output as it becomes final (keyframes still carry their pixels when the config maps).
  std::function<void(const StepOutput&)> step;
};

/// What the mapping back-end did (config.backend_enabled()).
struct BackendRun {
  Trajectory odometry;                     ///< the front-end's keyframe poses, before the back-end
  PoseGraph graph;                         ///< optimised
  std::vector<LoopCandidate> candidates;   ///< every loop and join candidate (loops.csv)
  std::vector<int> piece_of_keyframe;      ///< the piece of each keyframe (connected after re-joining)
  std::size_t pieces = 0;
  std::size_t optimizations = 0;
  bool optimizer_available = false;        ///< built with ifs::ceres
  double seconds = 0.0;                    ///< the back-end's own time (registrations and optimisation)
  std::size_t graph_bytes = 0;             ///< nodes, edges, appearance index
  std::size_t keyframe_bytes = 0;          ///< the keyframes' features and clouds the graph keeps

  /// What became of the candidates and what the graph holds (run.json's backend counts).
  struct Counts {
    std::size_t loop_candidates = 0;
    std::size_t loops_accepted = 0;  ///< kept loop edges: accepted, not removed, not joins
    std::size_t loops_removed = 0;   ///< accepted, then removed by the consistency check
    std::size_t joins = 0;           ///< kept joins of broken segments
    std::size_t local_edges = 0;
  };
  Counts counts() const {
    Counts c;
    for (const LoopCandidate& l : candidates) {
      ++c.loop_candidates;
      c.loops_accepted += l.accepted && !l.removed && !l.join ? 1 : 0;
      c.loops_removed += l.removed ? 1 : 0;
      c.joins += l.accepted && !l.removed && l.join ? 1 : 0;
    }
    for (const PoseGraphEdge& e : graph.edges) c.local_edges += e.kind == EdgeKind::kLocal ? 1 : 0;
    return c;
  }
  /// The features and cloud kept per keyframe, on average [bytes].
  std::size_t bytes_per_keyframe() const { return graph.nodes.empty() ? 0 : keyframe_bytes / graph.nodes.size(); }
};

/// Everything a run produced.
struct OdometryRun {
  Trajectory trajectory;                   ///< keyframe poses T_world_camera (after the back-end, when it ran)
  std::vector<KeyframeEvent> keyframes;    ///< without pixels
  std::vector<FrameRecord> frames;         ///< in the order they left the pipeline (placement set)
  /// A pose for every frame place_frames could place (frames.tum), at the keyframes' final poses.
  Trajectory frame_trajectory;
  std::vector<WindowRecord> windows;
  std::vector<TrackingBreak> breaks;
  std::vector<std::array<int, 3>> matrix;  ///< config.full_matrix: from, to, inliers
  std::optional<VoxelMap> map;             ///< config.map, model "cloud": the fused keyframes
  std::optional<TriangleMesh> mesh;        ///< config.map, model "mesh"
  struct MeshStats {
    double voxel_m = 0.0, truncation_m = 0.0;
    std::size_t blocks = 0, memory_bytes = 0, keyframes = 0;
    double integrate_s = 0.0, extract_s = 0.0;
  };
  std::optional<MeshStats> mesh_stats;
  std::optional<BackendRun> backend;       ///< config.backend_enabled()
  StageTimes stages;
  double decode_s = 0.0;                   ///< reading and decoding frames
  double total_s = 0.0;
  std::size_t frames_read = 0;
  /// Of the first frame read: the depth camera's, and the colour camera's where colour is not
  /// registered to depth (invalid otherwise). What the run assumed, default or given.
  PinholeIntrinsics depth_intrinsics, color_intrinsics;
};

/// Runs the pipeline of `config` over every frame of `source`.
OdometryRun run_odometry(FrameSource& source, const PipelineConfig& config, const OdometryCallbacks& callbacks = {});

/// `config` as a JSON object (run.json's parameters block): every option, by its config name.
std::string config_to_json(const PipelineConfig& config);

}  // namespace ifs
