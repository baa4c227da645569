// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The mapping back-end's settings (KeyframeGraph, AppearanceIndex): PipelineConfig holds them.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include <ifs/core/error.hpp>

namespace ifs {

struct AppearanceSettings {
  int tables = 8;          ///< hash tables
  int bits = 14;           ///< key bits per table (binary: sampled descriptor bits; float: hyperplanes)
  std::uint64_t seed = 7;  ///< of the sampled bits and hyperplanes (deterministic)
  /// A query descriptor near descriptors of more keyframes than this votes for none of them (a
  /// descriptor common to everything, a plain wall's, says nothing about where one is).
  std::size_t max_bucket_keyframes = 32;
  /// Near: Hamming distance at most this [bits] (binary; ORB's true matches are mostly under
  /// 50 of 256, unrelated pairs near 128), or L2 distance at most this ratio of the query's norm (float).
  int max_hamming = 50;
  float max_float_distance_ratio = 0.5f;
};

/// How a loop or join candidate is verified, beyond the registration's own validity.
struct LoopVerification {
  int min_inliers = 25;          ///< feature inliers (the front-end's steps need far fewer)
  double max_sigma_m = 0.03;     ///< one-sigma position bound of the feature registration
  /// Share of a 4x4 grid over the candidate's keypoints that its inliers occupy: a loop seen
  /// through one corner of the image is not one.
  double min_spread = 0.25;
  /// Dense refinement from the feature estimate (when the estimator has one): its share of the
  /// candidate's cloud with a partner in the other cloud, and how far it may move the estimate.
  double min_overlap = 0.3;
  double max_refine_m = 0.10;
  /// A loop whose dense refinement turns the feature estimate by more than this is not
  /// determined: the two registrations disagree. Chosen on 7-Scenes frames 0-499 (the tuning
  /// half): the three loops there that are 3.3-3.8 deg off the ground truth were turned by
  /// 1.89-2.49 deg, the seven right ones by at most 1.59 deg (it was 3 deg).
  double max_refine_deg = 1.75;
  /// Temporal consistency: the keyframe before the query (in its segment) registered to the same
  /// target must agree with the route through the query (odometry edge, then the loop); for a
  /// segment's first keyframe, the query registered to the target's reference keyframe must
  /// agree with the route through the target.
  bool temporal = true;
  /// A loop (not a join) may correct the graph's relative pose of its two keyframes by at most
  /// drift_floor + max_drift_fraction x the path between them (and likewise in rotation): what
  /// odometry can have drifted. The loops that 7-Scenes' ground truth confirms needed at most
  /// 0.09 m and 4.4 deg over 1.7-4.8 m (2-5% of the path); a look-alike place needs the distance
  /// to it (a corridor's next door: metres).
  double drift_floor_m = 0.3;
  double max_drift_fraction = 0.1;
  double drift_floor_deg = 5.0;
  double max_drift_deg_per_m = 2.0;
  double consistency_m = 0.10;
  double consistency_deg = 3.0;
};

struct BackendSettings {
  /// Registrations to the previous k keyframes of the segment (besides the odometry edge's);
  /// one that disagrees with the graph's estimate by more than the bounds is left out.
  std::size_t local_edges = 3;
  double local_max_m = 0.25;
  double local_max_deg = 5.0;
  bool loops = true;
  /// Loop candidates are looked for at every `loop_every`-th keyframe (the seed: every 40th track node).
  std::size_t loop_every = 1;
  /// The most recent keyframes are never loop candidates (they are the local edges' business).
  std::size_t exclude_recent = 10;
  std::size_t appearance_candidates = 3;  ///< best appearance scores verified per query
  /// Loops accepted per query keyframe at most (candidates after it are logged, not verified:
  /// a second loop from the same keyframe adds little and each verification costs an ICP).
  std::size_t max_loops_per_keyframe = 1;
  double min_appearance_score = 0.02;     ///< votes per query descriptor
  std::size_t proximity_candidates = 2;   ///< nearest keyframes by the pose estimate, verified per query
  double proximity_m = 1.5;
  double proximity_deg = 45.0;
  LoopVerification verify;
  /// After a tracking break, each keyframe of a segment not yet joined is tried against the last
  /// `rejoin_last` keyframes of the segment before it, then by appearance over every other piece.
  bool rejoin = true;
  std::size_t rejoin_last = 6;
  bool optimize = true;
  /// The graph is optimised after a keyframe that accepted a loop or a join, but after a loop
  /// only once `optimize_every` keyframes have been added since the last optimisation: a
  /// revisit, where every keyframe closes a loop, waits for up to optimize_every - 1 keyframes
  /// and optimises once for their loops together (1: after every such keyframe). finish()
  /// optimises whatever is still waiting. On 7-Scenes frames 0-499 (the tuning half) 1 to 4 give
  /// the same ATE (0.0255 m) and the same 8 kept loops, with 9, 6, 5 and 5 optimisations; frames
  /// 500-999, the whole sequence and the strides confirm it (the same ATE to 0.1 mm for 1 to 4;
  /// the whole sequence 36, 21, 15 and 13 optimisations). 2, not 4: at 3 and 4 the whole
  /// sequence's mesh no longer registers to the ground truth's within `ifs eval mesh --refine`'s
  /// 100 iterations (the same Chamfer, 1.70 cm); at 1 and 2 it does in 10.
  std::size_t optimize_every = 2;
  /// Directions a registration leaves unobserved keep a weak constraint (information at least
  /// this on every axis: one sigma of 1 m or 1 rad) so that the graph stays solvable.
  double min_information = 1.0;
  /// The error a registration makes whatever its support, added to every edge's covariance (one
  /// sigma per axis, position and rotation; 0: none). A registration's information counts its
  /// inliers or ICP pairs as independent, so an edge with 300 inliers claims a fraction of a
  /// millimetre, while what limits it (depth bias, calibration, the colour-to-depth mapping)
  /// does not average out: without a floor the strongest loops had the largest chi2, and the
  /// consistency check removed 18 of 7-Scenes' 39 loops, the best among them. Set from the
  /// registrations' own error on 7-Scenes frames 0-499 (the tuning half): the odometry edges'
  /// median error against the ground truth, 1.27 cm and 0.385 deg, over 1.538 (the median of a
  /// chi with 3 degrees of freedom) per axis.
  double edge_floor_m = 0.008;
  double edge_floor_deg = 0.25;
  AppearanceSettings appearance;

