// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// KeyframeGraph: the mapping back-end. Keyframes as the front-end emits them become nodes of a
// pose graph with their registration as the odometry edge; registrations to the previous k
// keyframes add local edges; verified loop closures and re-joins of broken segments add the
// edges that correct drift and glue segments; an optimiser (a callback: ifs::ceres provides
// one) moves the poses.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <ifs/core/error.hpp>
#include <ifs/core/features.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/mapping/appearance_index.hpp>
#include <ifs/mapping/backend_settings.hpp>
#include <ifs/mapping/pose_graph.hpp>
#include <ifs/pipeline/records.hpp>
#include <ifs/registration/rigid_result.hpp>

namespace ifs {

/// One loop or join candidate and what became of it (loops.csv).
struct LoopCandidate {
  std::size_t from_frame_index = 0;  ///< the query keyframe
  std::size_t to_frame_index = 0;    ///< the earlier keyframe it was matched to
  std::string source;                ///< "proximity", "appearance", "rejoin-last", "rejoin-appearance"
  double score = 0.0;                ///< appearance votes per descriptor (proximity: distance [m])
  int inliers = 0;
  double overlap = -1.0;             ///< of the dense refinement (-1: none)
  bool accepted = false;
  std::string reason;                ///< why it was rejected ("" when accepted)
  bool join = false;                 ///< it joins two pieces (a re-join)
  bool removed = false;              ///< accepted, then removed by the last optimisation's consistency check
  std::size_t edge = 0;              ///< its edge in the graph, when accepted
};

/// What one add() did.
struct GraphUpdate {
  bool optimized = false;  ///< the optimiser ran: earlier poses may have moved (poses())
  bool joined = false;     ///< a segment was joined to an earlier piece
  std::size_t loops_accepted = 0;
  std::size_t edges_removed = 0;
};

/// The back-end over features of type `Features` (FrameFeatures or derived; the pipeline's
/// FrameData carries the clouds dense refinement needs).
template <class Features>
class KeyframeGraph {
 public:
  /// Registers `candidate` to `origin` (T_origin_candidate) by features: the front-end's matcher
  /// and estimator.
  using RegisterFeatures = std::function<RigidResult(const Features& origin, const Features& candidate)>;
  /// Dense refinement from `initial` (may be empty: loops are then verified on features alone).
  using RegisterDense = std::function<RigidResult(const Features& origin, const Features& candidate, const Pose& initial)>;
  /// Optimises the graph's node poses in place; returns the edges it deactivated.
  using Optimize = std::function<std::vector<std::size_t>(PoseGraph&)>;

  KeyframeGraph(BackendSettings s, RegisterFeatures reg, RegisterDense dense, Optimize opt)
      : s_(std::move(s)), reg_(std::move(reg)), dense_(std::move(dense)), opt_(std::move(opt)), index_(s_.appearance) {
    if (!reg_) throw InvalidArgument("KeyframeGraph: a feature registration is needed");
  }

  /// Adds a keyframe as the front-end emitted it, with its features (kept while the graph lives).
  GraphUpdate add(const KeyframeEvent& k, std::shared_ptr<const Features> features) {
    if (!features) throw InvalidArgument("KeyframeGraph::add: keyframe " + std::to_string(k.frame.index) + " has no features");
    GraphUpdate up;
    const std::size_t id = graph_.nodes.size();
    PoseGraphNode n;
    n.frame_index = k.frame.index;
    n.timestamp_s = k.frame.timestamp_s;
    n.segment = k.segment;
    std::optional<std::size_t> ref;
    if (!k.segment_start && k.reference_frame_index) ref = node_of(*k.reference_frame_index);
    if (ref && k.registration.valid) {
      n.T_world_camera = graph_.nodes[*ref].T_world_camera * k.registration.T_origin_candidate;
    } else {
      n.T_world_camera = k.T_world_camera;  // a segment's start: placed where the front-end put it
    }
    graph_.nodes.push_back(n);
    kf_.push_back({std::move(features), ref});
    piece_.push_back(piece_.size());
    if (ref && k.registration.valid) {
      add_edge(*ref, id, k.registration, EdgeKind::kOdometry);
      unite(*ref, id);
    }
    if (ref) add_local_edges(id, *ref);

    bool changed = false;
    if (s_.rejoin && joinable(id)) {
      if (try_rejoin(id)) {
        up.joined = true;
        changed = true;
      }
    } else if (s_.loops && ++since_loop_check_ >= std::max<std::size_t>(1, s_.loop_every)) {
      since_loop_check_ = 0;
      const std::size_t accepted = detect_loops(id);
      up.loops_accepted = accepted;
      changed = accepted > 0;
    }
    index_.add(id, kf_[id].features->descriptors);
    if (changed && s_.optimize && opt_) {
      up.edges_removed = optimize();
      up.optimized = true;
    }
    return up;
  }

