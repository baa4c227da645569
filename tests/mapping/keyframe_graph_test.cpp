// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// KeyframeGraph and AppearanceIndex on an exactly known synthetic world: loops found and
// verified with the true relative pose, broken segments re-joined where they were, unrelated
// pieces and unconfirmed candidates left alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <ifs/mapping/appearance_index.hpp>
#include <ifs/mapping/keyframe_graph.hpp>
#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/registration/ransac.hpp>
#include <ifs/registration/rigid.hpp>

namespace ifs {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Landmarks on the walls of a 10 x 4 x 3 m room, each with its own random descriptor.
struct Room {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<std::uint8_t, 32>> codes;
  explicit Room(std::uint64_t seed, int n = 6000) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> x(-1.0, 11.0), y(-2.0, 2.0), z(-1.0, 2.0);
    for (int i = 0; i < n; ++i) {
      const int wall = i % 4;
      points.push_back(wall == 0   ? Eigen::Vector3d(x(rng), -2.0, z(rng))
                       : wall == 1 ? Eigen::Vector3d(x(rng), 2.0, z(rng))
                       : wall == 2 ? Eigen::Vector3d(x(rng), y(rng), 2.0)
                                   : Eigen::Vector3d(-1.0 + 12.0 * (i % 8 == 3), y(rng), z(rng)));
      std::array<std::uint8_t, 32> c{};
      for (auto& b : c) b = std::uint8_t(rng());
      codes.push_back(c);
    }
  }
};

// A camera looking along +x (heading 0) or -x (heading pi) at position p.
Pose camera(const Eigen::Vector3d& p, double heading) {
  Eigen::Matrix3d look;
  look << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera x, y, z in world (z forward along +x)
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix() * look;
  T.translation() = p;
  return T;
}

FrameFeatures observe(const Room& room, const Pose& T_world_camera, std::size_t index) {
  FrameFeatures f;
  f.frame_index = index;
  f.timestamp_s = index / 30.0;
  f.descriptors.kind = Descriptors::Kind::kBinary;
  f.descriptors.cols = 32;
  const Pose T_cw = T_world_camera.inverse();
  for (std::size_t i = 0; i < room.points.size(); ++i) {
    const Eigen::Vector3d p = T_cw * room.points[i];
    if (p.z() < 0.3 || p.z() > 6.0) continue;
    const double u = 525.0 * p.x() / p.z() + 319.5, v = 525.0 * p.y() / p.z() + 239.5;
    if (u < 0 || u >= 640 || v < 0 || v >= 480) continue;
    f.points.push_back(p);
    f.keypoints.emplace_back(float(u), float(v));
    f.descriptors.bytes.insert(f.descriptors.bytes.end(), room.codes[i].begin(), room.codes[i].end());
  }
  f.descriptors.rows = int(f.points.size());
  return f;
}

RigidResult register_features(const FrameFeatures& a, const FrameFeatures& b) {
  const BruteForceMatcher m;
  return RansacSvdEstimator{}.estimate(lift_matches(a, b, m.match(a, b)));
}

// The keyframes of a walk, as a front-end would emit them: each registered to the one before,
// with a drift of `drift_deg` of yaw per step added to the registration (odometry error).
struct Walk {
  std::vector<Pose> truth;
  std::vector<KeyframeEvent> events;
  std::vector<std::shared_ptr<const FrameFeatures>> features;
};

Walk walk(const Room& room, const std::vector<Pose>& truth, double drift_deg, std::size_t first_index = 0,
          int segment = 0, const Pose& start = Pose::Identity()) {
  Walk w;
  w.truth = truth;
  Pose T = start;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    auto f = std::make_shared<FrameFeatures>(observe(room, truth[i], first_index + 10 * i));
    KeyframeEvent k;
    k.frame.index = f->frame_index;
    k.frame.timestamp_s = f->timestamp_s;
    k.segment = segment;
    if (i == 0) {
      k.segment_start = true;
    } else {
      k.registration = register_features(*w.features.back(), *f);
      EXPECT_TRUE(k.registration.valid) << "step " << i;
      k.registration.T_origin_candidate =
          k.registration.T_origin_candidate * Pose(Eigen::AngleAxisd(drift_deg * kPi / 180.0, Eigen::Vector3d::UnitY()));
      k.reference_frame_index = w.events.back().frame.index;
      T = T * k.registration.T_origin_candidate;
    }
    k.T_world_camera = T;
    w.events.push_back(k);
    w.features.push_back(f);
  }
  return w;
}

