// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// optimize_pose_graph: one Ceres problem per solve, rebuilt from the input poses after each
// removal so that a graph minus its outliers is solved exactly as it would be without them.
#include <ifs/ceres/pose_graph_optimizer.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <ceres/ceres.h>

#include <ifs/core/error.hpp>

namespace ifs {

namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// The whitened residual r = W xi of one edge (W^T W = information), so that |r|^2 = chi2.
struct EdgeCost {
  EdgeCost(const Pose& T_from_to, const Matrix6& whitening)
      : q_from_to(pose_quaternion(T_from_to)), t_from_to(T_from_to.translation()), W(whitening) {}

  template <typename T>
  bool operator()(const T* t_from, const T* q_from, const T* t_to, const T* q_to, T* residual) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    using Quat = Eigen::Quaternion<T>;
    const Eigen::Matrix<T, 6, 1> xi = relative_pose_error<T>(
        Quat(Eigen::Map<const Quat>(q_from)), Vec3(Eigen::Map<const Vec3>(t_from)), Quat(Eigen::Map<const Quat>(q_to)),
        Vec3(Eigen::Map<const Vec3>(t_to)), q_from_to.cast<T>(), t_from_to.cast<T>());
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r = W.cast<T>() * xi;
    return true;
  }

  Eigen::Quaterniond q_from_to;
  Eigen::Vector3d t_from_to;
  Matrix6 W;
};

/// W with W^T W = sym(information): the transposed Cholesky factor, or for a singular positive
/// semi-definite matrix diag(sqrt(max(lambda, 0))) V^T. nullopt for zero information.
std::optional<Matrix6> whitening(const Information6& information) {
  const Matrix6 S = 0.5 * (information + information.transpose());
  const Eigen::LLT<Matrix6> llt(S);
  if (llt.info() == Eigen::Success) return Matrix6(llt.matrixU());
  const Eigen::SelfAdjointEigenSolver<Matrix6> eig(S);
  const Eigen::Matrix<double, 6, 1> root = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  if (root.maxCoeff() <= 0.0) return std::nullopt;
  return Matrix6(root.asDiagonal() * eig.eigenvectors().transpose());
}

bool is_loop_or_join(EdgeKind k) { return k == EdgeKind::kLoop || k == EdgeKind::kJoin; }

void validate(const PoseGraph& g, const PoseGraphOptions& o) {
  if (o.max_iterations < 0) throw InvalidArgument("PoseGraphOptions::max_iterations is negative");
  if (o.max_removals < 0) throw InvalidArgument("PoseGraphOptions::max_removals is negative");
  if (std::isnan(o.consistency_chi2) || std::isnan(o.loop_loss_scale))
    throw InvalidArgument("PoseGraphOptions: consistency_chi2 or loop_loss_scale is NaN");
  for (std::size_t i = 0; i < g.nodes.size(); ++i)
    if (!g.nodes[i].T_world_camera.matrix().allFinite())
      throw InvalidArgument("pose graph node " + std::to_string(i) + ": the pose is not finite");
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const PoseGraphEdge& e = g.edges[i];
    const std::string what = "pose graph edge " + std::to_string(i) + " (" + std::to_string(e.from) + " -> " +
                             std::to_string(e.to) + "): ";
    if (e.from >= g.nodes.size() || e.to >= g.nodes.size())
      throw InvalidArgument(what + "names a missing node (the graph has " + std::to_string(g.nodes.size()) +
                            " nodes)");
    if (e.from == e.to) throw InvalidArgument(what + "joins a node to itself");
    if (!e.T_from_to.matrix().allFinite() || !e.information.allFinite())
      throw InvalidArgument(what + "the measurement or the information is not finite");
  }
}