  /// Final optimisation (after the last keyframe). Returns whether it ran.
  bool finish() {
    if (!s_.optimize || !opt_ || graph_.edges.empty()) return false;
    optimize();
    return true;
  }

  const PoseGraph& graph() const noexcept { return graph_; }
  const std::vector<LoopCandidate>& candidates() const noexcept { return candidates_; }
  /// The piece (connected component of the graph) of each node, numbered from 0 in order of
  /// first appearance.
  std::vector<int> pieces() const {
    std::vector<int> out(graph_.nodes.size(), -1);
    std::vector<int> label(graph_.nodes.size(), -1);
    int next = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const std::size_t r = find(i);
      if (label[r] < 0) label[r] = next++;
      out[i] = label[r];
    }
    return out;
  }
  std::size_t piece_count() const {
    const std::vector<int> p = pieces();
    return p.empty() ? 0 : std::size_t(*std::max_element(p.begin(), p.end()) + 1);
  }
  std::size_t optimizations() const noexcept { return optimizations_; }
  /// Bytes the graph holds besides the keyframes' features (nodes, edges, appearance index).
  std::size_t memory_bytes() const {
    return graph_.nodes.capacity() * sizeof(PoseGraphNode) + graph_.edges.capacity() * sizeof(PoseGraphEdge) +
           kf_.capacity() * sizeof(Keyframe) + index_.memory_bytes() + candidates_.capacity() * sizeof(LoopCandidate);
  }
  const Features& features(std::size_t node) const { return *kf_.at(node).features; }

 private:
  struct Keyframe {
    std::shared_ptr<const Features> features;
    std::optional<std::size_t> reference;  ///< the node it was registered to
  };

  int segment_of(std::size_t node) const { return graph_.nodes[node].segment; }

  std::optional<std::size_t> node_of(std::size_t frame_index) const {
    for (std::size_t i = graph_.nodes.size(); i-- > 0;)
      if (graph_.nodes[i].frame_index == frame_index) return i;
    return std::nullopt;
  }

  // Union-find over nodes: the pieces.
  std::size_t find(std::size_t i) const {
    while (piece_[i] != i) i = piece_[i];
    return i;
  }
  void unite(std::size_t a, std::size_t b) {
    const std::size_t ra = find(a), rb = find(b);
    if (ra != rb) piece_[std::max(ra, rb)] = std::min(ra, rb);
  }

  Information6 edge_information(const RigidResult& r) const {
    Information6 I = r.information;
    if (!I.allFinite() || I.isZero(0.0)) {
      // The estimator gave none: from the residual and the support, isotropic.
      const double sigma_t = std::max(0.01, r.inlier_rmse_m) / std::sqrt(double(std::max(1, r.inliers)));
      const double sigma_r = sigma_t / 2.0;  // a lever of about 2 m
      I.setZero();
      I.diagonal() << Eigen::Vector3d::Constant(1.0 / (sigma_r * sigma_r)), Eigen::Vector3d::Constant(1.0 / (sigma_t * sigma_t));
    }
    I = 0.5 * (I + I.transpose());
    Eigen::SelfAdjointEigenSolver<Information6> es(I);
    const Eigen::Matrix<double, 6, 1> ev = es.eigenvalues().cwiseMax(s_.min_information);
    const Information6 A = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
    const double fr = std::max(0.0, s_.edge_floor_deg) * EIGEN_PI / 180.0, ft = std::max(0.0, s_.edge_floor_m);
    if (!(fr > 0.0) && !(ft > 0.0)) return A;
    // The floor F is a covariance added to the registration's (rotation first):
    // (A^-1 + F)^-1 = A (1 + F A)^-1, the transpose of (1 + A F)^-1 A. No inverse of A is taken,
    // so a direction without information (min_information 0) keeps none.
    const Eigen::Matrix<double, 6, 1> F = (Eigen::Matrix<double, 6, 1>() << fr * fr, fr * fr, fr * fr, ft * ft, ft * ft, ft * ft).finished();
    const Information6 X = (Information6::Identity() + A * F.asDiagonal()).partialPivLu().solve(A);
    return 0.5 * (X + X.transpose());
  }

