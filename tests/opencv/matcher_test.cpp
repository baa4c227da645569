// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Matchers on real 7-Scenes descriptors: FLANN against brute force, and brute-force matches
// against the ground-truth relative pose.
#include <algorithm>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/core/error.hpp>
#include <ifs/flann/flann_matcher.hpp>
#include <ifs/opencv/feature_extractor.hpp>

#include "feature_fixtures.hpp"

namespace ifs {
namespace {

/// ORB and SIFT features (1000) of frames 0, 5 and 20, extracted once for all tests here.
class RealFeatures : public ::testing::Test {
 protected:
  struct Set {
    FrameFeatures f0, f5, f20;
  };
  static void SetUpTestSuite() {
    const Frame frames[3] = {test::seven_scenes_frame(0), test::seven_scenes_frame(5), test::seven_scenes_frame(20)};
    for (FeatureType t : {FeatureType::kOrb, FeatureType::kSift}) {
      FeatureSettings s;
      s.type = t;
      const FeatureExtractor ex(s);
      Set& set = (*sets_)[t];
      set.f0 = ex.extract(frames[0]);
      set.f5 = ex.extract(frames[1]);
      set.f20 = ex.extract(frames[2]);
    }
  }
  static void TearDownTestSuite() { sets_->clear(); }
  static const Set& orb() { return sets_->at(FeatureType::kOrb); }
  static const Set& sift() { return sets_->at(FeatureType::kSift); }