// Out along the room and back: 3 m at 0.25 m a keyframe looking ahead, then back 3 m on a
// line 0.3 m to the side, still looking the same way (the way back sees what the way out saw).
std::vector<Pose> out_and_back() {
  std::vector<Pose> t;
  for (int i = 0; i <= 12; ++i) t.push_back(camera({0.25 * i, 0.0, 0.5}, 0.0));
  for (int i = 1; i <= 12; ++i) t.push_back(camera({3.0 - 0.25 * i, 0.3 * std::min(1.0, i / 3.0), 0.5}, 0.02 * i));
  return t;
}

using Graph = KeyframeGraph<FrameFeatures>;

Graph make_graph(BackendSettings s, Graph::Optimize opt = {}) {
  return Graph(s, register_features, {}, std::move(opt));
}

TEST(AppearanceIndex, FindsTheKeyframeThatSeesTheSameLandmarks) {
  const Room room(1);
  AppearanceIndex index;
  const std::vector<Pose> t = out_and_back();
  for (std::size_t i = 0; i < 13; ++i) index.add(i, observe(room, t[i], i).descriptors);
  // The same view as keyframe 5, half the landmarks missing: keyframe 5 (or a neighbour) first.
  FrameFeatures q = observe(room, t[5], 99);
  const auto best = index.query(q.descriptors, 3, [](std::size_t) { return false; });
  ASSERT_FALSE(best.empty());
  EXPECT_EQ(best.front().first, 5u);
  EXPECT_GT(best.front().second, 0.5);
  // A room it never saw: no keyframe scores.
  const Room other(2);
  const auto none = index.query(observe(other, t[5], 0).descriptors, 3, [](std::size_t) { return false; });
  for (const auto& [id, score] : none) EXPECT_LT(score, 0.01) << id;
  // Excluded ids are never returned.
  for (const auto& [id, score] : index.query(q.descriptors, 13, [](std::size_t id) { return id == 5; })) EXPECT_NE(id, 5u);
}

TEST(AppearanceIndex, IsDeterministicAndRejectsMixedDescriptorsAndRepeatedKeyframes) {
  const Room room(1);
  const std::vector<Pose> t = out_and_back();
  AppearanceIndex a, b;
  for (std::size_t i = 0; i < 10; ++i) a.add(i, observe(room, t[i], i).descriptors), b.add(i, observe(room, t[i], i).descriptors);
  const Descriptors q = observe(room, t[4], 0).descriptors;
  EXPECT_EQ(a.query(q, 5, [](std::size_t) { return false; }), b.query(q, 5, [](std::size_t) { return false; }));
  Descriptors f;
  f.kind = Descriptors::Kind::kFloat;
  f.rows = 1;
  f.cols = 4;
  f.floats = {1, 2, 3, 4};
  EXPECT_THROW(a.add(11, f), InvalidArgument);
  EXPECT_THROW(a.add(3, q), InvalidArgument);  // keyframe 3 is in the index
  AppearanceSettings bad;
  bad.tables = 0;
  EXPECT_THROW(AppearanceIndex{bad}, InvalidArgument);
}

