// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Pose-graph optimisation with Ceres (target ifs::ceres): the node poses of a PoseGraph that best
// agree with its edges, a robust loss on loop and join edges, and a consistency check that
// deactivates the loop/join edges the solution still contradicts. This header includes no Ceres.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <ifs/mapping/pose_graph.hpp>
#include <ifs/mapping/pose_graph_error.hpp>

namespace ifs {

struct PoseGraphOptions {
  /// Levenberg-Marquardt iterations per solve (a graph is solved once, plus once per removal).
  int max_iterations = 100;
  /// Huber loss on kLoop and kJoin edges, in units of the whitened residual |L^T xi| (the square
  /// root of the edge's chi2): quadratic up to this, linear beyond. The default sqrt(22.46) keeps
  /// every edge the consistency check would accept in the quadratic region (the loss then
  /// changes nothing for an inlier-only graph) while an outlier's pull is bounded. Huber, not
  /// Cauchy: convex, so a correct loop far from the drifted odometry estimate is not trapped in
  /// a local minimum. <= 0 or infinite: no robust loss. kOdometry and kLocal edges are always
  /// plain least squares.
  double loop_loss_scale = 4.7392;
  /// After a solve, the active kLoop/kJoin edge with the largest chi2 = xi^T I xi above this is
  /// deactivated (active = false, its index appended to PoseGraphReport::removed_edges) and the
  /// graph solved again from the input poses; repeated up to max_removals times. The default
  /// is the 99.9% quantile of chi2 with 6 degrees of freedom, right when the information is the
  /// true inverse covariance. Registration information is often over-confident (the depth-noise
  /// model treats correlated points as independent): a correct loop's chi2 then exceeds the
  /// quantile by about the over-confidence factor k, so either divide the informations by k or
  /// multiply this by k. Infinite (or max_removals = 0): no consistency check.
  double consistency_chi2 = 22.46;
  /// The most edges the consistency check removes (each removal costs one more solve).
  int max_removals = 10;
  /// Hold the first node (lowest index) of each connected piece of the graph constant: the gauge.
  /// false: nothing is held and the solution may drift along the gauge freedom (Levenberg-
  /// Marquardt's damping keeps the solve well-posed); only for callers who anchor the graph
  /// otherwise.
  bool fix_first_node_of_each_piece = true;
};

struct PoseGraphReport {
  bool converged = false;    ///< the last solve stopped on a convergence tolerance
  int iterations = 0;        ///< Levenberg-Marquardt iterations, all solves together
  /// Ceres's cost, 0.5 * sum over the edges of rho(chi2) (rho the Huber loss on loop/join edges,
  /// the identity otherwise): initial_cost at the input poses over the edges active on entry,
  /// final_cost at the solution over the edges still active. Without a robust loss in effect,
  /// 2 * final_cost == the sum of edge_chi2 over the active edges.
  double initial_cost = 0.0;
  double final_cost = 0.0;
  std::vector<std::size_t> removed_edges;  ///< indices into PoseGraph::edges, in removal order
  double seconds = 0.0;                    ///< wall time of the whole call
  std::size_t pieces = 0;  ///< connected components over the active edges, single nodes included
  std::string message;     ///< what happened: solves, linear solver, skipped edges, Ceres's verdict
};

/// Optimises the node poses of `graph` in place (T_world_camera) so that they best agree with
/// its active edges: min over the poses of sum_e rho_e(xi_e^T I_e xi_e), xi_e the edge error of
/// pose_graph_error.hpp, whitened by a square root of the (symmetrised) information: its
/// Cholesky factor, or for a singular positive semi-definite one the root from its eigen-
/// decomposition with negative eigenvalues clamped to 0. Edges with zero information are left
/// out (the message says how many). Nodes that no edge touches keep their pose. Gauge: see
/// PoseGraphOptions::fix_first_node_of_each_piece. Then the consistency check (see
/// PoseGraphOptions::consistency_chi2) may deactivate loop/join edges. Each pose is a position and
/// a unit quaternion (Ceres's EigenQuaternionManifold); sparse normal Cholesky (SuiteSparse or
/// Eigen, dense Cholesky where Ceres has no sparse library); automatic differentiation;
/// single-threaded and deterministic (the same graph gives bit-identical poses).
/// Throws InvalidArgument, leaving the graph untouched, for an edge to a missing node, an edge
/// from a node to itself, a non-finite pose, measurement or information, or negative
/// max_iterations / max_removals.
PoseGraphReport optimize_pose_graph(PoseGraph& graph, const PoseGraphOptions& options = {});

/// optimize_pose_graph with the informations' over-confidence estimated from the graph itself:
/// a first solve with no consistency check and no robust loss; k = the median chi2 of its
/// kOdometry and kLocal edges at that solution over 5.35 (the median of chi2 with 6 degrees of
/// freedom), at least 1; then the solve of `options` from the input poses with
/// consistency_chi2 and loop_loss_scale^2 multiplied by k. A loop is then judged against how
/// well the graph's own registrations agree with each other, not against the depth-noise
/// model's optimism (on 7-Scenes the front-end's informations are over-confident by k ~ 10^3).
/// `k_out`, when given, receives k. Throws as optimize_pose_graph does.
PoseGraphReport optimize_pose_graph_calibrated(PoseGraph& graph, const PoseGraphOptions& options = {},
                                               double* k_out = nullptr);

}  // namespace ifs
