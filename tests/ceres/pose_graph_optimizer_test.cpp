// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// optimize_pose_graph against known truth: exact graphs stay put, a drifted ring closes, the gauge
// (first node of each piece) holds, an outlier loop is removed and the rest solved as without it,
// information weights, determinism, bad input; edge_chi2 == twice Ceres's cost; se3_log exact.
#include <cstdio>
#include <cmath>
#include <cstddef>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <ifs/ceres/pose_graph_optimizer.hpp>
#include <ifs/core/error.hpp>
#include <ifs/mapping/pose_graph_error.hpp>

namespace ifs {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

/// exp of xi = (omega, v) on SE(3), written independently of se3_log (Rodrigues and V).
Pose se3_exp(const Vector6& xi) {
  const Eigen::Vector3d w = xi.head<3>(), v = xi.tail<3>();
  const double th = w.norm();
  const Eigen::Matrix3d W = skew(w);
  Eigen::Matrix3d V = Eigen::Matrix3d::Identity();
  Pose T = Pose::Identity();
  if (th > 1e-3) {
    V += (1 - std::cos(th)) / (th * th) * W + (th - std::sin(th)) / (th * th * th) * W * W;
  } else {  // the series: the closed forms cancel catastrophically near 0
    V += (0.5 - th * th / 24) * W + (1.0 / 6 - th * th / 120) * W * W;
  }
  if (th > 0) T.linear() = Eigen::AngleAxisd(th, w / th).toRotationMatrix();
  T.translation() = V * v;
  return T;
}

Vector6 xi_of(double wx, double wy, double wz, double vx, double vy, double vz) {
  Vector6 xi;
  xi << wx, wy, wz, vx, vy, vz;
  return xi;
}

/// A closed 3D ring: `n` poses around a square-ish loop of radius 3 m with a vertical wobble,
/// starting at a pose that is not the identity (so that "the first node stays" means something).
std::vector<Pose> ring_truth(std::size_t n) {
  std::vector<Pose> truth;
  for (std::size_t k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n);
    const Pose local = se3_exp(xi_of(0.05 * std::sin(3 * a), 0.03 * std::cos(2 * a), a, 0, 0, 0));
    Pose T = Pose::Identity();
    T.linear() = local.linear();
    T.translation() = Eigen::Vector3d(3.0 * std::cos(a), 3.0 * std::sin(a), 0.2 * std::sin(2 * a));
    truth.push_back(se3_exp(xi_of(0.1, -0.2, 0.3, 1.0, 2.0, -0.5)) * T);
  }
  return truth;
}

PoseGraphEdge make_edge(std::size_t from, std::size_t to, const Pose& T_from_to, double information,
                        EdgeKind kind) {
  PoseGraphEdge e;
  e.from = from;
  e.to = to;
  e.T_from_to = T_from_to;
  e.information = information * Information6::Identity();
  e.kind = kind;
  return e;
}

/// Odometry i -> i+1 from `truth`, each measurement perturbed on the left by `drift` (a constant
/// bias: the dead-reckoned poses drift), nodes at the dead-reckoned poses from truth[0].
PoseGraph drifted_chain(const std::vector<Pose>& truth, const Pose& drift, double odometry_information) {
  PoseGraph g;
  g.nodes.resize(truth.size());
  g.nodes[0].T_world_camera = truth[0];
  for (std::size_t k = 0; k + 1 < truth.size(); ++k) {
    const Pose measured = drift * (truth[k].inverse() * truth[k + 1]);
    g.edges.push_back(make_edge(k, k + 1, measured, odometry_information, EdgeKind::kOdometry));
    g.nodes[k + 1].T_world_camera = g.nodes[k].T_world_camera * measured;
  }
  for (std::size_t k = 0; k < truth.size(); ++k) g.nodes[k].frame_index = k;
  return g;
}

/// An exact loop edge between truth poses a and b.
PoseGraphEdge exact_loop(const std::vector<Pose>& truth, std::size_t a, std::size_t b, double information) {
  return make_edge(a, b, truth[a].inverse() * truth[b], information, EdgeKind::kLoop);
}

double max_position_error(const PoseGraph& g, const std::vector<Pose>& truth, std::size_t offset = 0) {
  double worst = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k)
    worst = std::max(worst, (g.nodes[offset + k].T_world_camera.translation() - truth[k].translation()).norm());
  return worst;
}

const Pose kDrift = se3_exp(xi_of(0.002, -0.001, 0.01, 0.01, 0.005, -0.003));