TEST(KeyframeGraph, ClosesTheLoopWithTheTrueRelativePose) {
  const Room room(1);
  const Walk w = walk(room, out_and_back(), 0.3);
  BackendSettings s;
  Graph g = make_graph(s);
  for (std::size_t i = 0; i < w.events.size(); ++i) g.add(w.events[i], w.features[i]);
  std::size_t accepted = 0;
  for (const auto& e : g.graph().edges) {
    if (e.kind != EdgeKind::kLoop) continue;
    ++accepted;
    // Node i is keyframe i: the loop's measurement is the true relative pose (noise-free world).
    const Pose truth = w.truth[e.from].inverse() * w.truth[e.to];
    const PoseDifference d = pose_difference(truth, e.T_from_to);
    EXPECT_LT(d.translation_m, 1e-6) << e.from << " -> " << e.to;
    EXPECT_LT(d.rotation_deg, 1e-5);
    EXPECT_GE(e.to, e.from + s.exclude_recent);
    EXPECT_TRUE(e.information.allFinite());
    EXPECT_GT(e.information.determinant(), 0.0);
  }
  EXPECT_GE(accepted, 3u);  // the way back passes the way out's views
  for (const auto& c : g.candidates()) EXPECT_EQ(c.accepted, c.reason.empty()) << c.reason;
  EXPECT_EQ(g.piece_count(), 1u);
  // Local edges tie each keyframe to the ones before its reference.
  std::size_t local = 0;
  for (const auto& e : g.graph().edges) local += e.kind == EdgeKind::kLocal ? 1 : 0;
  EXPECT_GT(local, w.events.size());
}

TEST(KeyframeGraph, CallsTheOptimiserWhenALoopIsAccepted) {
  const Room room(1);
  const Walk w = walk(room, out_and_back(), 0.3);
  std::size_t calls = 0, loop_edges_seen = 0;
  Graph g = make_graph(BackendSettings{}, [&](PoseGraph& pg) {
    ++calls;
    for (const auto& e : pg.edges) loop_edges_seen += e.kind == EdgeKind::kLoop ? 1 : 0;
    return std::vector<std::size_t>{};
  });
  std::size_t optimized = 0;
  for (std::size_t i = 0; i < w.events.size(); ++i) optimized += g.add(w.events[i], w.features[i]).optimized ? 1 : 0;
  EXPECT_GT(optimized, 0u);
  EXPECT_EQ(calls, optimized);
  EXPECT_GT(loop_edges_seen, 0u);
  EXPECT_EQ(g.optimizations(), calls);
}

TEST(KeyframeGraph, WithoutLoopsOnlyOdometryAndLocalEdges) {
  const Room room(1);
  const Walk w = walk(room, out_and_back(), 0.3);
  BackendSettings s;
  s.loops = false;
  Graph g = make_graph(s);
  for (std::size_t i = 0; i < w.events.size(); ++i) g.add(w.events[i], w.features[i]);
  for (const auto& e : g.graph().edges) EXPECT_NE(e.kind, EdgeKind::kLoop);
  EXPECT_TRUE(g.candidates().empty());
  // The poses are the odometry's: the drift is still there.
  const PoseDifference end = pose_difference(w.truth.front().inverse() * w.truth.back(), g.graph().nodes.back().T_world_camera);
  EXPECT_GT(end.rotation_deg, 5.0);  // 24 steps of 0.3 deg
}

// The floor is added to each registration's covariance: an edge's covariance is the one without
// the floor plus the floor's variances on the diagonal (rotation first, then position), so no
// edge claims to be surer than the floor, however many inliers it has.
TEST(KeyframeGraph, EveryEdgesCovarianceIsTheRegistrationsPlusTheFloor) {
  const Room room(1);
  const Walk w = walk(room, out_and_back(), 0.3);
  BackendSettings none;
  none.edge_floor_m = 0.0;
  none.edge_floor_deg = 0.0;
  const BackendSettings floored;  // the defaults
  ASSERT_GT(floored.edge_floor_m, 0.0);
  ASSERT_GT(floored.edge_floor_deg, 0.0);
  Graph a = make_graph(none), b = make_graph(floored);
  for (std::size_t i = 0; i < w.events.size(); ++i) a.add(w.events[i], w.features[i]), b.add(w.events[i], w.features[i]);
  ASSERT_EQ(a.graph().edges.size(), b.graph().edges.size());
  ASSERT_GT(a.graph().edges.size(), w.events.size());
  const double fr = floored.edge_floor_deg * kPi / 180.0, ft = floored.edge_floor_m;
  Eigen::Matrix<double, 6, 1> floor;
  floor << fr * fr, fr * fr, fr * fr, ft * ft, ft * ft, ft * ft;
  double smallest_unfloored_sigma_m = 1.0;
  for (std::size_t i = 0; i < a.graph().edges.size(); ++i) {
    const auto& ea = a.graph().edges[i];
    const auto& eb = b.graph().edges[i];
    ASSERT_EQ(ea.from, eb.from);
    ASSERT_EQ(ea.to, eb.to);
    const Information6 Ca = ea.information.inverse(), Cb = eb.information.inverse();
    Information6 expected = Ca;
    expected.diagonal() += floor;
    EXPECT_LT((Cb - expected).norm(), 1e-9 * expected.norm()) << "edge " << i;
    for (int k = 0; k < 6; ++k) EXPECT_GE(Cb(k, k), floor(k) * (1.0 - 1e-9)) << "edge " << i << " axis " << k;
    smallest_unfloored_sigma_m = std::min(smallest_unfloored_sigma_m, std::sqrt(Ca(3, 3)));
  }
  // The registrations' own claims go below the floor (the surest edge's position sigma is a
  // fraction of it), so the floor is what bounds them here.
  EXPECT_LT(smallest_unfloored_sigma_m, 0.5 * ft);
}