/// The first node (lowest index) of each connected piece over `edges`; `pieces` = their count.
std::vector<bool> first_nodes(std::size_t n, const std::vector<std::size_t>& edges, const PoseGraph& g,
                              std::size_t& pieces) {
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  const auto find = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (const std::size_t i : edges) {
    const std::size_t a = find(g.edges[i].from), b = find(g.edges[i].to);
    parent[std::max(a, b)] = std::min(a, b);  // the root is the piece's lowest index
  }
  std::vector<bool> first(n, false);
  pieces = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (find(k) == k) {
      first[k] = true;
      ++pieces;
    }
  return first;
}

ceres::Solver::Options solver_options(const PoseGraphOptions& o, std::string& solver_name) {
  ceres::Solver::Options s;
  s.max_num_iterations = o.max_iterations;
  s.num_threads = 1;
  s.logging_type = ceres::SILENT;
  s.minimizer_progress_to_stdout = false;
  s.function_tolerance = 1e-10;
  s.gradient_tolerance = 1e-12;
  s.parameter_tolerance = 1e-10;
  s.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver_name = "DENSE_NORMAL_CHOLESKY";
  // Eigen's simplicial Cholesky first: a pose graph's normal equations are small and very sparse
  // (6 x 6 blocks, a handful per node), where CHOLMOD's supernodal set-up costs more than the
  // factorisation. 7scenes-seq (80 keyframes, 36 optimisations): 0.65 s against SuiteSparse's
  // 0.95 s, the same trajectory file; the sequence played 3 times (230 keyframes, 372 calls):
  // 52.8 s against 70.2 s (BENCHMARK.md).
  for (const auto lib : {ceres::EIGEN_SPARSE, ceres::SUITE_SPARSE, ceres::CX_SPARSE, ceres::ACCELERATE_SPARSE}) {
    if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(lib)) {
      s.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      s.sparse_linear_algebra_library_type = lib;
      solver_name = std::string("SPARSE_NORMAL_CHOLESKY (") + ceres::SparseLinearAlgebraLibraryTypeToString(lib) + ")";
      break;
    }
  }
  return s;
}

}  // namespace