  std::size_t add_edge(std::size_t from, std::size_t to, const RigidResult& r, EdgeKind kind) {
    PoseGraphEdge e;
    e.from = from;
    e.to = to;
    e.T_from_to = r.T_origin_candidate;
    e.information = edge_information(r);
    e.kind = kind;
    graph_.edges.push_back(e);
    return graph_.edges.size() - 1;
  }

  Pose relative(std::size_t from, std::size_t to) const {
    return graph_.nodes[from].T_world_camera.inverse() * graph_.nodes[to].T_world_camera;
  }

  void add_local_edges(std::size_t id, std::size_t ref) {
    std::size_t added = 0;
    for (std::size_t j = id; j-- > 0 && added < s_.local_edges;) {
      if (j == ref || segment_of(j) != segment_of(id)) continue;
      if (find(j) != find(id)) continue;
      ++added;
      RigidResult r = reg_(*kf_[j].features, *kf_[id].features);
      if (!r.valid) continue;
      const PoseDifference d = pose_difference(relative(j, id), r.T_origin_candidate);
      if (d.translation_m > s_.local_max_m || d.rotation_deg > s_.local_max_deg) continue;
      add_edge(j, id, r, EdgeKind::kLocal);
    }
  }

  // Share of a 4x4 grid over the candidate's keypoints that the inliers occupy.
  static double inlier_spread(const Features& cand, const RigidResult& r) {
    if (cand.keypoints.empty() || r.inlier_indices.empty()) return 0.0;
    Eigen::Vector2f lo = cand.keypoints.front(), hi = lo;
    for (const auto& p : cand.keypoints) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const Eigen::Vector2f ext = (hi - lo).cwiseMax(Eigen::Vector2f::Constant(1.0f));
    bool cell[4][4] = {};
    for (int i : r.inlier_indices) {
      if (i < 0 || std::size_t(i) >= cand.keypoints.size()) continue;
      const Eigen::Vector2f q = (cand.keypoints[std::size_t(i)] - lo).cwiseQuotient(ext) * 4.0f;
      cell[std::clamp(int(q.x()), 0, 3)][std::clamp(int(q.y()), 0, 3)] = true;
    }
    int n = 0;
    for (auto& row : cell)
      for (bool c : row) n += c ? 1 : 0;
    return n / 16.0;
  }

