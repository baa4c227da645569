// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// write_g2o / read_g2o: round trip of poses, measurements, information and ifs's fields; inactive
// edges skipped; g2o's information convention (same chi2 to first order); errors name file and line.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <ifs/core/error.hpp>
#include <ifs/io/g2o.hpp>
#include <ifs/mapping/pose_graph_error.hpp>

#include "test_data.hpp"
#include "test_util.hpp"

namespace ifs {
namespace {

using test::slurp;
using test::put;

namespace fs = std::filesystem;

/// A file in the running test's own scratch folder (test::scratch, emptied when the test first
/// asks for a file).
fs::path scratch(const std::string& name) {
  static std::string test_name;
  static fs::path dir;
  const std::string current = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  if (current != test_name) test_name = current, dir = test::scratch("g2o");
  return dir / name;
}



Pose pose(double rx, double ry, double rz, double x, double y, double z) {
  return make_pose(Eigen::Vector3d(x, y, z), Eigen::Quaterniond(Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
                                                                Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                                                                Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX())));
}

/// Three nodes, four edges (one inactive), full informations.
PoseGraph sample_graph() {
  PoseGraph g;
  for (int k = 0; k < 3; ++k) {
    PoseGraphNode n;
    n.frame_index = 10 * static_cast<std::size_t>(k) + 3;
    n.timestamp_s = 1305031102.175304 + 0.5 * k;
    n.segment = k / 2;
    n.T_world_camera = pose(0.1 * k, -0.2, 2.5 * k, 1.0 + k, -2.0, 0.3 * k);  // 2.5 rad: qw flips sign
    g.nodes.push_back(n);
  }
  const auto edge = [&](std::size_t from, std::size_t to, EdgeKind kind, double scale) {
    PoseGraphEdge e;
    e.from = from;
    e.to = to;
    e.kind = kind;
    e.T_from_to = pose(0.05 * scale, 0.3, -0.2 * scale, 0.5, 0.1 * scale, -0.2);
    Eigen::Matrix<double, 6, 6> A;
    for (int i = 0; i < 36; ++i) A(i / 6, i % 6) = std::sin(1.7 * i + scale);
    e.information = scale * (A * A.transpose() + Information6::Identity());
    g.edges.push_back(e);
  };
  edge(0, 1, EdgeKind::kOdometry, 1.0);
  edge(1, 2, EdgeKind::kLocal, 2.0);
  edge(2, 0, EdgeKind::kLoop, 30.0);
  edge(0, 2, EdgeKind::kJoin, 4.0);
  g.edges[1].active = false;
  return g;
}

TEST(G2o, RoundTrip) {
  const PoseGraph g = sample_graph();
  const fs::path file = scratch("round_trip.g2o");
  write_g2o(file.string(), g);
  const std::string text = slurp(file);
  EXPECT_EQ(text.rfind("# ", 0), 0u);  // a comment header first
  const PoseGraph r = read_g2o(file.string());
  ASSERT_EQ(r.nodes.size(), g.nodes.size());
  for (std::size_t k = 0; k < g.nodes.size(); ++k) {
    EXPECT_EQ(r.nodes[k].frame_index, g.nodes[k].frame_index);
    EXPECT_DOUBLE_EQ(r.nodes[k].timestamp_s, g.nodes[k].timestamp_s);
    EXPECT_EQ(r.nodes[k].segment, g.nodes[k].segment);
    EXPECT_TRUE(r.nodes[k].T_world_camera.isApprox(g.nodes[k].T_world_camera, 1e-14)) << k;
  }
  ASSERT_EQ(r.edges.size(), 3u);  // the inactive edge is not written
  const std::size_t written[] = {0, 2, 3};
  for (std::size_t i = 0; i < 3; ++i) {
    const PoseGraphEdge& a = g.edges[written[i]];
    const PoseGraphEdge& b = r.edges[i];
    EXPECT_EQ(b.from, a.from);
    EXPECT_EQ(b.to, a.to);
    EXPECT_EQ(b.kind, a.kind);
    EXPECT_TRUE(b.active);
    EXPECT_TRUE(b.T_from_to.isApprox(a.T_from_to, 1e-14)) << i;
    EXPECT_LT((b.information - a.information).norm(), 1e-10 * a.information.norm()) << i;
  }
  // Writing what was read gives the same file, but for the last digits of the numbers (the
  // rotation goes through a matrix, the information through two changes of coordinates).
  const fs::path again = scratch("round_trip_again.g2o");
  write_g2o(again.string(), r);
  std::istringstream a(text), b(slurp(again));
  std::size_t count = 0;
  for (std::string la, lb; std::getline(a, la);) {
    ASSERT_TRUE(static_cast<bool>(std::getline(b, lb)));
    if (la.rfind("#", 0) == 0) {
      EXPECT_EQ(la, lb);
    }
    ++count;
  }
  EXPECT_EQ(count, 5u + 3u * 2u + 3u * 2u);  // the header, a comment and a record per node and edge
}

TEST(G2o, WritesG2oConventions) {
  // g2o's information is that of e = (t, qvec) of T_from_to^-1 T_from^-1 T_to: for a small
  // perturbation of the nodes, e^T I_g2o e equals ifs's chi2 to first order.
  PoseGraph g = sample_graph();
  g.edges.resize(1);
  g.nodes[1].T_world_camera = g.nodes[0].T_world_camera * g.edges[0].T_from_to * pose(1e-4, -2e-4, 1.5e-4, 2e-4, 1e-4, -3e-4);
  const fs::path file = scratch("conventions.g2o");
  write_g2o(file.string(), g);
  std::istringstream lines(slurp(file));
  std::string line, edge_line;
  while (std::getline(lines, line))
    if (line.rfind("EDGE_SE3:QUAT ", 0) == 0) edge_line = line;
  std::istringstream in(edge_line.substr(14));
  std::size_t from = 0, to = 0;
  double x, y, z, qx, qy, qz, qw;
  in >> from >> to >> x >> y >> z >> qx >> qy >> qz >> qw;
  EXPECT_GE(qw, 0.0);
  Eigen::Matrix<double, 6, 6> I;
  for (int r = 0; r < 6; ++r)
    for (int c = r; c < 6; ++c) in >> I(r, c), I(c, r) = I(r, c);
  ASSERT_TRUE(static_cast<bool>(in));
  const Pose Z = make_pose(Eigen::Vector3d(x, y, z), Eigen::Quaterniond(qw, qx, qy, qz));
  const Pose delta = Z.inverse() * g.nodes[from].T_world_camera.inverse() * g.nodes[to].T_world_camera;
  Eigen::Quaterniond q(delta.linear());
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  Eigen::Matrix<double, 6, 1> e;
  e << delta.translation(), q.vec();
  const double chi2_g2o = e.dot(I * e);
  const double chi2_ifs = edge_chi2(g, g.edges[0]);
  EXPECT_NEAR(chi2_g2o, chi2_ifs, 1e-3 * chi2_ifs);
}

TEST(G2o, ReadsPlainG2o) {
  const fs::path file = scratch("plain.g2o");
  put(file, "VERTEX_SE3:QUAT 5 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 7 1 0 0 0 0 0 1\nVERTEX_SE3:QUAT 6 2 0 0 0 0 0 1\n"
            "FIX 5\n"
            "EDGE_SE3:QUAT 5 6 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n"
            "EDGE_SE3:QUAT 5 7 0 0 0 0 0 0 2 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n");
  const PoseGraph g = read_g2o(file.string());
  ASSERT_EQ(g.nodes.size(), 3u);
  EXPECT_EQ(g.nodes[1].frame_index, 7u);  // the id
  ASSERT_EQ(g.edges.size(), 2u);
  EXPECT_EQ(g.edges[0].to, 2u);  // vertex 6 is the third node
  EXPECT_EQ(g.edges[0].kind, EdgeKind::kOdometry);
  EXPECT_EQ(g.edges[1].kind, EdgeKind::kLoop);
  EXPECT_TRUE(g.edges[1].T_from_to.linear().isApprox(Eigen::Matrix3d::Identity()));  // normalised
  // Identity information at an identity measurement: g2o's (t, qvec) -> ifs's (omega, v) is
  // diag(1/4, 1/4, 1/4, 1, 1, 1) (qvec = omega / 2).
  Information6 expected = Information6::Identity();
  expected.topLeftCorner<3, 3>() *= 0.25;
  EXPECT_TRUE(g.edges[1].information.isApprox(expected, 1e-14));
}

TEST(G2o, WriteToUnwritablePathThrowsNamingTheFile) {
  const std::string path = (scratch("no_such_folder") / "graph.g2o").string();
  try {
    write_g2o(path, sample_graph());
    FAIL() << "no exception";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find("graph.g2o"), std::string::npos);
  }
  PoseGraph bad = sample_graph();
  bad.edges[0].to = 9;
  EXPECT_THROW(write_g2o(scratch("bad.g2o").string(), bad), InvalidArgument);
}

