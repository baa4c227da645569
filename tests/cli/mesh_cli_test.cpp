// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs mesh` (the TSDF mesh of a data set at a trajectory's poses) and `ifs eval mesh` (Chamfer
// against a reference mesh, or distance to a synthetic hallway's true surfaces).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <Eigen/Geometry>

#include <ifs/core/trajectory.hpp>
#include <ifs/io/redwood_log.hpp>
#include <ifs/io/tum_io.hpp>

#include "cli/cli_json.hpp"
#include "cli/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using ifs::test::data;
using ifs::test::json_of;
using ifs::test::q;
using ifs::test::run_ifs;
using ifs::test::scratch;

const std::string kSeq = q(data("7scenes-seq"));

TEST(MeshCli, HelpListsTheOptions) {
  const auto r = run_ifs("mesh --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"--trajectory", "--align-to", "--stamps", "--every", "--voxel", "--truncation", "--out",
                        "--first", "--last", "--max-depth"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  const auto e = run_ifs("eval mesh --help");
  EXPECT_EQ(e.exit_code, 0);
  for (const char* s : {"EST", "REF", "--hallway", "--json", "--refine"}) EXPECT_NE(e.out.find(s), std::string::npos) << s;
}

TEST(MeshCli, AMovedTrajectoryAlignedBackGivesTheGroundTruthMesh) {
  // 30 frames of 7-Scenes at the ground truth, every 5th: the reference. The same poses moved by
  // a rigid transform (30 deg about z, 1 m away), SE(3)-aligned back by --align-to: the same mesh
  // within float rounding. Not aligned: metres off.
  const fs::path dir = scratch("mesh-cli-align");
  const auto gt = run_ifs("mesh " + kSeq + " --last 29 --every 5 --trajectory " + kSeq + " --out " + q(dir / "gt.ply"));
  ASSERT_EQ(gt.exit_code, 0) << gt.err;
  EXPECT_NE(gt.out.find("fused 6 of 30 frames (30 with a pose)"), std::string::npos) << gt.out;
  ASSERT_TRUE(fs::exists(dir / "gt.ply"));

  ifs::Trajectory moved;
  ifs::Pose M = ifs::Pose::Identity();
  M.linear() = Eigen::AngleAxisd(0.5236, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  M.translation() = Eigen::Vector3d(1.0, -0.3, 0.2);
  for (int i = 0; i < 30; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "frame-%06d.pose.txt", i);
    moved.push_back(i / 30.0, M * ifs::read_pose_matrix((data("7scenes-seq") / name).string()));
  }
  ifs::write_tum((dir / "moved.tum").string(), moved);
  const auto al = run_ifs("mesh " + kSeq + " --last 29 --every 5 --trajectory " + q(dir / "moved.tum") +
                          " --align-to " + kSeq + " --out " + q(dir / "aligned.ply"));
  ASSERT_EQ(al.exit_code, 0) << al.err;
  EXPECT_NE(al.out.find("SE(3)-aligned"), std::string::npos) << al.out;
  const auto raw = run_ifs("mesh " + kSeq + " --last 29 --every 5 --trajectory " + q(dir / "moved.tum") + " --out " +
                           q(dir / "moved.ply") + " --quiet");
  ASSERT_EQ(raw.exit_code, 0) << raw.err;
  EXPECT_TRUE(raw.out.empty());

  const auto same = json_of(run_ifs("eval mesh " + q(dir / "aligned.ply") + " " + q(dir / "gt.ply") + " --json"));
  EXPECT_LT(same["chamfer"].get<double>(), 0.001);
  EXPECT_GT(same["est_to_ref"]["count"].get<int>(), 10000);
  const auto off = json_of(run_ifs("eval mesh " + q(dir / "moved.ply") + " " + q(dir / "gt.ply") + " --json"));
  EXPECT_GT(off["chamfer"].get<double>(), 0.2);
  // Text, and --json FILE.
  const auto text = run_ifs("eval mesh " + q(dir / "aligned.ply") + " " + q(dir / "gt.ply") + " --json " +
                            q(dir / "m.json"));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("symmetric Chamfer"), std::string::npos) << text.out;
  EXPECT_NE(ifs::test::slurp(dir / "m.json").find("\"chamfer\""), std::string::npos);

  // --stamps: only the frames with a stamp in the file.
  ifs::Trajectory three;
  for (int i : {0, 10, 20}) three.push_back(i / 30.0, moved[std::size_t(i)].T_world_camera);
  ifs::write_tum((dir / "three.tum").string(), three);
  const auto st = run_ifs("mesh " + kSeq + " --last 29 --trajectory " + kSeq + " --stamps " + q(dir / "three.tum") +
                          " --out " + q(dir / "three.ply"));
  ASSERT_EQ(st.exit_code, 0) << st.err;
  EXPECT_NE(st.out.find("fused 3 of 30 frames"), std::string::npos) << st.out;
}