TEST(PoseGraphOptimizer, Se3LogInvertsExp) {
  for (const Vector6& xi : {xi_of(0, 0, 0, 1, 2, 3), xi_of(1e-7, -2e-7, 3e-8, 0.5, -1, 2),
                            xi_of(0.3, -0.4, 1.2, 0.5, -1, 2), xi_of(0.0, 3.0, 0.0, 1, 1, 1),
                            xi_of(0.01, 0.002, -0.003, -0.2, 0.1, 0.05)}) {
    const Pose T = se3_exp(xi);
    const Vector6 back = se3_log<double>(pose_quaternion(T), T.translation());
    EXPECT_LT((back - xi).norm(), 1e-12 * (1 + xi.norm())) << xi.transpose() << " -> " << back.transpose();
  }
}

TEST(PoseGraphOptimizer, ConsistentGraphStaysAtTruth) {
  const std::vector<Pose> truth = ring_truth(20);
  PoseGraph g = drifted_chain(truth, Pose::Identity(), 100.0);
  g.edges.push_back(exact_loop(truth, 19, 0, 1e4));
  g.edges.push_back(exact_loop(truth, 15, 3, 1e4));
  for (std::size_t k = 0; k < truth.size(); ++k) g.nodes[k].T_world_camera = truth[k];
  const PoseGraphReport r = optimize_pose_graph(g);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LT(r.final_cost, 1e-20);
  EXPECT_TRUE(r.removed_edges.empty());
  EXPECT_EQ(r.pieces, 1u);
  for (std::size_t k = 0; k < truth.size(); ++k)
    EXPECT_TRUE(g.nodes[k].T_world_camera.isApprox(truth[k], 1e-12)) << k;
}

TEST(PoseGraphOptimizer, DriftedRingClosesAndFirstNodeStays) {
  const std::vector<Pose> truth = ring_truth(40);
  PoseGraph g = drifted_chain(truth, kDrift, 100.0);
  g.edges.push_back(exact_loop(truth, 39, 0, 1e6));
  const double before = max_position_error(g, truth);
  const Pose first = g.nodes[0].T_world_camera;
  ASSERT_GT(before, 0.5);  // the drift is real

  const PoseGraphReport r = optimize_pose_graph(g);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_TRUE(r.removed_edges.empty());
  EXPECT_GT(r.initial_cost, 1e3 * r.final_cost);
  EXPECT_EQ(g.nodes[0].T_world_camera.matrix(), first.matrix());  // bit for bit: held constant
  const PoseDifference loop = pose_difference(g.edges.back().T_from_to,
                                              g.nodes[39].T_world_camera.inverse() * g.nodes[0].T_world_camera);
  EXPECT_LT(loop.translation_m, 1e-4);  // the loop closes
  EXPECT_LT(loop.rotation_deg, 1e-3);
  const double after = max_position_error(g, truth);
  EXPECT_LT(after, before / 5.0) << before << " -> " << after;
}

TEST(PoseGraphOptimizer, EachPieceKeepsItsFirstNode) {
  const std::vector<Pose> truth_a = ring_truth(30);
  std::vector<Pose> truth_b = ring_truth(25);
  for (Pose& T : truth_b) T = se3_exp(xi_of(0, 0, 1.0, 10, 0, 0)) * T;
  PoseGraph a = drifted_chain(truth_a, kDrift, 100.0);
  a.edges.push_back(exact_loop(truth_a, 29, 0, 1e6));
  PoseGraph b = drifted_chain(truth_b, kDrift.inverse(), 100.0);
  b.edges.push_back(exact_loop(truth_b, 24, 0, 1e6));
  // One graph: a's nodes, b's nodes, one isolated node; b's edges shifted.
  PoseGraph g = a;
  const std::size_t off = a.nodes.size();
  g.nodes.insert(g.nodes.end(), b.nodes.begin(), b.nodes.end());
  for (PoseGraphEdge e : b.edges) {
    e.from += off;
    e.to += off;
    g.edges.push_back(e);
  }
  PoseGraphNode lonely;
  lonely.T_world_camera = se3_exp(xi_of(0.1, 0.2, 0.3, 4, 5, 6));
  g.nodes.push_back(lonely);
  const PoseGraph input = g;

  const PoseGraphReport r = optimize_pose_graph(g);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.pieces, 3u);
  EXPECT_EQ(g.nodes[0].T_world_camera.matrix(), input.nodes[0].T_world_camera.matrix());
  EXPECT_EQ(g.nodes[off].T_world_camera.matrix(), input.nodes[off].T_world_camera.matrix());
  EXPECT_EQ(g.nodes.back().T_world_camera.matrix(), lonely.T_world_camera.matrix());
  EXPECT_LT(max_position_error(g, truth_a), max_position_error(input, truth_a) / 5.0);
  EXPECT_LT(max_position_error(g, truth_b, off), max_position_error(input, truth_b, off) / 5.0);
  // Each piece alone gives the same poses.
  optimize_pose_graph(a);
  optimize_pose_graph(b);
  for (std::size_t k = 0; k < a.nodes.size(); ++k)
    EXPECT_TRUE(g.nodes[k].T_world_camera.isApprox(a.nodes[k].T_world_camera, 1e-9)) << k;
  for (std::size_t k = 0; k < b.nodes.size(); ++k)
    EXPECT_TRUE(g.nodes[off + k].T_world_camera.isApprox(b.nodes[k].T_world_camera, 1e-9)) << k;
}

