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
  /// Runs body(0), ..., body(n - 1), concurrently, and returns true; or runs nothing and returns
  /// false (no threads to spare now: the graph then works in turn). The registrations are then
  /// called from several threads at once, and must be safe to.
  using Parallel = std::function<bool(std::size_t n, const std::function<void(std::size_t)>& body)>;

  KeyframeGraph(BackendSettings s, RegisterFeatures reg, RegisterDense dense, Optimize opt)
      : s_((s.validate(), std::move(s))), reg_(std::move(reg)), dense_(std::move(dense)), opt_(std::move(opt)),
        index_(s_.appearance) {
    if (!reg_) throw InvalidArgument("KeyframeGraph: a feature registration is needed");
  }

  /// Lets the graph run the registrations of one keyframe concurrently where `parallel` has
  /// threads to spare: its local edges, and its loop and join candidates `width` at a time (a
  /// candidate after the keyframe's accepted loops, or after the accepted join, may then be
  /// verified needlessly: its result is dropped). The output is the same bits either way.
  void set_parallel(Parallel parallel, std::size_t width) {
    parallel_ = std::move(parallel);
    parallel_width_ = std::max<std::size_t>(1, width);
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
    } else if (s_.loops && ++since_loop_check_ >= s_.loop_every) {
      since_loop_check_ = 0;
      const std::size_t accepted = detect_loops(id);
      up.loops_accepted = accepted;
      changed = accepted > 0;
    }
    index_.add(id, kf_[id].features->descriptors);
    waiting_ = waiting_ || changed;
    ++since_optimize_;
    if (waiting_ && s_.optimize && opt_ && (up.joined || since_optimize_ >= s_.optimize_every)) {
      up.edges_removed = optimize();
      up.optimized = true;
    }
    return up;
  }

  /// Final optimisation (after the last keyframe), unless the last keyframe's add() optimised.
  /// Returns whether it ran.
  bool finish() {
    if (!s_.optimize || !opt_ || graph_.edges.empty() || (optimizations_ > 0 && since_optimize_ == 0)) return false;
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
    const double fr = s_.edge_floor_deg * EIGEN_PI / 180.0, ft = s_.edge_floor_m;  // (>= 0: validate())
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

  // Runs body(0..n-1): concurrently where parallel_ can, else in turn.
  void for_each_index(std::size_t n, const std::function<void(std::size_t)>& body) const {
    if (n > 1 && parallel_ && parallel_(n, body)) return;
    for (std::size_t i = 0; i < n; ++i) body(i);
  }

  // The verification of a keyframe's candidates (`targets`, in order): each when verified()
  // asks, or, where parallel_ has threads to spare now, that one and the next parallel_width_ - 1
  // at once. Each candidate's verify() reads only what no earlier candidate's acceptance changes,
  // so a result computed ahead is the one verify() would give in turn; those after the
  // keyframe's last accepted loop (or the accepted join) are dropped.
  struct Verifications {
    std::size_t id = 0;
    bool join = false;
    const std::vector<std::pair<std::size_t, std::string>>* targets = nullptr;
    const std::vector<double>* scores = nullptr;
    std::vector<LoopCandidate> c;
    std::vector<RigidResult> r;
    std::vector<char> ok, done;
  };
  Verifications verifications(std::size_t id, const std::vector<std::pair<std::size_t, std::string>>& targets,
                              const std::vector<double>& scores, bool join) const {
    Verifications v;
    v.id = id;
    v.join = join;
    v.targets = &targets;
    v.scores = &scores;
    v.c.resize(targets.size());
    v.r.resize(targets.size());
    v.ok.assign(targets.size(), 0);
    v.done.assign(targets.size(), 0);
    return v;
  }
  // Candidate t's verification, into c and r.
  bool verified(Verifications& v, std::size_t t, LoopCandidate& c, RigidResult& r) const {
    const auto& targets = *v.targets;
    const auto run = [&](std::size_t i) { v.ok[i] = verify(targets[i].first, v.id, v.c[i], v.r[i]) ? 1 : 0; };
    if (!v.done[t]) {
      const std::size_t end = std::min(targets.size(), t + std::max<std::size_t>(1, parallel_width_));
      for (std::size_t i = t; i < end; ++i) {
        v.c[i] = candidate(v.id, targets[i].first, targets[i].second, (*v.scores)[i]);
        v.c[i].join = v.join;
      }
      if (end - t > 1 && parallel_ && parallel_(end - t, [&](std::size_t k) { run(t + k); })) {
        std::fill(v.done.begin() + std::ptrdiff_t(t), v.done.begin() + std::ptrdiff_t(end), 1);
      } else {
        run(t);
        v.done[t] = 1;
      }
    }
    c = std::move(v.c[t]);
    r = std::move(v.r[t]);
    return v.ok[t] != 0;
  }

  void add_local_edges(std::size_t id, std::size_t ref) {
    std::vector<std::size_t> js;
    for (std::size_t j = id; j-- > 0 && js.size() < s_.local_edges;) {
      if (j == ref || segment_of(j) != segment_of(id)) continue;
      if (find(j) != find(id)) continue;
      js.push_back(j);
    }
    std::vector<RigidResult> rs(js.size());
    for_each_index(js.size(), [&](std::size_t t) { rs[t] = reg_(*kf_[js[t]].features, *kf_[id].features); });
    for (std::size_t t = 0; t < js.size(); ++t) {
      const RigidResult& r = rs[t];
      if (!r.valid) continue;
      const PoseDifference d = pose_difference(relative(js[t], id), r.T_origin_candidate);
      if (d.translation_m > s_.local_max_m || d.rotation_deg > s_.local_max_deg) continue;
      add_edge(js[t], id, r, EdgeKind::kLocal);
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
    // Only the accepted join changes the graph, and the search ends there.
    Verifications v = verifications(id, targets, scores, true);
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const std::size_t j = targets[t].first;
      LoopCandidate c = candidate(id, j, targets[t].second, scores[t]);
      c.join = true;
      RigidResult r;
      if (verified(v, t, c, r)) {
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
    // Accepting a loop adds an edge, which verify() does not read.
    Verifications v = verifications(id, targets, scores, false);
    std::size_t accepted = 0;
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const std::size_t j = targets[t].first;
      LoopCandidate c = candidate(id, j, targets[t].second, scores[t]);
      RigidResult r;
      if (accepted >= s_.max_loops_per_keyframe) {
        c.reason = "the keyframe has its loop";
      } else if (verified(v, t, c, r)) {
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
    waiting_ = false;
    since_optimize_ = 0;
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
  Parallel parallel_;
  std::size_t parallel_width_ = 1;
  AppearanceIndex index_;
  PoseGraph graph_;
  std::vector<Keyframe> kf_;
  std::vector<std::size_t> piece_;
  std::vector<LoopCandidate> candidates_;
  std::size_t since_loop_check_ = 0;
  std::size_t since_optimize_ = 0;  ///< keyframes added since the last optimisation
  bool waiting_ = false;            ///< loops or joins accepted since the last optimisation
  std::size_t optimizations_ = 0;
};

}  // namespace ifs