PoseGraphReport optimize_pose_graph(PoseGraph& graph, const PoseGraphOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  validate(graph, options);
  PoseGraphReport report;

  const std::size_t n = graph.nodes.size();
  std::vector<Pose> initial(n);
  for (std::size_t k = 0; k < n; ++k) initial[k] = graph.nodes[k].T_world_camera;

  // Whitening of every active edge, once; edges with zero information take no part.
  std::vector<std::optional<Matrix6>> W(graph.edges.size());
  std::size_t zero_information = 0;
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    if (!graph.edges[i].active) continue;
    W[i] = whitening(graph.edges[i].information);
    if (!W[i]) ++zero_information;
  }
  const bool robust = options.loop_loss_scale > 0.0 && std::isfinite(options.loop_loss_scale);
  std::string solver_name;
  const ceres::Solver::Options solver = solver_options(options, solver_name);

  int solves = 0;
  ceres::Solver::Summary summary;
  for (;;) {
    std::vector<std::size_t> used;  // the edges of this solve
    for (std::size_t i = 0; i < graph.edges.size(); ++i)
      if (graph.edges[i].active && W[i]) used.push_back(i);
    const std::vector<bool> first = first_nodes(n, used, graph, report.pieces);
    if (used.empty()) {
      report.converged = true;
      summary.message = "no edge to optimise";
      break;
    }

    // Parameters from the input poses: position, then the quaternion as Eigen stores it (x y z w).
    std::vector<std::array<double, 3>> t(n);
    std::vector<std::array<double, 4>> q(n);
    for (std::size_t k = 0; k < n; ++k) {
      Eigen::Map<Eigen::Vector3d>(t[k].data()) = initial[k].translation();
      Eigen::Map<Eigen::Quaterniond>(q[k].data()) = pose_quaternion(initial[k]);
    }
    const bool any_loop =
        std::any_of(used.begin(), used.end(), [&](std::size_t i) { return is_loop_or_join(graph.edges[i].kind); });
    ceres::Problem problem;  // owns the manifold, the loss and the costs, each deleted once
    ceres::Manifold* quaternion = new ceres::EigenQuaternionManifold;
    ceres::LossFunction* loss = robust && any_loop ? new ceres::HuberLoss(options.loop_loss_scale) : nullptr;
    std::vector<bool> in_problem(n, false);
    for (const std::size_t i : used) {
      const PoseGraphEdge& e = graph.edges[i];
      auto* cost = new ceres::AutoDiffCostFunction<EdgeCost, 6, 3, 4, 3, 4>(new EdgeCost(e.T_from_to, *W[i]));
      problem.AddResidualBlock(cost, is_loop_or_join(e.kind) ? loss : nullptr, t[e.from].data(), q[e.from].data(),
                               t[e.to].data(), q[e.to].data());
      for (const std::size_t k : {e.from, e.to}) {
        if (in_problem[k]) continue;
        in_problem[k] = true;
        problem.SetManifold(q[k].data(), quaternion);
        if (options.fix_first_node_of_each_piece && first[k]) {
          problem.SetParameterBlockConstant(t[k].data());
          problem.SetParameterBlockConstant(q[k].data());
        }
      }
    }

    ceres::Solve(solver, &problem, &summary);
    ++solves;
    if (solves == 1) report.initial_cost = summary.initial_cost;
    report.final_cost = summary.final_cost;
    report.iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
    report.converged = summary.termination_type == ceres::CONVERGENCE;
    for (std::size_t k = 0; k < n; ++k)
      if (in_problem[k] && !(options.fix_first_node_of_each_piece && first[k]))
        graph.nodes[k].T_world_camera =
            make_pose(Eigen::Map<const Eigen::Vector3d>(t[k].data()), Eigen::Map<const Eigen::Quaterniond>(q[k].data()));

    // The consistency check: deactivate the worst contradicted loop/join edge and solve again.
    if (static_cast<int>(report.removed_edges.size()) >= options.max_removals) break;
    std::optional<std::size_t> worst;
    double worst_chi2 = options.consistency_chi2;
    for (const std::size_t i : used) {
      if (!is_loop_or_join(graph.edges[i].kind)) continue;
      const double chi2 = edge_chi2(graph, graph.edges[i]);
      if (chi2 > worst_chi2) worst = i, worst_chi2 = chi2;
    }
    if (!worst) break;
    graph.edges[*worst].active = false;
    report.removed_edges.push_back(*worst);
    for (std::size_t k = 0; k < n; ++k) graph.nodes[k].T_world_camera = initial[k];
  }

  report.message = std::to_string(solves) + " solve(s), " + solver_name + ", " +
                   std::to_string(report.removed_edges.size()) + " edge(s) removed by the consistency check";
  if (zero_information > 0)
    report.message += ", " + std::to_string(zero_information) + " edge(s) with zero information left out";
  report.message += "; ceres: " + summary.message;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

PoseGraphReport optimize_pose_graph_calibrated(PoseGraph& graph, const PoseGraphOptions& options, double* k_out) {
  PoseGraph trial = graph;
  PoseGraphOptions plain = options;
  plain.max_removals = 0;
  plain.loop_loss_scale = 0.0;
  optimize_pose_graph(trial, plain);
  std::vector<double> chi2;
  for (const PoseGraphEdge& e : trial.edges)
    if (e.active && (e.kind == EdgeKind::kOdometry || e.kind == EdgeKind::kLocal)) chi2.push_back(edge_chi2(trial, e));
  double k = 1.0;
  if (!chi2.empty()) {
    std::nth_element(chi2.begin(), chi2.begin() + std::ptrdiff_t(chi2.size() / 2), chi2.end());
    k = std::max(1.0, chi2[chi2.size() / 2] / 5.35);
  }
  if (k_out) *k_out = k;
  PoseGraphOptions scaled = options;
  scaled.consistency_chi2 *= k;
  scaled.loop_loss_scale *= std::sqrt(k);
  return optimize_pose_graph(graph, scaled);
}

}  // namespace ifs
