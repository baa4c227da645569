// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The mapping back-end on the real 7-Scenes frames: a break forced by blanking frames is
// re-joined with the ground truth's relative pose; a stretch no rigid motion relates (the
// same frames mirrored) stays its own piece; loops accepted agree with the ground truth.
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <optional>
#include <string>

#include <ifs/core/error.hpp>
#include <ifs/eval/alignment.hpp>
#include <ifs/odometry/odometry.hpp>

#include "odometry/frame_damage.hpp"
#include "test_data.hpp"

namespace ifs {
namespace {

// Frames [from, to) lose their depth (every pixel invalid): nothing in them can be registered,
// a stretch longer than the window is a tracking break. With `mirror_after`, frames from that
// index on are mirrored left-right (colour and depth): a world no rigid motion reaches.
class Damage : public SourceDecorator {
 public:
  Damage(std::unique_ptr<FrameSource> inner, std::size_t from, std::size_t to, std::optional<std::size_t> mirror_after = {})
      : SourceDecorator(std::move(inner)), from_(from), to_(to), mirror_after_(mirror_after) {}
  std::optional<Frame> next() override {
    std::optional<Frame> f = SourceDecorator::next();
    if (!f) return f;
    if (f->index >= from_ && f->index < to_) return test::without_depth(*f);
    if (mirror_after_ && f->index >= *mirror_after_) return test::mirrored(*f);
    return f;
  }