// A registration that gives a direction no information at all (min_information 0 keeps it so)
// keeps none with the floor: the edge's information stays finite, zero along that direction.
TEST(KeyframeGraph, TheFloorKeepsADirectionWithoutInformationWithoutIt) {
  const Room room(1);
  Walk w = walk(room, out_and_back(), 0.0);
  const std::size_t k = 5;
  // One sigma of 1 mm / 1 mrad on every axis but the position's x, which has nothing.
  Information6& I = w.events[k].registration.information;
  I = Information6::Identity() * 1e6;
  I(3, 3) = 0.0;
  BackendSettings s;
  s.min_information = 0.0;
  s.loops = false;
  ASSERT_GT(s.edge_floor_m, 0.0);
  Graph g = make_graph(s);
  for (std::size_t i = 0; i < w.events.size(); ++i) g.add(w.events[i], w.features[i]);
  bool seen = false;
  for (const auto& e : g.graph().edges) {
    EXPECT_TRUE(e.information.allFinite()) << e.from << " -> " << e.to;
    if (e.kind != EdgeKind::kOdometry || e.to != k) continue;
    seen = true;
    EXPECT_LT(e.information.row(3).cwiseAbs().maxCoeff(), 1e-9 * e.information.norm());
    EXPECT_GT(e.information(4, 4), 0.0);
  }
  EXPECT_TRUE(seen);
}

// A loop the consistency check removed is judged again at the next optimisation: the optimiser
// sees it active again, and the candidate's verdict is the last optimisation's.
TEST(KeyframeGraph, ALoopTheCheckRemovedIsJudgedAgainAtTheNextOptimisation) {
  const Room room(1);
  const Walk w = walk(room, out_and_back(), 0.3);
  std::size_t calls = 0, removed_first = 0;
  std::vector<std::size_t> active_loops_seen;
  Graph g = make_graph(BackendSettings{}, [&](PoseGraph& pg) {
    ++calls;
    std::size_t active = 0;
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < pg.edges.size(); ++i) {
      if (pg.edges[i].kind != EdgeKind::kLoop) continue;
      active += pg.edges[i].active ? 1 : 0;
      if (calls == 1) pg.edges[i].active = false, out.push_back(i);  // the first check removes every loop
    }
    active_loops_seen.push_back(active);
    removed_first += out.size();
    return out;
  });
  std::size_t removed_reported = 0;
  bool removed_after_first = false;
  for (std::size_t i = 0; i < w.events.size(); ++i) {
    const GraphUpdate up = g.add(w.events[i], w.features[i]);
    removed_reported += up.edges_removed;
    if (calls == 1 && up.optimized)
      for (const auto& c : g.candidates()) removed_after_first = removed_after_first || (c.accepted && c.removed);
  }
  g.finish();  // (unless the last add() optimised)
  ASSERT_GE(calls, 2u);
  EXPECT_GT(removed_first, 0u);
  EXPECT_EQ(removed_reported, removed_first);
  EXPECT_TRUE(removed_after_first);
  // Every later optimisation saw every loop accepted so far, the removed one included.
  std::size_t loops = 0;
  for (const auto& e : g.graph().edges) loops += e.kind == EdgeKind::kLoop ? 1 : 0;
  EXPECT_EQ(active_loops_seen.back(), loops);
  for (std::size_t k = 1; k < active_loops_seen.size(); ++k) EXPECT_GE(active_loops_seen[k], active_loops_seen[k - 1]);
  for (const auto& e : g.graph().edges) EXPECT_TRUE(e.active);
  for (const auto& c : g.candidates()) EXPECT_FALSE(c.removed) << c.from_frame_index << " -> " << c.to_frame_index;
}