  // Registers node `query` to `target` with the loop gates. On success `out` holds the
  // registration T_target_query.
  bool verify(std::size_t target, std::size_t query, LoopCandidate& c, RigidResult& out) const {
    const LoopVerification& v = s_.verify;
    RigidResult r = reg_(*kf_[target].features, *kf_[query].features);
    c.inliers = r.inliers;
    if (!r.valid) return c.reason = std::string("registration: ") + (r.failure[0] ? r.failure : "invalid"), false;
    if (r.inliers < v.min_inliers) return c.reason = "too few inliers", false;
    if (!(r.sigma.translation_m <= v.max_sigma_m)) return c.reason = "position not determined (sigma)", false;
    if (inlier_spread(*kf_[query].features, r) < v.min_spread) return c.reason = "inliers not spread over the image", false;
    if (v.temporal) {
      // The same motion seen from a neighbouring keyframe: the keyframe before the query (in
      // its own segment) registered to the target must agree with the route through the query;
      // for a segment's first keyframe (none before it), the query registered to the keyframe
      // the target was registered to must agree with the route through the target.
      const std::optional<std::size_t> prev = kf_[query].reference;
      const std::optional<std::size_t> near = prev ? prev : kf_[target].reference;
      if (!near) return c.reason = "no neighbouring keyframe to confirm it", false;
      const RigidResult w = prev ? reg_(*kf_[target].features, *kf_[*prev].features)
                                 : reg_(*kf_[*near].features, *kf_[query].features);
      if (!w.valid) return c.reason = "not confirmed (the neighbouring keyframe does not register)", false;
      const Pose route = prev ? Pose(r.T_origin_candidate * relative(query, *prev))
                              : Pose(relative(*near, target) * r.T_origin_candidate);
      const PoseDifference dd = pose_difference(route, w.T_origin_candidate);
      if (dd.translation_m > v.consistency_m || dd.rotation_deg > v.consistency_deg)
        return c.reason = "not confirmed (the neighbouring keyframe disagrees)", false;
    }
    if (dense_) {
      RigidResult d = dense_(*kf_[target].features, *kf_[query].features, r.T_origin_candidate);
      c.overlap = d.correspondences > 0 ? double(d.inliers) / double(d.correspondences) : 0.0;
      // The overlap is judged here (min_overlap): the front-end's ICP asks more of neighbouring
      // frames than a loop's wider baseline gives.
      const bool overlap_only = std::string_view(d.failure) == "too little overlap";
      if (!d.valid && !overlap_only)
        return c.reason = std::string("dense refinement: ") + (d.failure[0] ? d.failure : "invalid"), false;
      if (c.overlap < v.min_overlap) return c.reason = "clouds overlap too little", false;
      const PoseDifference dd = pose_difference(r.T_origin_candidate, d.T_origin_candidate);
      if (dd.translation_m > v.max_refine_m || dd.rotation_deg > v.max_refine_deg)
        return c.reason = "dense refinement disagrees", false;
      // The dense alignment's pose is taken wherever it converged (also where its own overlap
      // test, stricter than a loop's, failed); directions the geometry leaves unobserved keep
      // the feature estimate's motion (the dense estimator starts from it and holds them).
      // (Taking it only where no direction was unobserved kept the feature pose for 29 of
      // 7-Scenes' 39 loops: across wide baselines those were 3.2 cm / 1.45 deg off the ground
      // truth (median), refined 2.9 cm / 1.05 deg.)
      r.T_origin_candidate = d.T_origin_candidate;
      r.information += d.information;
    }
    if (!c.join) {
      // A loop within a piece corrects the drift the graph accumulated between its ends: more
      // than odometry drifts is a loop to a look-alike place (a corridor's next door).
      const double path = path_length(target, query);
      const PoseDifference corr = pose_difference(relative(target, query), r.T_origin_candidate);
      if (corr.translation_m > v.drift_floor_m + v.max_drift_fraction * path ||
          corr.rotation_deg > v.drift_floor_deg + v.max_drift_deg_per_m * path)
        return c.reason = "correction beyond the odometry's drift", false;
    }
    out = std::move(r);
    return true;
  }

  // Length of the graph's estimated path from node a to node b (in node order).
  double path_length(std::size_t a, std::size_t b) const {
    if (a > b) std::swap(a, b);
    double len = 0.0;
    for (std::size_t i = a; i < b; ++i)
      len += (graph_.nodes[i + 1].T_world_camera.translation() - graph_.nodes[i].T_world_camera.translation()).norm();
    return len;
  }

  LoopCandidate candidate(std::size_t query, std::size_t target, const std::string& source, double score) const {
    LoopCandidate c;
    c.from_frame_index = graph_.nodes[query].frame_index;
    c.to_frame_index = graph_.nodes[target].frame_index;
    c.source = source;
    c.score = score;
    return c;
  }

  // A node whose piece holds no node of an earlier segment: its segment is not joined yet.
  bool joinable(std::size_t id) const {
    if (segment_of(id) == 0) return false;
    bool earlier = false;
    for (std::size_t j = 0; j < id; ++j) {
      if (segment_of(j) >= segment_of(id)) continue;
      if (find(j) == find(id)) return false;
      earlier = true;
    }
    return earlier;
  }