/// A drifted ring (odometry information 1e4: sigma 1 cm, 0.6 deg) with three good loops.
PoseGraph ring_with_loops(const std::vector<Pose>& truth) {
  PoseGraph g = drifted_chain(truth, kDrift, 1e4);
  g.edges.push_back(exact_loop(truth, 39, 0, 1e4));
  g.edges.push_back(exact_loop(truth, 38, 1, 1e4));
  g.edges.push_back(exact_loop(truth, 30, 10, 1e4));
  return g;
}

TEST(PoseGraphOptimizer, OutlierLoopIsRemovedAndTheRestSolvedAsWithoutIt) {
  const std::vector<Pose> truth = ring_truth(40);
  PoseGraph clean = ring_with_loops(truth);
  PoseGraph dirty = clean;
  PoseGraphEdge wrong = exact_loop(truth, 20, 5, 1e4);
  wrong.T_from_to = se3_exp(xi_of(0.0, 0.0, 0.5, 1.0, -0.5, 0.2)) * wrong.T_from_to;  // 1.1 m, 29 deg off
  dirty.edges.push_back(wrong);
  const std::size_t wrong_index = dirty.edges.size() - 1;

  const PoseGraphReport rc = optimize_pose_graph(clean);
  EXPECT_TRUE(rc.removed_edges.empty()) << rc.message;
  for (std::size_t i = 39; i < clean.edges.size(); ++i)
    EXPECT_LT(edge_chi2(clean, clean.edges[i]), PoseGraphOptions{}.consistency_chi2) << i;
  const PoseGraphReport rd = optimize_pose_graph(dirty);
  ASSERT_EQ(rd.removed_edges, std::vector<std::size_t>{wrong_index}) << rd.message;
  EXPECT_FALSE(dirty.edges[wrong_index].active);
  for (std::size_t i = 0; i < wrong_index; ++i) EXPECT_TRUE(dirty.edges[i].active) << i;
  EXPECT_TRUE(rd.converged);
  EXPECT_NEAR(rd.final_cost, rc.final_cost, 1e-12 * (1 + rc.final_cost));
  for (std::size_t k = 0; k < truth.size(); ++k)
    EXPECT_EQ(dirty.nodes[k].T_world_camera.matrix(), clean.nodes[k].T_world_camera.matrix()) << k;

  // Without the check, the outlier stays and bends the solution.
  PoseGraph kept = ring_with_loops(truth);
  kept.edges.push_back(wrong);
  PoseGraphOptions no_check;
  no_check.max_removals = 0;
  EXPECT_TRUE(optimize_pose_graph(kept, no_check).removed_edges.empty());
  EXPECT_GT(edge_chi2(kept, kept.edges.back()), 100.0 * no_check.consistency_chi2);
  EXPECT_GT(max_position_error(kept, truth), max_position_error(clean, truth) + 1e-3);
}

TEST(PoseGraphOptimizer, TwoRunsGiveIdenticalPoses) {
  const std::vector<Pose> truth = ring_truth(40);
  PoseGraph a = ring_with_loops(truth);
  PoseGraph b = a;
  optimize_pose_graph(a);
  optimize_pose_graph(b);
  for (std::size_t k = 0; k < a.nodes.size(); ++k)
    EXPECT_EQ(a.nodes[k].T_world_camera.matrix(), b.nodes[k].T_world_camera.matrix()) << k;
}

TEST(PoseGraphOptimizer, InformationWeightsTheEdges) {
  // Two edges 0 -> 1 disagree on the translation: 1 m and 2 m along x. A translation-only error
  // is linear in the position, so the solution is the information-weighted mean.
  for (const double w_a : {100.0, 1.0}) {
    PoseGraph g;
    g.nodes.resize(2);
    g.edges.push_back(make_edge(0, 1, se3_exp(xi_of(0, 0, 0, 1, 0, 0)), w_a, EdgeKind::kOdometry));
    g.edges.push_back(make_edge(0, 1, se3_exp(xi_of(0, 0, 0, 2, 0, 0)), 101.0 - w_a, EdgeKind::kOdometry));
    optimize_pose_graph(g);
    const double x = g.nodes[1].T_world_camera.translation().x();
    const double expected = (w_a * 1.0 + (101.0 - w_a) * 2.0) / 101.0;
    EXPECT_NEAR(x, expected, 1e-8) << w_a;
    EXPECT_LT(std::abs(x - (w_a > 50 ? 1.0 : 2.0)), 0.02);
  }
}

