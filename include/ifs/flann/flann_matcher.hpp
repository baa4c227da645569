// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Approximate descriptor matching with FLANN: an LSH index for binary descriptors (Hamming),
// a KD-tree for float descriptors (L2). Needs ifs::flann; this header includes no FLANN header.
#pragma once

#include <memory>
#include <vector>

#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/core/features.hpp>

namespace ifs {

/// FLANN index parameters; `matching` holds the ratio / mutual / distance rules shared with
/// BruteForceMatcher.
struct FlannSettings {
  MatcherSettings matching;
  // LSH (binary descriptors): hash tables (>= 1), bits per hash key (1..24; each table keeps
  // a bitset of 2^key bits), multi-probe level (0..4; 0: plain LSH, 1: also the buckets one
  // bit away). The defaults (6, 12, 1) were measured on ORB-1000 of 7-Scenes: 97-98% of the
  // matches agree with brute force, at about brute force's speed (see bench_features).
  int lsh_tables = 6;
  int lsh_key_size = 12;
  int lsh_multi_probe = 1;
  // KD-tree (float descriptors): randomized trees (>= 1) and leaves checked per query (>= 1).
  // The defaults (1, 32) agree with brute force on 96-97% of SIFT-1000 matches, about 3x
  // faster than brute force.
  int kd_trees = 1;
  int kd_checks = 32;
  /// Seed of the random choices of both indexes (LSH hash bits, KD-tree splits).
  unsigned seed = 0x1f5u;
  /// true: the index of the origin's descriptors is built once and kept while the same origin
  /// comes back, each candidate row is looked up in it, and the ratio test runs candidate ->
  /// origin (each candidate row matched at most once). false: an index is built on each
  /// candidate and the origin rows looked up (BruteForceMatcher's direction).
  bool cache_origin_index = true;
};

/// Approximate matching of an origin against candidates through FLANN indexes: LSH on
/// binary descriptors (Hamming), a randomized KD-tree on float descriptors (L2).
///
/// Direction of the ratio test. The pipeline matches one origin against many candidates in a
/// row, so by default (`cache_origin_index`) the index is built on the origin's descriptors
/// once and kept; each candidate row is looked up in it, and the ratio test compares the two
/// nearest origin rows of each candidate row (candidate -> origin): every candidate row is
/// matched at most once, an origin row may be matched by several candidate rows. Without
/// `cache_origin_index` an index is built on each candidate and the ratio test runs origin ->
/// candidate, exactly BruteForceMatcher's rule. With `mutual` both indexes are searched and the
/// semantics are BruteForceMatcher's whatever `cache_origin_index` says: the origin -> candidate
/// ratio test plus the candidate row's nearest origin row being the origin row. The cache is
/// keyed by frame index and checked against the descriptors themselves, so a different set
/// under the same index is never matched against a stale index.
///
/// Where the approximate search finds only one neighbour the ratio test passes (use
/// `max_distance` to bound such matches). Matches are ordered by origin row (`query`), then
/// by `train`; `query` always indexes the origin, `train` the candidate.
///
/// Deterministic: the same descriptors and settings give the same matches (the random choices
/// of both indexes are drawn from `seed`). match() may be called from several threads.
class FlannMatcher {
 public:
  /// Throws InvalidArgument for settings outside their domain.
  explicit FlannMatcher(FlannSettings settings = {});
  ~FlannMatcher();
  FlannMatcher(FlannMatcher&&) noexcept;
  FlannMatcher& operator=(FlannMatcher&&) noexcept;
  /// Copies the settings; the copy starts with an empty index cache.
  FlannMatcher(const FlannMatcher& other);
  FlannMatcher& operator=(const FlannMatcher& other);

  /// Matches of origin rows to candidate rows. Throws InvalidArgument when one set is binary
  /// and the other float, or the widths differ.
  std::vector<Match> match(const FrameFeatures& origin, const FrameFeatures& candidate) const;

  const FlannSettings& settings() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ifs
