// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The keyframe pose graph: nodes (keyframe poses) and edges (relative-pose measurements with
// their information), as the mapping back-end builds it and a pose-graph optimiser solves it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <ifs/core/pose.hpp>
#include <ifs/registration/rigid_result.hpp>

namespace ifs {

/// A keyframe in the graph.
struct PoseGraphNode {
  std::size_t frame_index = 0;
  double timestamp_s = 0.0;
  int segment = 0;                          ///< the tracking segment it was found in
  Pose T_world_camera = Pose::Identity();   ///< the current estimate
};

/// What an edge measured.
enum class EdgeKind {
  kOdometry,  ///< the keyframe's registration to its reference (the front-end's step)
  kLocal,     ///< a registration to one of the previous k keyframes
  kLoop,      ///< a verified loop closure
  kJoin,      ///< a verified registration joining a new segment to an earlier one
};
inline const char* edge_kind_name(EdgeKind k) {
  switch (k) {
    case EdgeKind::kOdometry: return "odometry";
    case EdgeKind::kLocal: return "local";
    case EdgeKind::kLoop: return "loop";
    case EdgeKind::kJoin: return "join";
  }
  return "?";
}

/// A relative-pose measurement between nodes `from` and `to` (indices into PoseGraph::nodes):
/// T_from_to maps points of `to`'s camera frame into `from`'s, so that ideally
/// T_world(from)^-1 * T_world(to) == T_from_to.
///
/// The information is that of the registration (RigidResult::information): a left
/// perturbation T_from_to' = exp(xi) T_from_to, xi = (omega, v), rotation first. The error of
/// an edge is xi = log(T_world(from)^-1 T_world(to) T_from_to^-1) and its cost xi^T I xi.
struct PoseGraphEdge {
  std::size_t from = 0;
  std::size_t to = 0;
  Pose T_from_to = Pose::Identity();
  Information6 information = Information6::Identity();
  EdgeKind kind = EdgeKind::kOdometry;
  bool active = true;   ///< false while the last optimisation's consistency check has it removed
};

struct PoseGraph {
  std::vector<PoseGraphNode> nodes;
  std::vector<PoseGraphEdge> edges;
};

}  // namespace ifs