  /// Throws InvalidArgument naming the first field outside its domain: counts that must be at
  /// least 1 (loop_every, optimize_every, verify.min_inliers), shares outside [0, 1]
  /// (verify.min_spread, verify.min_overlap), and distances, angles, scores, floors and
  /// informations that are negative or not finite (verify.max_sigma_m must be > 0). The
  /// appearance index checks its own settings.
  void validate() const {
    const auto bad = [](const std::string& what) { throw InvalidArgument("BackendSettings: " + what); };
    const auto non_negative = [&](double v, const char* name) {
      if (!(v >= 0.0) || !std::isfinite(v)) bad(std::string(name) + " must be >= 0 and finite");
    };
    if (loop_every < 1) bad("loop_every must be >= 1");
    if (optimize_every < 1) bad("optimize_every must be >= 1");
    if (verify.min_inliers < 1) bad("verify.min_inliers must be >= 1");
    if (!(verify.max_sigma_m > 0.0)) bad("verify.max_sigma_m must be > 0");
    if (!(verify.min_spread >= 0.0 && verify.min_spread <= 1.0)) bad("verify.min_spread must be in [0, 1]");
    if (!(verify.min_overlap >= 0.0 && verify.min_overlap <= 1.0)) bad("verify.min_overlap must be in [0, 1]");
    non_negative(verify.max_refine_m, "verify.max_refine_m");
    non_negative(verify.max_refine_deg, "verify.max_refine_deg");
    non_negative(verify.drift_floor_m, "verify.drift_floor_m");
    non_negative(verify.max_drift_fraction, "verify.max_drift_fraction");
    non_negative(verify.drift_floor_deg, "verify.drift_floor_deg");
    non_negative(verify.max_drift_deg_per_m, "verify.max_drift_deg_per_m");
    non_negative(verify.consistency_m, "verify.consistency_m");
    non_negative(verify.consistency_deg, "verify.consistency_deg");
    non_negative(local_max_m, "local_max_m");
    non_negative(local_max_deg, "local_max_deg");
    non_negative(min_appearance_score, "min_appearance_score");
    non_negative(proximity_m, "proximity_m");
    non_negative(proximity_deg, "proximity_deg");
    non_negative(min_information, "min_information");
    non_negative(edge_floor_m, "edge_floor_m");
    non_negative(edge_floor_deg, "edge_floor_deg");
  }
};

}  // namespace ifs