TEST(PoseGraphOptimizer, BadInputThrowsAndLeavesTheGraph) {
  const std::vector<Pose> truth = ring_truth(5);
  PoseGraph g = drifted_chain(truth, kDrift, 1.0);
  const PoseGraph input = g;
  g.edges.push_back(make_edge(1, 7, Pose::Identity(), 1.0, EdgeKind::kLoop));
  EXPECT_THROW(optimize_pose_graph(g), InvalidArgument);
  g.edges.back().to = 1;  // a node to itself
  EXPECT_THROW(optimize_pose_graph(g), InvalidArgument);
  g.edges.back().to = 3;
  g.edges.back().information(2, 2) = NAN;
  EXPECT_THROW(optimize_pose_graph(g), InvalidArgument);
  g.edges.pop_back();
  PoseGraphOptions o;
  o.max_iterations = -1;
  EXPECT_THROW(optimize_pose_graph(g, o), InvalidArgument);
  for (std::size_t k = 0; k < g.nodes.size(); ++k)
    EXPECT_EQ(g.nodes[k].T_world_camera.matrix(), input.nodes[k].T_world_camera.matrix());
  EXPECT_THROW(edge_chi2(g, make_edge(0, 9, Pose::Identity(), 1.0, EdgeKind::kLoop)), InvalidArgument);
}

TEST(PoseGraphOptimizer, EdgeChi2IsTwiceTheCeresCost) {
  // Full (correlated) informations, one of rank 3 and one zero, no robust loss.
  const std::vector<Pose> truth = ring_truth(12);
  PoseGraph g = drifted_chain(truth, kDrift, 1.0);
  g.edges.push_back(exact_loop(truth, 11, 0, 1.0));
  g.edges.push_back(exact_loop(truth, 8, 2, 1.0));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (PoseGraphEdge& e : g.edges) {
    Eigen::Matrix<double, 6, 6> A;
    for (int i = 0; i < 36; ++i) A(i / 6, i % 6) = u(rng);
    e.information = 50.0 * (A * A.transpose() + 0.1 * Information6::Identity());
  }
  Eigen::Matrix<double, 6, 3> B;
  for (int i = 0; i < 18; ++i) B(i / 3, i % 3) = u(rng);
  g.edges[4].information = 100.0 * B * B.transpose();  // singular
  g.edges[6].information.setZero();                    // left out
  const auto sum_chi2 = [](const PoseGraph& pg) {
    double s = 0.0;
    for (const PoseGraphEdge& e : pg.edges)
      if (e.active) s += edge_chi2(pg, e);
    return s;
  };
  const double chi2_before = sum_chi2(g);
  PoseGraphOptions o;
  o.loop_loss_scale = 0.0;
  o.max_removals = 0;
  const PoseGraphReport r = optimize_pose_graph(g, o);
  EXPECT_NEAR(2.0 * r.initial_cost, chi2_before, 1e-9 * chi2_before);
  EXPECT_NEAR(2.0 * r.final_cost, sum_chi2(g), 1e-9 * (1 + sum_chi2(g)));
  EXPECT_LT(r.final_cost, r.initial_cost);
  EXPECT_NE(r.message.find("1 edge(s) with zero information"), std::string::npos) << r.message;
}

TEST(PoseGraphOptimizer, ThousandNodeRing) {
  const std::vector<Pose> truth = ring_truth(1000);
  PoseGraph g = drifted_chain(truth, se3_exp(xi_of(1e-4, -1e-4, 4e-4, 4e-4, 2e-4, -1e-4)), 1e4);
  for (std::size_t k = 0; k + 100 < truth.size(); k += 50) g.edges.push_back(exact_loop(truth, k + 100, k, 1e4));
  g.edges.push_back(exact_loop(truth, 999, 0, 1e4));
  const double before = max_position_error(g, truth);
  const PoseGraphReport r = optimize_pose_graph(g);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LT(max_position_error(g, truth), before / 5.0);
  std::printf("1000 nodes, %zu edges: %.3f s, %d iterations, %s\n", g.edges.size(), r.seconds, r.iterations,
              r.message.c_str());
}

}  // namespace
}  // namespace ifs