 private:
  std::size_t from_, to_;
  std::optional<std::size_t> mirror_after_;
};

PipelineConfig config(std::size_t last) {
  PipelineConfig c;
  c.map = false;
  c.source.last = last;
  return c;
}

std::map<std::size_t, Pose> truth_by_frame(const FrameSource& src, const OdometryRun& run) {
  std::map<std::size_t, Pose> out;
  const Trajectory* gt = src.ground_truth();
  if (!gt) return out;
  for (const auto& k : run.keyframes)
    for (const auto& p : *gt)
      if (std::abs(p.timestamp_s - k.frame.timestamp_s) < 1e-6) out[k.frame.index] = p.T_world_camera;
  return out;
}

TEST(Backend, ABreakForcedByBlankFramesIsRejoinedWithTheTrueRelativePose) {
  const PipelineConfig c = config(299);
  auto src = std::make_unique<Damage>(open_input(test::data("7scenes-seq").string(), c.source), 120, 160);
  const OdometryRun run = run_odometry(*src, c);
  ASSERT_FALSE(run.breaks.empty()) << "the blank stretch must break tracking";
  ASSERT_TRUE(run.backend);
  std::string log;  // every join candidate and its fate, for the failure message
  for (const auto& cand : run.backend->candidates)
    if (cand.join)
      log += std::to_string(cand.from_frame_index) + "->" + std::to_string(cand.to_frame_index) + " " + cand.source +
             " inliers " + std::to_string(cand.inliers) + ": " + (cand.accepted ? "accepted" : cand.reason) + "\n";
  EXPECT_EQ(run.backend->pieces, 1u) << log;
  const auto truth = truth_by_frame(*src, run);
  std::size_t joins = 0;
  for (const auto& cand : run.backend->candidates) {
    if (!cand.join || !cand.accepted) continue;
    ++joins;
    // The join's relative pose (in the optimised graph) against the ground truth's.
    std::optional<Pose> a, b;
    for (const auto& n : run.backend->graph.nodes) {
      if (n.frame_index == cand.to_frame_index) a = n.T_world_camera;
      if (n.frame_index == cand.from_frame_index) b = n.T_world_camera;
    }
    ASSERT_TRUE(a && b && truth.count(cand.to_frame_index) && truth.count(cand.from_frame_index));
    const Pose est = a->inverse() * *b;
    const Pose gt = truth.at(cand.to_frame_index).inverse() * truth.at(cand.from_frame_index);
    const PoseDifference d = pose_difference(gt, est);
    EXPECT_LT(d.translation_m, 0.10) << cand.from_frame_index << " -> " << cand.to_frame_index;
    EXPECT_LT(d.rotation_deg, 3.0);
  }
  EXPECT_EQ(joins, run.breaks.size());
  // Without re-joining the same run has one piece per segment.
  PipelineConfig no = c;
  no.backend.rejoin = false;
  auto src2 = std::make_unique<Damage>(open_input(test::data("7scenes-seq").string(), c.source), 120, 160);
  const OdometryRun apart = run_odometry(*src2, no);
  EXPECT_EQ(apart.backend->pieces, apart.breaks.size() + 1);
}

TEST(Backend, AStretchNoRigidMotionReachesStaysItsOwnPiece) {
  const PipelineConfig c = config(299);
  auto src = std::make_unique<Damage>(open_input(test::data("7scenes-seq").string(), c.source), 150, 190, 150);
  const OdometryRun run = run_odometry(*src, c);
  ASSERT_FALSE(run.breaks.empty());
  ASSERT_TRUE(run.backend);
  for (const auto& cand : run.backend->candidates) {
    if (cand.join) {
      EXPECT_FALSE(cand.accepted) << cand.from_frame_index << " -> " << cand.to_frame_index;
    }
  }
  EXPECT_EQ(run.backend->pieces, run.breaks.size() + 1);
}

// All of 7scenes-seq at the defaults (the camera revisits the kitchen): the back-end's
// acceptance, every loop it keeps within 0.10 m / 3 deg of the ground truth's relative pose and
// the optimised keyframe trajectory at most 0.030 m ATE (measured 0.0270 m; the odometry
// alone 0.0441 m).
TEST(Backend, OnAll7ScenesLoopsAgreeWithTheGroundTruthAndTheAteMeetsTheTarget) {
  const PipelineConfig c = config(999);
  auto src = open_input(test::data("7scenes-seq").string(), c.source);
  const OdometryRun run = run_odometry(*src, c);
  ASSERT_TRUE(run.backend);
  const auto truth = truth_by_frame(*src, run);
  std::size_t accepted = 0;
  for (const auto& e : run.backend->graph.edges) {
    if (e.kind != EdgeKind::kLoop || !e.active) continue;
    ++accepted;
    const auto& from = run.backend->graph.nodes[e.from];
    const auto& to = run.backend->graph.nodes[e.to];
    const Pose gt = truth.at(from.frame_index).inverse() * truth.at(to.frame_index);
    const PoseDifference d = pose_difference(gt, e.T_from_to);
    EXPECT_LT(d.translation_m, 0.10) << from.frame_index << " -> " << to.frame_index;
    EXPECT_LT(d.rotation_deg, 3.0) << from.frame_index << " -> " << to.frame_index;
  }
  EXPECT_GT(accepted, 0u);
  if (!run.backend->optimizer_available) GTEST_SKIP() << "built without Ceres: nothing optimised";
  const AteResult optimised = absolute_trajectory_error(*src->ground_truth(), run.trajectory);
  const AteResult odometry = absolute_trajectory_error(*src->ground_truth(), run.backend->odometry);
  ASSERT_TRUE(optimised.valid && odometry.valid);
  RecordProperty("ate_rmse_m", std::to_string(optimised.translation.rmse));
  RecordProperty("odometry_ate_rmse_m", std::to_string(odometry.translation.rmse));
  EXPECT_EQ(optimised.pairs.size(), odometry.pairs.size());
  EXPECT_LE(optimised.translation.rmse, 0.030) << "odometry " << odometry.translation.rmse;
  EXPECT_LT(optimised.translation.rmse, 0.8 * odometry.translation.rmse);
}

// run.json's counts: a loop removed by the consistency check is not kept, a join is not a loop.
TEST(Backend, CountsTellKeptLoopsFromRemovedOnesAndJoins) {
  BackendRun b;
  const auto candidate = [](bool accepted, bool join, bool removed) {
    LoopCandidate c;
    c.accepted = accepted;
    c.join = join;
    c.removed = removed;
    return c;
  };
  b.candidates = {candidate(true, false, false), candidate(true, false, true), candidate(false, false, false),
                  candidate(true, true, false), candidate(false, true, false)};
  PoseGraphEdge local;
  local.kind = EdgeKind::kLocal;
  PoseGraphEdge odometry;
  odometry.kind = EdgeKind::kOdometry;
  b.graph.edges = {odometry, local, local};
  b.graph.nodes.resize(4);
  b.keyframe_bytes = 1000;
  const BackendRun::Counts n = b.counts();
  EXPECT_EQ(n.loop_candidates, 5u);
  EXPECT_EQ(n.loops_accepted, 1u);
  EXPECT_EQ(n.loops_removed, 1u);
  EXPECT_EQ(n.joins, 1u);
  EXPECT_EQ(n.local_edges, 2u);
  EXPECT_EQ(b.bytes_per_keyframe(), 250u);
  EXPECT_EQ(BackendRun{}.bytes_per_keyframe(), 0u);
}

}  // namespace
}  // namespace ifs