TEST(KeyframeGraph, RejoinsABrokenSegmentWhereItWas) {
  const Room room(1);
  const std::vector<Pose> t = out_and_back();
  // Segment 0: keyframes 0..15; a break; segment 1 starts, placed at the last pose (as the
  // front-end places it), and continues 16..24.
  const Walk a = walk(room, std::vector<Pose>(t.begin(), t.begin() + 16), 0.0);
  const Walk b = walk(room, std::vector<Pose>(t.begin() + 16, t.end()), 0.0, 160, 1, a.events.back().T_world_camera);
  Graph g = make_graph(BackendSettings{});
  for (std::size_t i = 0; i < a.events.size(); ++i) g.add(a.events[i], a.features[i]);
  bool joined = false;
  for (std::size_t i = 0; i < b.events.size(); ++i) joined = g.add(b.events[i], b.features[i]).joined || joined;
  EXPECT_TRUE(joined);
  EXPECT_EQ(g.piece_count(), 1u);
  // After the join every keyframe sits where the truth has it (relative to keyframe 0).
  const Pose T0 = t.front().inverse();
  for (std::size_t i = 0; i < g.graph().nodes.size(); ++i) {
    const PoseDifference d = pose_difference(T0 * t[i], g.graph().nodes[i].T_world_camera);
    EXPECT_LT(d.translation_m, 1e-6) << "keyframe " << i;
    EXPECT_LT(d.rotation_deg, 1e-4) << "keyframe " << i;
  }
  std::size_t joins = 0;
  for (const auto& c : g.candidates()) joins += c.join && c.accepted ? 1 : 0;
  EXPECT_EQ(joins, 1u);
  // The segment's first keyframe joins, confirmed through the target's reference keyframe.
  bool first_joined = false;
  for (const auto& c : g.candidates()) first_joined = first_joined || (c.join && c.accepted && c.from_frame_index == 160);
  EXPECT_TRUE(first_joined);
}

TEST(KeyframeGraph, NeverJoinsUnrelatedPieces) {
  const Room room(1), other(2);
  const std::vector<Pose> t = out_and_back();
  const Walk a = walk(room, std::vector<Pose>(t.begin(), t.begin() + 13), 0.0);
  const Walk b = walk(other, std::vector<Pose>(t.begin(), t.begin() + 13), 0.0, 500, 1, a.events.back().T_world_camera);
  Graph g = make_graph(BackendSettings{});
  for (std::size_t i = 0; i < a.events.size(); ++i) g.add(a.events[i], a.features[i]);
  for (std::size_t i = 0; i < b.events.size(); ++i) EXPECT_FALSE(g.add(b.events[i], b.features[i]).joined);
  EXPECT_EQ(g.piece_count(), 2u);
  for (const auto& c : g.candidates()) EXPECT_FALSE(c.accepted) << c.from_frame_index << " -> " << c.to_frame_index;
  const std::vector<int> p = g.pieces();
  EXPECT_EQ(p.front(), 0);
  EXPECT_EQ(p.back(), 1);
}

TEST(KeyframeGraph, AnUnconfirmedLoopIsRejected) {
  // The keyframe before the query sees another room: the loop cannot be confirmed.
  const Room room(1), other(2);
  const std::vector<Pose> t = out_and_back();
  Walk w = walk(room, t, 0.0);
  BackendSettings s;
  s.local_edges = 0;
  Graph g = make_graph(s);
  const std::size_t q = 18;  // on the way back, over keyframe 6's view
  for (std::size_t i = 0; i < w.events.size() && i <= q; ++i) {
    if (i == q - 1) w.features[i] = std::make_shared<FrameFeatures>(observe(other, t[i], w.events[i].frame.index));
    g.add(w.events[i], w.features[i]);
  }
  bool seen = false;
  for (const auto& c : g.candidates())
    if (c.from_frame_index == w.events[q].frame.index) {
      seen = true;
      EXPECT_FALSE(c.accepted);
      EXPECT_NE(c.reason.find("not confirmed"), std::string::npos) << c.reason;
    }
  EXPECT_TRUE(seen);
}