  bool try_rejoin(std::size_t id) {
    std::vector<std::pair<std::size_t, std::string>> targets;
    // The last keyframes of the segment before, most recent first.
    const int before = segment_of(id) - 1;
    for (std::size_t j = id; j-- > 0 && targets.size() < s_.rejoin_last;)
      if (segment_of(j) == before) targets.emplace_back(j, "rejoin-last");
    std::vector<double> scores(targets.size(), 0.0);
    const std::size_t root = find(id);
    for (const auto& [j, score] : index_.query(kf_[id].features->descriptors, s_.appearance_candidates, [&](std::size_t j) {
           return find(j) == root || std::any_of(targets.begin(), targets.end(), [&](const auto& t) { return t.first == j; });
         })) {
      if (score < s_.min_appearance_score) continue;
      targets.emplace_back(j, "rejoin-appearance");
      scores.push_back(score);
    }
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const std::size_t j = targets[t].first;
      LoopCandidate c = candidate(id, j, targets[t].second, scores[t]);
      c.join = true;
      RigidResult r;
      if (verify(j, id, c, r)) {
        // Move the query's piece rigidly so that the join holds, then tie it in.
        const Pose correction = graph_.nodes[j].T_world_camera * r.T_origin_candidate * graph_.nodes[id].T_world_camera.inverse();
        const std::size_t old_root = find(id);
        for (std::size_t i = 0; i < graph_.nodes.size(); ++i)
          if (find(i) == old_root) graph_.nodes[i].T_world_camera = correction * graph_.nodes[i].T_world_camera;
        c.accepted = true;
        c.edge = add_edge(j, id, r, EdgeKind::kJoin);
        unite(j, id);
        candidates_.push_back(std::move(c));
        return true;
      }
      candidates_.push_back(std::move(c));
    }
    return false;
  }

  std::size_t detect_loops(std::size_t id) {
    const std::size_t root = find(id);
    std::vector<std::pair<std::size_t, std::string>> targets;
    std::vector<double> scores;
    auto recent = [&](std::size_t j) { return j + s_.exclude_recent >= id; };
    auto taken = [&](std::size_t j) {
      return std::any_of(targets.begin(), targets.end(), [&](const auto& t) { return t.first == j; });
    };
    // Proximity: near the current estimate, far in the graph.
    std::vector<std::pair<double, std::size_t>> near;
    const Pose& Ti = graph_.nodes[id].T_world_camera;
    for (std::size_t j = 0; j < id; ++j) {
      if (recent(j) || find(j) != root) continue;
      const PoseDifference d = pose_difference(graph_.nodes[j].T_world_camera, Ti);
      if (d.translation_m <= s_.proximity_m && d.rotation_deg <= s_.proximity_deg) near.emplace_back(d.translation_m, j);
    }
    std::sort(near.begin(), near.end());
    for (std::size_t q = 0; q < near.size() && q < s_.proximity_candidates; ++q) {
      targets.emplace_back(near[q].second, "proximity");
      scores.push_back(near[q].first);
    }
    // Appearance: any piece (a loop into another piece is a join; here within the piece).
    for (const auto& [j, score] : index_.query(kf_[id].features->descriptors, s_.appearance_candidates + targets.size(),
                                                [&](std::size_t j) { return recent(j) || find(j) != root || taken(j); })) {
      if (score < s_.min_appearance_score) continue;
      if (targets.size() >= s_.proximity_candidates + s_.appearance_candidates) break;
      targets.emplace_back(j, "appearance");
      scores.push_back(score);
    }
    std::size_t accepted = 0;
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const std::size_t j = targets[t].first;
      LoopCandidate c = candidate(id, j, targets[t].second, scores[t]);
      RigidResult r;
      if (accepted >= s_.max_loops_per_keyframe) {
        c.reason = "the keyframe has its loop";
      } else if (verify(j, id, c, r)) {
        c.accepted = true;
        c.edge = add_edge(j, id, r, EdgeKind::kLoop);
        ++accepted;
      }
      candidates_.push_back(std::move(c));
    }
    return accepted;
  }

  // Every optimisation judges every loop and join afresh: one the consistency check removed
  // while the graph knew less may agree with it now (a removal is not for ever; the last
  // optimisation's verdict is the run's).
  std::size_t optimize() {
    for (auto& e : graph_.edges)
      if (e.kind == EdgeKind::kLoop || e.kind == EdgeKind::kJoin) e.active = true;
    const std::vector<std::size_t> removed = opt_(graph_);
    ++optimizations_;
    for (auto& c : candidates_) c.removed = false;
    for (std::size_t e : removed)
      for (auto& c : candidates_)
        if (c.accepted && c.edge == e) c.removed = true;
    return removed.size();
  }

  BackendSettings s_;
  RegisterFeatures reg_;
  RegisterDense dense_;
  Optimize opt_;
  AppearanceIndex index_;
  PoseGraph graph_;
  std::vector<Keyframe> kf_;
  std::vector<std::size_t> piece_;
  std::vector<LoopCandidate> candidates_;
  std::size_t since_loop_check_ = 0;
  std::size_t optimizations_ = 0;
};

}  // namespace ifs