TEST(MeshCli, RefineRemovesASmallRigidOffsetOfTheModel) {
  // The reference of the test above, and the same frames at their ground-truth poses turned by
  // 1.5 deg about a tilted axis through the scene and moved 2 cm: the offset a trajectory
  // alignment leaves. --refine finds the inverse motion; what remains is the two meshes'
  // different vertex sampling (the moved frames cut the world-aligned voxels elsewhere: 7.4 mm
  // measured), against 2.6 cm unrefined.
  const fs::path dir = scratch("mesh-cli-refine");
  const auto gt = run_ifs("mesh " + kSeq + " --last 29 --every 5 --trajectory " + kSeq + " --out " + q(dir / "gt.ply") +
                          " --quiet");
  ASSERT_EQ(gt.exit_code, 0) << gt.err;
  ifs::Pose M = ifs::Pose::Identity();
  M.linear() = Eigen::AngleAxisd(1.5 * 3.14159265358979323846 / 180.0, Eigen::Vector3d(0.3, -0.5, 1.0).normalized())
                   .toRotationMatrix();
  M.translation() = Eigen::Vector3d(0.02, 0.0, -0.01);
  ifs::Trajectory moved;
  for (int i = 0; i < 30; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "frame-%06d.pose.txt", i);
    moved.push_back(i / 30.0, M * ifs::read_pose_matrix((data("7scenes-seq") / name).string()));
  }
  ifs::write_tum((dir / "moved.tum").string(), moved);
  const auto mv = run_ifs("mesh " + kSeq + " --last 29 --every 5 --trajectory " + q(dir / "moved.tum") + " --out " +
                          q(dir / "moved.ply") + " --quiet");
  ASSERT_EQ(mv.exit_code, 0) << mv.err;
  const auto j = json_of(run_ifs("eval mesh " + q(dir / "moved.ply") + " " + q(dir / "gt.ply") + " --refine --json"));
  EXPECT_GT(j["chamfer"].get<double>(), 0.01);
  ASSERT_TRUE(j.contains("refined")) << j.dump();
  const auto& r = j["refined"];
  EXPECT_TRUE(r["converged"].get<bool>());
  EXPECT_TRUE(r["point_to_plane"].get<bool>());
  EXPECT_NEAR(r["rotation_deg"].get<double>(), 1.5, 0.02);
  const Eigen::Vector3d t_inv = M.inverse().translation();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r["T_ref_est"][std::size_t(k)].get<double>(), t_inv[k], 0.002) << k;
  EXPECT_LT(r["chamfer"].get<double>(), 0.01);
  EXPECT_LT(r["chamfer"].get<double>(), j["chamfer"].get<double>() / 3.0);
  const auto text = run_ifs("eval mesh " + q(dir / "moved.ply") + " " + q(dir / "gt.ply") + " --refine");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("after rigid ICP refinement"), std::string::npos) << text.out;
  // Nothing to refine against a hallway's exact surfaces; a model far from the reference is refused.
  const auto hw = run_ifs("eval mesh " + q(dir / "moved.ply") + " --hallway " + q(dir) + " --refine");
  EXPECT_EQ(hw.exit_code, 2) << hw.out;
  const auto far = run_ifs("eval mesh " + q(dir / "moved.ply") + " " + q(dir / "gt.ply") +
                           " --refine --refine-max-distance 0.0001");
  EXPECT_NE(far.exit_code, 0);
}