// With a parallel hook that always has threads, a keyframe's local edges and its loop and join
// candidates (three at a time, so some after the accepted one needlessly) are registered
// concurrently: the graph, its poses and every candidate's record are the same bits as in turn.
// optimize_every: after accepted loops the graph waits until optimize_every keyframes have come
// since the last optimisation; finish() optimises what waits, and nothing when the last add()
// optimised. Every optimisation sees every loop accepted before it.
TEST(KeyframeGraph, OptimisesAfterLoopsAtMostEveryOptimizeEveryKeyframes) {
  const Room room(1);
  const Walk w = walk(room, out_and_back(), 0.3);
  for (const std::size_t every : {1u, 3u}) {
    BackendSettings s;
    s.optimize_every = every;
    std::size_t calls = 0, loops_at_last_call = 0;
    Graph g = make_graph(s, [&](PoseGraph& pg) {
      ++calls;
      loops_at_last_call = 0;
      for (const auto& e : pg.edges) loops_at_last_call += e.kind == EdgeKind::kLoop ? 1 : 0;
      return std::vector<std::size_t>{};
    });
    std::vector<std::size_t> optimised_at;
    std::size_t accepted = 0, with_loops = 0, first_loop = w.events.size();
    for (std::size_t i = 0; i < w.events.size(); ++i) {
      const GraphUpdate up = g.add(w.events[i], w.features[i]);
      accepted += up.loops_accepted;
      with_loops += up.loops_accepted > 0 ? 1 : 0;
      if (up.loops_accepted > 0) first_loop = std::min(first_loop, i);
      if (up.optimized) optimised_at.push_back(i);
    }
    ASSERT_GE(accepted, 3u) << every;  // loops on most keyframes of the way back
    ASSERT_FALSE(optimised_at.empty()) << every;
    EXPECT_GE(optimised_at.front(), first_loop) << every;
    for (std::size_t k = 1; k < optimised_at.size(); ++k) EXPECT_GE(optimised_at[k] - optimised_at[k - 1], every) << every;
    const bool last_optimised = optimised_at.back() + 1 == w.events.size();
    EXPECT_EQ(g.finish(), !last_optimised) << every;
    EXPECT_EQ(loops_at_last_call, accepted) << every;  // the last optimisation saw them all
    EXPECT_EQ(calls, optimised_at.size() + (last_optimised ? 0 : 1)) << every;
    // 1: after every keyframe that closed a loop; 3: fewer.
    if (every == 1) {
      EXPECT_EQ(optimised_at.size(), with_loops);
    } else {
      EXPECT_LT(optimised_at.size(), with_loops);
    }
  }
}