TEST(G2o, MalformedLinesThrowWithTheLineNumber) {
  const fs::path file = scratch("malformed.g2o");
  const std::string v0 = "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n", v1 = "VERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n";
  const std::string info = " 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n";
  const struct {
    std::string text;
    std::size_t line;
    std::string cause;
  } cases[] = {
      {"# header\n" + v0 + "VERTEX_SE3:QUAT 1 1 0 0 0 0 1\n", 3, "expected 8 values"},
      {v0 + "\n" + "VERTEX_SE3:QUAT 1 1 0 zero 0 0 0 1\n", 3, "expected a number, found 'zero'"},
      {v0 + "VERTEX_SE3:QUAT 1 1 0 0 0 0 0 0\n", 2, "quaternion is zero"},
      {v0 + v0, 2, "defined twice"},
      {v0 + v1 + "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0\n", 3, "expected 30 values"},
      {v0 + v1 + "EDGE_SE3:QUAT 0 4 1 0 0 0 0 0 1" + info, 3, "vertex 4"},
      {v0 + "VERTEX_SE2 1 0 0 0\n", 2, "unknown record 'VERTEX_SE2'"},
      {v0 + "# ifs_edge sideways\n", 2, "ifs_edge"},
  };
  for (const auto& c : cases) {
    put(file, c.text);
    try {
      read_g2o(file.string());
      ADD_FAILURE() << "no exception for:\n" << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_NE(e.message().find(c.cause), std::string::npos) << e.what();
      EXPECT_EQ(e.path(), file.string());
    }
  }
  EXPECT_THROW(read_g2o(scratch("missing.g2o").string()), InputError);
}

}  // namespace
}  // namespace ifs