// The acceptance figure on real data: 7scenes-seq at the defaults, the mesh of the run's
// keyframes at their estimated poses (SE(3)-aligned by trajectory) against the mesh of the same
// keyframes at the ground truth, symmetric Chamfer after the rigid refinement <= 2.5 cm
// (measured 1.80 cm; 3.26 cm as the trajectory alignment leaves it, reported, not asserted).
TEST(MeshCli, SevenScenesEstimateIsWithinTwoAndAHalfCentimetresOfTheGroundTruthModel) {
  const fs::path dir = scratch("mesh-cli-7scenes-chamfer");
  const auto run = run_ifs("run " + kSeq + " --out " + q(dir / "run") + " --quiet", 900);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string traj = q(dir / "run" / "trajectory.tum");
  const auto gt = run_ifs("mesh " + kSeq + " --trajectory " + kSeq + " --stamps " + traj + " --out " + q(dir / "gt.ply") +
                          " --quiet");
  ASSERT_EQ(gt.exit_code, 0) << gt.err;
  const auto est = run_ifs("mesh " + kSeq + " --trajectory " + traj + " --align-to " + kSeq + " --out " +
                           q(dir / "est.ply") + " --quiet");
  ASSERT_EQ(est.exit_code, 0) << est.err;
  const auto j = json_of(run_ifs("eval mesh " + q(dir / "est.ply") + " " + q(dir / "gt.ply") + " --refine --json"));
  RecordProperty("chamfer_m", std::to_string(j["chamfer"].get<double>()));
  RecordProperty("refined_chamfer_m", std::to_string(j["refined"]["chamfer"].get<double>()));
  EXPECT_TRUE(j["refined"]["converged"].get<bool>());
  EXPECT_LE(j["refined"]["chamfer"].get<double>(), 0.025);
}

TEST(MeshCli, HallwayFromGroundTruthIsOnTheTrueSurfaces) {
  const fs::path dir = scratch("mesh-cli-hallway");
  const auto s = run_ifs("synth hallway --trial slow1 --length 0.3 --subframes 1 --quiet --out " + q(dir / "h"), 300);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto m = run_ifs("mesh " + q(dir / "h") + " --trajectory " + q(dir / "h" / "groundtruth.txt") + " --out " +
                         q(dir / "h.ply"));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  const auto j = json_of(run_ifs("eval mesh " + q(dir / "h.ply") + " --hallway " + q(dir / "h") + " --json"));
  EXPECT_GT(j["to_surfaces"]["count"].get<int>(), 5000);
  EXPECT_LT(j["to_surfaces"]["median"].get<double>(), 0.015);
  const auto text = run_ifs("eval mesh " + q(dir / "h.ply") + " --hallway " + q(dir / "h"));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("true surfaces"), std::string::npos) << text.out;
}

TEST(MeshCli, BadInputIsAnErrorNamingTheFile) {
  const fs::path dir = scratch("mesh-cli-bad");
  const auto nofile = run_ifs("mesh " + kSeq + " --trajectory " + q(dir / "none.tum") + " --out " + q(dir / "x.ply"));
  EXPECT_EQ(nofile.exit_code, 2);
  EXPECT_NE(nofile.err.find("none.tum"), std::string::npos) << nofile.err;

  std::ofstream(dir / "bad.tum") << "0.0 1 2 3\n";
  const auto bad = run_ifs("mesh " + kSeq + " --trajectory " + q(dir / "bad.tum") + " --out " + q(dir / "x.ply"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.tum"), std::string::npos) << bad.err;

  std::ofstream(dir / "late.tum") << "1000.0 0 0 0 0 0 0 1\n";  // no frame at that time
  const auto late = run_ifs("mesh " + kSeq + " --last 4 --trajectory " + q(dir / "late.tum") + " --out " + q(dir / "x.ply"));
  EXPECT_EQ(late.exit_code, 2);
  EXPECT_NE(late.err.find("late.tum"), std::string::npos) << late.err;

  const auto unwritable = run_ifs("mesh " + kSeq + " --last 4 --trajectory " + kSeq + " --out " +
                                  q(dir / "no-such-folder" / "x.ply"));
  EXPECT_NE(unwritable.exit_code, 0);
  EXPECT_NE(unwritable.err.find("x.ply"), std::string::npos) << unwritable.err;

  std::ofstream(dir / "junk.ply") << "not a ply\n";
  const auto junk = run_ifs("eval mesh " + q(dir / "junk.ply") + " " + q(dir / "junk.ply"));
  EXPECT_EQ(junk.exit_code, 2);
  EXPECT_NE(junk.err.find("junk.ply"), std::string::npos) << junk.err;
  const auto neither = run_ifs("eval mesh " + q(dir / "junk.ply"));
  EXPECT_EQ(neither.exit_code, 2);
  EXPECT_NE(neither.err.find("--hallway"), std::string::npos) << neither.err;
  const auto nohall = run_ifs("eval mesh " + q(dir / "junk.ply") + " --hallway " + q(dir));
  EXPECT_EQ(nohall.exit_code, 2);
}

}  // namespace