TEST(KeyframeGraph, ConcurrentRegistrationsGiveTheSameGraphAsInTurn) {
  const Room room(1);
  const std::vector<Pose> t = out_and_back();
  // A loop walk, then a break and a second segment to re-join (as in RejoinsABrokenSegmentWhereItWas).
  const Walk a = walk(room, std::vector<Pose>(t.begin(), t.begin() + 16), 0.3);
  const Walk b = walk(room, std::vector<Pose>(t.begin() + 16, t.end()), 0.3, 160, 1, a.events.back().T_world_camera);
  std::atomic<std::size_t> concurrent_calls{0};
  const auto run = [&](bool parallel) {
    Graph g = make_graph(BackendSettings{});
    if (parallel)
      g.set_parallel([&](std::size_t n, const std::function<void(std::size_t)>& body) {
        std::vector<std::thread> pool;
        for (std::size_t i = 0; i < n; ++i) pool.emplace_back([&body, i] { body(i); });
        for (auto& th : pool) th.join();
        ++concurrent_calls;
        return true;
      }, 3);
    for (std::size_t i = 0; i < a.events.size(); ++i) g.add(a.events[i], a.features[i]);
    for (std::size_t i = 0; i < b.events.size(); ++i) g.add(b.events[i], b.features[i]);
    g.finish();
    return g;
  };
  const Graph seq = run(false), par = run(true);
  EXPECT_GT(concurrent_calls.load(), a.events.size());  // local edges of (almost) every keyframe, and candidates
  ASSERT_EQ(seq.graph().nodes.size(), par.graph().nodes.size());
  for (std::size_t i = 0; i < seq.graph().nodes.size(); ++i)
    EXPECT_TRUE(seq.graph().nodes[i].T_world_camera.matrix() == par.graph().nodes[i].T_world_camera.matrix()) << i;
  ASSERT_EQ(seq.graph().edges.size(), par.graph().edges.size());
  std::size_t loops = 0, joins = 0;
  for (std::size_t i = 0; i < seq.graph().edges.size(); ++i) {
    const PoseGraphEdge &x = seq.graph().edges[i], &y = par.graph().edges[i];
    EXPECT_EQ(x.from, y.from);
    EXPECT_EQ(x.to, y.to);
    EXPECT_EQ(x.kind, y.kind);
    EXPECT_TRUE(x.T_from_to.matrix() == y.T_from_to.matrix()) << i;
    EXPECT_TRUE(x.information == y.information) << i;
    loops += x.kind == EdgeKind::kLoop ? 1 : 0;
    joins += x.kind == EdgeKind::kJoin ? 1 : 0;
  }
  EXPECT_GT(loops, 0u);  // both kinds of candidate were verified concurrently
  EXPECT_EQ(joins, 1u);
  ASSERT_EQ(seq.candidates().size(), par.candidates().size());
  std::size_t after_the_loop = 0;
  for (std::size_t i = 0; i < seq.candidates().size(); ++i) {
    const LoopCandidate &x = seq.candidates()[i], &y = par.candidates()[i];
    EXPECT_EQ(x.from_frame_index, y.from_frame_index);
    EXPECT_EQ(x.to_frame_index, y.to_frame_index);
    EXPECT_EQ(x.source, y.source);
    EXPECT_EQ(x.score, y.score);
    EXPECT_EQ(x.inliers, y.inliers);
    EXPECT_EQ(x.overlap, y.overlap);
    EXPECT_EQ(x.accepted, y.accepted);
    EXPECT_EQ(x.reason, y.reason);
    EXPECT_EQ(x.join, y.join);
    EXPECT_EQ(x.removed, y.removed);
    EXPECT_EQ(x.edge, y.edge);
    after_the_loop += x.reason == "the keyframe has its loop" ? 1 : 0;
  }
  EXPECT_GT(after_the_loop, 0u);  // candidates after a loop, where results computed ahead are dropped
}

TEST(KeyframeGraph, RejectsBadInput) {
  Graph g = make_graph(BackendSettings{});
  KeyframeEvent k;
  EXPECT_THROW(g.add(k, nullptr), InvalidArgument);
  EXPECT_THROW(Graph(BackendSettings{}, {}, {}, {}), InvalidArgument);
  // Settings outside their domain are named (BackendSettings::validate).
  const auto message = [](BackendSettings s) {
    try {
      make_graph(s);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  BackendSettings s;
  s.edge_floor_m = -0.01;
  EXPECT_NE(message(s).find("edge_floor_m"), std::string::npos) << message(s);
  s = BackendSettings{};
  s.optimize_every = 0;
  EXPECT_NE(message(s).find("optimize_every"), std::string::npos) << message(s);
  s = BackendSettings{};
  s.verify.min_overlap = 1.5;
  EXPECT_NE(message(s).find("verify.min_overlap"), std::string::npos) << message(s);
  s = BackendSettings{};
  s.proximity_m = std::nan("");
  EXPECT_NE(message(s).find("proximity_m"), std::string::npos) << message(s);
  EXPECT_EQ(message(BackendSettings{}), "no error");
}

}  // namespace
}  // namespace ifs