 private:
  static inline std::unique_ptr<std::map<FeatureType, Set>> sets_ = std::make_unique<std::map<FeatureType, Set>>();
};

/// Fraction of `a`'s matches (query, train) that `b` has too.
double agreement(const std::vector<Match>& a, const std::vector<Match>& b) {
  std::set<std::pair<int, int>> in_b;
  for (const Match& m : b) in_b.insert({m.query, m.train});
  std::size_t same = 0;
  for (const Match& m : a) same += in_b.count({m.query, m.train});
  return a.empty() ? 0.0 : double(same) / double(a.size());
}

/// Brute force with the ratio test in the candidate -> origin direction (as FlannMatcher's
/// cached-origin mode does), reported with `query` on the origin.
std::vector<Match> reverse_brute_force(const FrameFeatures& origin, const FrameFeatures& cand, MatcherSettings s) {
  std::vector<Match> m = BruteForceMatcher(s).match(cand, origin);
  for (Match& x : m) std::swap(x.query, x.train);
  std::sort(m.begin(), m.end(), [](const Match& a, const Match& b) {
    return a.query < b.query || (a.query == b.query && a.train < b.train);
  });
  return m;
}

/// Fraction of matches whose origin point, moved by T_cand_origin, lies within `tol_m` of the
/// candidate point.
double geometric_inlier_fraction(const std::vector<Match>& matches, const FrameFeatures& origin,
                                 const FrameFeatures& cand, const Eigen::Matrix4d& t_cand_origin, double tol_m) {
  std::size_t ok = 0;
  for (const Match& m : matches) {
    const Eigen::Vector3d p = (t_cand_origin * origin.points[std::size_t(m.query)].homogeneous()).head<3>();
    if ((p - cand.points[std::size_t(m.train)]).norm() < tol_m) ++ok;
  }
  return matches.empty() ? 0.0 : double(ok) / double(matches.size());
}

Eigen::Matrix4d t_cand_origin(int cand, int origin) {
  return test::seven_scenes_pose(cand).inverse() * test::seven_scenes_pose(origin);
}

void expect_valid_indices(const std::vector<Match>& m, const FrameFeatures& o, const FrameFeatures& c) {
  for (const Match& x : m) {
    ASSERT_GE(x.query, 0);
    ASSERT_LT(x.query, o.descriptors.rows);
    ASSERT_GE(x.train, 0);
    ASSERT_LT(x.train, c.descriptors.rows);
  }
}

TEST_F(RealFeatures, BruteForceMatchesAreGeometricallyConsistent) {
  // Measured (0 vs 5): ORB 541 matches, 98.5% within 40 mm; SIFT 404, 87%. Frames 0 vs 20:
  // ORB 95%, SIFT 84%. RGB and depth are not registered in 7-Scenes, so a few cm is normal.
  const BruteForceMatcher bf;
  const Eigen::Matrix4d t5 = t_cand_origin(5, 0), t20 = t_cand_origin(20, 0);
  const std::vector<Match> orb5 = bf.match(orb().f0, orb().f5);
  EXPECT_GT(orb5.size(), 400u);
  EXPECT_GT(geometric_inlier_fraction(orb5, orb().f0, orb().f5, t5, 0.04), 0.90);
  const std::vector<Match> orb20 = bf.match(orb().f0, orb().f20);
  EXPECT_GT(geometric_inlier_fraction(orb20, orb().f0, orb().f20, t20, 0.04), 0.85);
  const std::vector<Match> sift5 = bf.match(sift().f0, sift().f5);
  EXPECT_GT(sift5.size(), 300u);
  EXPECT_GT(geometric_inlier_fraction(sift5, sift().f0, sift().f5, t5, 0.04), 0.75);
  // The check can fail: the same matches under the wrong pose are far off.
  EXPECT_LT(geometric_inlier_fraction(orb5, orb().f0, orb().f5, t_cand_origin(60, 0), 0.04), 0.2);
}

TEST_F(RealFeatures, MutualCheckKeepsASubsetOfCleanerMatches) {
  MatcherSettings s;
  const std::vector<Match> plain = BruteForceMatcher(s).match(orb().f0, orb().f5);
  s.mutual = true;
  const std::vector<Match> mutual = BruteForceMatcher(s).match(orb().f0, orb().f5);
  EXPECT_LT(mutual.size(), plain.size());
  EXPECT_GT(mutual.size(), plain.size() * 8 / 10);
  EXPECT_EQ(agreement(mutual, plain), 1.0);
  std::set<int> trains;
  for (const Match& m : mutual) EXPECT_TRUE(trains.insert(m.train).second) << "train " << m.train << " twice";
}

struct FlannCase {
  const char* name;
  bool sift;
  bool cache_origin_index;
  bool mutual;
};

class FlannVsBruteForce : public RealFeatures, public ::testing::WithParamInterface<FlannCase> {};

TEST_P(FlannVsBruteForce, AgreesOnRealDescriptors) {
  // Measured (ORB: LSH 6 tables, 12-bit keys, multi-probe 1; SIFT: 1 KD-tree, 32 checks), as
  // the fraction of FLANN's matches that brute force (same direction) also gives:
  // ORB 0.97-0.99, SIFT 0.96-0.97, mutual 0.99; match counts within 5% of brute force.
  const FlannCase& c = GetParam();
  const Set& set = c.sift ? sift() : orb();
  FlannSettings fs;
  fs.cache_origin_index = c.cache_origin_index;
  fs.matching.mutual = c.mutual;
  const FlannMatcher flann(fs);
  const bool reverse = c.cache_origin_index && !c.mutual;
  for (const FrameFeatures* cand : {&set.f5, &set.f20}) {
    SCOPED_TRACE(cand->frame_index);
    const std::vector<Match> ref = reverse ? reverse_brute_force(set.f0, *cand, fs.matching)
                                           : BruteForceMatcher(fs.matching).match(set.f0, *cand);
    const std::vector<Match> got = flann.match(set.f0, *cand);
    expect_valid_indices(got, set.f0, *cand);
    EXPECT_GE(agreement(got, ref), c.mutual ? 0.95 : 0.9);
    EXPECT_GE(double(got.size()), 0.85 * double(ref.size()));
    EXPECT_LE(double(got.size()), 1.15 * double(ref.size()));
    EXPECT_TRUE(std::is_sorted(got.begin(), got.end(), [](const Match& a, const Match& b) {
      return a.query < b.query || (a.query == b.query && a.train < b.train);
    }));
    if (!reverse) {  // origin -> candidate: each origin row at most once
      std::set<int> queries;
      for (const Match& m : got) EXPECT_TRUE(queries.insert(m.query).second);
    } else {
      std::set<int> trains;
      for (const Match& m : got) EXPECT_TRUE(trains.insert(m.train).second);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, FlannVsBruteForce,
                         ::testing::Values(FlannCase{"orb_cached", false, true, false},
                                           FlannCase{"orb_per_candidate", false, false, false},
                                           FlannCase{"orb_mutual", false, true, true},
                                           FlannCase{"sift_cached", true, true, false},
                                           FlannCase{"sift_per_candidate", true, false, false},
                                           FlannCase{"sift_mutual", true, true, true}),
                         [](const ::testing::TestParamInfo<FlannCase>& i) { return std::string(i.param.name); });

TEST_F(RealFeatures, FlannMatchesAreGeometricallyConsistent) {
  const Eigen::Matrix4d t5 = t_cand_origin(5, 0);
  const FlannMatcher flann;
  EXPECT_GT(geometric_inlier_fraction(flann.match(orb().f0, orb().f5), orb().f0, orb().f5, t5, 0.04), 0.90);
  EXPECT_GT(geometric_inlier_fraction(flann.match(sift().f0, sift().f5), sift().f0, sift().f5, t5, 0.04), 0.75);
}

TEST_F(RealFeatures, FlannIsDeterministic) {
  for (const Set* set : {&orb(), &sift()}) {
    const FlannMatcher a, b;
    const std::vector<Match> first = a.match(set->f0, set->f5);
    for (const std::vector<Match>& again : {a.match(set->f0, set->f5), b.match(set->f0, set->f5),
                                            FlannMatcher(a).match(set->f0, set->f5)}) {
      ASSERT_EQ(again.size(), first.size());
      for (std::size_t i = 0; i < first.size(); ++i) {
        EXPECT_EQ(again[i].query, first[i].query);
        EXPECT_EQ(again[i].train, first[i].train);
        EXPECT_EQ(again[i].distance, first[i].distance);
      }
    }
  }
}

TEST_F(RealFeatures, FlannSeedChangesTheIndexNotTheQuality) {
  FlannSettings s;
  s.seed = 12345;
  const FlannMatcher other_seed(s);
  const std::vector<Match> a = FlannMatcher().match(orb().f0, orb().f5);
  const std::vector<Match> b = other_seed.match(orb().f0, orb().f5);
  const std::vector<Match> ref = reverse_brute_force(orb().f0, orb().f5, s.matching);
  EXPECT_GE(agreement(b, ref), 0.9);
  EXPECT_GE(agreement(a, b), 0.9);
}

TEST_F(RealFeatures, FlannCacheIsNotFooledByAnotherOriginWithTheSameIndex) {
  // The cached origin index is keyed by frame index and checked against the descriptors: a
  // different origin with the same frame index and size must not use the stale index.
  for (const Set* set : {&orb(), &sift()}) {
    const FlannMatcher flann;
    const std::vector<Match> first = flann.match(set->f0, set->f20);
    FrameFeatures impostor = set->f5;  // frame 5's descriptors cut to frame 0's count
    ASSERT_GE(impostor.descriptors.rows, set->f0.descriptors.rows);
    impostor.frame_index = set->f0.frame_index;
    impostor.descriptors.rows = set->f0.descriptors.rows;
    const std::size_t n = std::size_t(impostor.descriptors.rows) * std::size_t(impostor.descriptors.cols);
    if (impostor.descriptors.kind == Descriptors::Kind::kBinary)
      impostor.descriptors.bytes.resize(n);
    else
      impostor.descriptors.floats.resize(n);
    const std::vector<Match> via_cache = flann.match(impostor, set->f20);
    const std::vector<Match> fresh = FlannMatcher().match(impostor, set->f20);
    ASSERT_EQ(via_cache.size(), fresh.size());
    for (std::size_t i = 0; i < fresh.size(); ++i) {
      EXPECT_EQ(via_cache[i].query, fresh[i].query);
      EXPECT_EQ(via_cache[i].train, fresh[i].train);
    }
    EXPECT_LT(agreement(via_cache, first), 0.5);  // they are other matches indeed
    // And the original origin matches as before.
    const std::vector<Match> again = flann.match(set->f0, set->f20);
    ASSERT_EQ(again.size(), first.size());
    for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(again[i].query, first[i].query);
  }
}

TEST_F(RealFeatures, FlannEdgeCasesAndErrors) {
  const FlannMatcher flann;
  EXPECT_TRUE(flann.match(FrameFeatures{}, orb().f5).empty());
  EXPECT_TRUE(flann.match(orb().f0, FrameFeatures{}).empty());
  EXPECT_THROW(flann.match(orb().f0, sift().f5), InvalidArgument);
  EXPECT_THROW(BruteForceMatcher().match(sift().f0, orb().f5), InvalidArgument);
  // A single candidate row (a KD-tree of one point, always found): the ratio test passes, so
  // every origin row matches it in the per-candidate direction, as with brute force.
  FrameFeatures one = sift().f5;
  one.descriptors.rows = 1;
  one.descriptors.floats.resize(128);
  FlannSettings s;
  s.cache_origin_index = false;
  EXPECT_EQ(FlannMatcher(s).match(sift().f0, one).size(), std::size_t(sift().f0.descriptors.rows));
  EXPECT_EQ(BruteForceMatcher().match(sift().f0, one).size(), std::size_t(sift().f0.descriptors.rows));
  // An LSH index of one point finds it only where the hashes agree: no crash, fewer matches.
  FrameFeatures one_orb = orb().f5;
  one_orb.descriptors.rows = 1;
  one_orb.descriptors.bytes.resize(32);
  const std::vector<Match> m = FlannMatcher(s).match(orb().f0, one_orb);
  EXPECT_LE(m.size(), std::size_t(orb().f0.descriptors.rows));
  expect_valid_indices(m, orb().f0, one_orb);
  FlannSettings bad;
  bad.lsh_key_size = 40;
  EXPECT_THROW(FlannMatcher{bad}, InvalidArgument);
  bad = FlannSettings{};
  bad.kd_checks = 0;
  EXPECT_THROW(FlannMatcher{bad}, InvalidArgument);
  bad = FlannSettings{};
  bad.matching.ratio = -1.0f;
  EXPECT_THROW(FlannMatcher{bad}, InvalidArgument);
}

}  // namespace
}  // namespace ifs
