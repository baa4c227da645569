// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The pipeline on an exactly known synthetic world: a camera rolling like a dog's harness
// along a corridor of landmark points, with "blurred" frames that keep few features.
#include <cmath>
#include <array>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <random>

#include <gtest/gtest.h>

#include <ifs/core/ordered_pool.hpp>
#include <ifs/eval/alignment.hpp>
#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/registration/ransac.hpp>
#include <ifs/pipeline/feature_store.hpp>
#include <ifs/pipeline/pipeline.hpp>
#include <ifs/pipeline/selectors.hpp>

namespace ifs {
namespace {

struct SyntheticWorld {
  std::vector<Eigen::Vector3d> landmarks;
  std::vector<std::array<std::uint8_t, 32>> codes;  // a unique descriptor per landmark
  Trajectory truth;
  std::vector<bool> blurred;
  std::map<std::size_t, int> half;  // frame -> sees only the landmarks of this parity (0 even, 1 odd)

  SyntheticWorld(int frames, int blur_period) {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> along(-1.0, 12.0), side(-1.5, 1.5), up(-1.0, 1.5);
    for (int i = 0; i < 6000; ++i) {
      // Two walls and a ceiling of a corridor along +x.
      const int wall = i % 3;
      const double x = along(rng);
      landmarks.push_back(wall == 0 ? Eigen::Vector3d(x, -1.5, up(rng))
                                    : wall == 1 ? Eigen::Vector3d(x, 1.5, up(rng)) : Eigen::Vector3d(x, side(rng), 1.5));
      std::array<std::uint8_t, 32> c{};
      for (auto& b : c) b = std::uint8_t(rng());
      codes.push_back(c);
    }
    for (int k = 0; k < frames; ++k) {
      const double t = k / 30.0;
      const double roll = 0.25 * std::sin(2 * M_PI * 1.0 * t);
      // Camera looks along +x (z forward), rolling about its optical axis.
      Eigen::Matrix3d look;
      look << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // columns: camera x, y, z in world
      const Eigen::Matrix3d R = look * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      Pose T = Pose::Identity();
      T.linear() = R;
      T.translation() = Eigen::Vector3d(0.03 * k, 0.05 * std::sin(0.5 * t), 0.02 * std::sin(4 * M_PI * t));
      truth.push_back(t, T);
      blurred.push_back(blur_period > 0 && k % blur_period != 0 && k % blur_period != 1);
    }
  }
};

// An Extractor that "detects" the landmarks in front of the camera; blurred frames keep 1 in 20.
struct SyntheticExtractor {
  const SyntheticWorld* world = nullptr;
  FrameFeatures extract(const Frame& f) const {
    FrameFeatures out;
    out.frame_index = f.index;
    out.timestamp_s = f.timestamp_s;
    out.descriptors.kind = Descriptors::Kind::kBinary;
    out.descriptors.cols = 32;
    const Pose T_cw = world->truth[f.index].T_world_camera.inverse();
    int kept = 0;
    for (std::size_t i = 0; i < world->landmarks.size(); ++i) {
      const Eigen::Vector3d p = T_cw * world->landmarks[i];
      if (p.z() < 0.3 || p.z() > 4.0 || std::abs(p.x()) > 0.6 * p.z() || std::abs(p.y()) > 0.45 * p.z()) continue;
      if (const auto h = world->half.find(f.index); h != world->half.end() && int(i % 2) != h->second) continue;
      if (world->blurred[f.index] && (kept++ % 20) != 0) continue;
      out.points.push_back(p);
      out.keypoints.emplace_back(float(p.x() / p.z()), float(p.y() / p.z()));
      out.descriptors.bytes.insert(out.descriptors.bytes.end(), world->codes[i].begin(), world->codes[i].end());
    }
    out.descriptors.rows = int(out.points.size());
    out.sharpness = world->blurred[f.index] ? 1.0 : 10.0;
    return out;
  }
};

Frame bare_frame(std::size_t index, double t) {
  Frame f;
  f.index = index;
  f.timestamp_s = t;
  return f;
}

template <class Selector>
using SynthPipeline = Pipeline<PushOnly, WindowFeatureStore<SyntheticExtractor>, BruteForceMatcher, Selector>;

template <class Selector>
StepOutput run_synthetic(const SyntheticWorld& w, Selector sel, std::size_t window = 30, std::size_t* max_kept = nullptr,
                         std::size_t* max_delay = nullptr, bool backtrack = true,
                         std::function<void(std::size_t, const std::function<void(std::size_t)>&)> parallel = {}) {
  SynthPipeline<Selector> p;
  p.parallel = std::move(parallel);
  p.store.extractor.world = &w;
  p.selector = sel;
  p.settings.window_size = window;
  p.settings.backtrack = backtrack;
  StepOutput all;
  for (std::size_t k = 0; k < w.truth.size(); ++k) {
    StepOutput o = p.push(bare_frame(k, w.truth[k].timestamp_s));
    if (max_kept) *max_kept = std::max(*max_kept, p.store.size());
    for (const auto& kf : o.keyframes)
      if (max_delay) *max_delay = std::max(*max_delay, k - kf.frame.index);
    all.append(std::move(o));
  }
  all.append(p.finish());
  return all;
}

Trajectory keyframe_trajectory(const StepOutput& o) {
  Trajectory t;
  for (const auto& k : o.keyframes) t.push_back(k.frame.timestamp_s, k.T_world_camera);
  return t;
}

// Ground truth relative to the first frame (the pipeline starts at identity).
Trajectory truth_from_first(const SyntheticWorld& w) {
  Trajectory t;
  const Pose first_inv = w.truth[0].T_world_camera.inverse();
  for (const auto& p : w.truth) t.push_back(p.timestamp_s, first_inv * p.T_world_camera);
  return t;
}

TEST(Pipeline, IfsRecoversTheExactTrajectoryAndSkipsBlurredFrames) {
  const SyntheticWorld w(300, 8);  // frames 8k and 8k+1 sharp, the other six blurred
  std::size_t max_kept = 0, max_delay = 0;
  const StepOutput o = run_synthetic(w, IfsSelector{}, 30, &max_kept, &max_delay);
  EXPECT_TRUE(o.breaks.empty());
  ASSERT_GT(o.keyframes.size(), 10u);
  for (const auto& k : o.keyframes) EXPECT_FALSE(w.blurred[k.frame.index]) << "blurred frame " << k.frame.index << " chosen";
  const Trajectory gt = truth_from_first(w);
  for (const auto& k : o.keyframes) {
    const Pose& T = gt[k.frame.index].T_world_camera;
    EXPECT_LT((k.T_world_camera.translation() - T.translation()).norm(), 1e-6) << k.frame.index;
  }
  // Memory bounded by the window: at most the origin and N frames keep features.
  EXPECT_LE(max_kept, 31u);
  // Streaming: a keyframe comes out at most N frames after it was pushed.
  EXPECT_LE(max_delay, 30u);
  // Every frame leaves exactly one record.
  EXPECT_EQ(o.frames.size(), 300u);
  std::set<std::size_t> seen;
  for (const auto& f : o.frames) EXPECT_TRUE(seen.insert(f.frame_index).second);
}

TEST(Pipeline, ConsecutiveBreaksOnBlurredFramesWhereIfsDoesNot) {
  const SyntheticWorld w(300, 8);
  const StepOutput ifs = run_synthetic(w, IfsSelector{});
  // The paper's baseline: every frame registered to the previous one, nothing else.
  const StepOutput cons = run_synthetic(w, ConsecutiveSelector{}, 30, nullptr, nullptr, /*backtrack=*/false);
  EXPECT_TRUE(ifs.breaks.empty());
  EXPECT_GT(cons.breaks.size(), 5u);
  // Backtracking (the default) bridges some of its dead ends, not all.
  const StepOutput cons_bt = run_synthetic(w, ConsecutiveSelector{});
  EXPECT_LT(cons_bt.breaks.size(), cons.breaks.size());
  EXPECT_GT(cons_bt.breaks.size(), 0u);
  // The windows IFS decided on record the paper's histogram and threshold.
  ASSERT_FALSE(ifs.windows.empty());
  const WindowRecord& first = ifs.windows.front();
  EXPECT_EQ(first.frame_indices.size(), 30u);
  EXPECT_GT(first.selection.threshold, 4.0);
  ASSERT_TRUE(first.chosen_frame_index);
  EXPECT_EQ(first.selection.rule, Selection::Rule::kFurthestMaximum);
}

// Keyframe 10 sees only the even landmarks, frames 11-15 only the odd ones: 10 registers to
// keyframe 5, but stride's next frame (15) shares nothing with 10 - a dead end. Backtracking
// registers 15 to keyframe 5 instead; the trajectory stays exact and in one segment.
TEST(Pipeline, BacktrackingBridgesADeadEndFromTheKeyframeBeforeIt) {
  SyntheticWorld w(60, 0);
  w.half[10] = 0;
  for (std::size_t k = 11; k <= 15; ++k) w.half[k] = 1;
  const StepOutput o = run_synthetic(w, StrideSelector{5});
  EXPECT_TRUE(o.breaks.empty());
  std::vector<std::size_t> kf;
  std::map<std::size_t, std::optional<std::size_t>> ref;
  for (const auto& k : o.keyframes) kf.push_back(k.frame.index), ref[k.frame.index] = k.reference_frame_index;
  ASSERT_GE(kf.size(), 5u);
  EXPECT_EQ((std::vector<std::size_t>(kf.begin(), kf.begin() + 5)), (std::vector<std::size_t>{0, 5, 10, 15, 20}));
  EXPECT_FALSE(ref[0]);
  EXPECT_EQ(ref[10], std::optional<std::size_t>(5));
  EXPECT_EQ(ref[15], std::optional<std::size_t>(5));  // the backtrack
  EXPECT_EQ(ref[20], std::optional<std::size_t>(15));
  std::size_t backtracked = 0;
  for (const auto& r : o.windows)
    if (r.backtrack) {
      ++backtracked;
      EXPECT_EQ(r.origin_frame_index, 5u);
      EXPECT_EQ(r.chosen_frame_index, std::optional<std::size_t>(15));
    }
  EXPECT_EQ(backtracked, 1u);
  const Trajectory truth = truth_from_first(w);
  for (const auto& k : o.keyframes)  // no alignment: the poses themselves are exact
    EXPECT_LT((truth[k.frame.index].T_world_camera.translation() - k.T_world_camera.translation()).norm(), 1e-6)
        << "keyframe " << k.frame.index;

  // Without it: a break after the dead end.
  const StepOutput plain = run_synthetic(w, StrideSelector{5}, 30, nullptr, nullptr, /*backtrack=*/false);
  ASSERT_EQ(plain.breaks.size(), 1u);
  EXPECT_EQ(plain.breaks[0].after_frame_index, 10u);
  for (const auto& r : plain.windows) EXPECT_FALSE(r.backtrack);

  // A hand-picked list names its keyframes: no detour, the dead end is a break.
  ManualSelector m;
  for (std::size_t k = 5; k < 60; k += 5) m.keyframes.insert(k);
  const StepOutput manual = run_synthetic(w, m);
  for (const auto& r : manual.windows) EXPECT_FALSE(r.backtrack);
  ASSERT_FALSE(manual.breaks.empty());
  EXPECT_EQ(manual.breaks[0].after_frame_index, 10u);
  for (const auto& k : manual.keyframes)  // a segment starts where it can; every step lands on the list
    EXPECT_TRUE(k.segment_start || m.keyframes.count(k.frame.index)) << k.frame.index;
}

TEST(Pipeline, WithoutBlurEverySelectorTracksExactly) {
  const SyntheticWorld w(120, 0);
  const Trajectory gt = truth_from_first(w);
  auto check = [&](const StepOutput& o, const char* name) {
    EXPECT_TRUE(o.breaks.empty()) << name;
    const AteResult ate = absolute_trajectory_error(gt, keyframe_trajectory(o));
    ASSERT_TRUE(ate.valid) << name;
    EXPECT_LT(ate.translation.rmse, 1e-6) << name;
  };
  check(run_synthetic(w, IfsSelector{}), "ifs");
  check(run_synthetic(w, ConsecutiveSelector{}), "consecutive");
  check(run_synthetic(w, StrideSelector{4}), "stride");
  check(run_synthetic(w, SharpnessSelector{}), "sharpness");
  ManualSelector m;
  for (std::size_t i = 0; i < 120; i += 10) m.keyframes.insert(i);
  const StepOutput mo = run_synthetic(w, m);
  check(mo, "manual");
  std::vector<std::size_t> kf;
  for (const auto& k : mo.keyframes) kf.push_back(k.frame.index);
  EXPECT_EQ(kf, (std::vector<std::size_t>{0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110}));
}

TEST(Pipeline, AWindowLargerThanTheSequenceStillDecides) {
  const SyntheticWorld w(12, 0);
  const StepOutput o = run_synthetic(w, IfsSelector{}, 100);
  ASSERT_GE(o.keyframes.size(), 2u);
  EXPECT_EQ(o.keyframes.back().frame.index, 11u);  // the furthest frame registers in a clean world
  EXPECT_EQ(o.frames.size(), 12u);
}

TEST(Pipeline, FramesWithoutFeaturesNeverStartOrClaimATrajectory) {
  SyntheticWorld w(20, 0);
  w.landmarks.clear();  // nothing to see
  w.codes.clear();
  const StepOutput o = run_synthetic(w, IfsSelector{});
  EXPECT_TRUE(o.keyframes.empty());
  EXPECT_EQ(o.frames.size(), 20u);
  for (const auto& f : o.frames) {
    EXPECT_FALSE(f.selected);
    EXPECT_EQ(f.segment, -1);
  }
}

// Descriptor matching that finds nothing from frame `blind_from` on (a featureless stretch).
struct BlindAfterMatcher {
  std::size_t blind_from = 0;
  BruteForceMatcher inner;
  std::vector<Match> match(const FrameFeatures& origin, const FrameFeatures& candidate) const {
    if (origin.frame_index >= blind_from || candidate.frame_index >= blind_from) return {};
    return inner.match(origin, candidate);
  }
};

// RANSAC on features, and a "dense" registration that observes nothing along one direction:
// it returns the prediction it was given, as ICP in a plain corridor keeps it along the axis.
struct DeadReckoningDense {
  RansacSvdEstimator visual;
  RigidResult estimate(const Correspondences& c) const { return visual.estimate(c); }
  bool dense_available() const { return true; }
  RigidResult estimate_dense(const FrameFeatures&, const FrameFeatures&, const Pose& initial) const {
    RigidResult r;
    r.T_origin_candidate = initial;
    r.valid = true;
    r.inliers = r.correspondences = 100;
    r.degenerate_dof = 1;
    r.method = "icp+prediction";
    return r;
  }
};

StepOutput run_blind(const SyntheticWorld& w, std::size_t blind_from) {
  Pipeline<PushOnly, WindowFeatureStore<SyntheticExtractor>, BlindAfterMatcher, IfsSelector, DeadReckoningDense> p;
  p.store.extractor.world = &w;
  p.matcher.blind_from = blind_from;
  p.settings.guided.enabled = false;  // guided matching searches descriptors itself, past the blind matcher
  StepOutput all;
  for (std::size_t k = 0; k < w.truth.size(); ++k) all.append(p.push(bare_frame(k, w.truth[k].timestamp_s)));
  all.append(p.finish());
  return all;
}

TEST(Pipeline, DenseFallbackKeepsTheKnownMotionAlongUnobservedDirections) {
  // Features up to frame 45, then none: the dense fallback carries the segment on, its
  // unobserved direction at the constant velocity of the last feature step.
  const SyntheticWorld w(120, 0);
  const StepOutput o = run_blind(w, 45);
  ASSERT_GE(o.keyframes.size(), 3u);
  EXPECT_TRUE(o.breaks.empty());
  bool dense = false;
  for (const auto& k : o.keyframes) {
    EXPECT_EQ(k.segment, 0);
    if (k.frame.index > 45) {
      dense = true;
      EXPECT_STREQ(k.registration.method, "icp+prediction");
      // the camera moves 3 cm a frame along the corridor: dead reckoning keeps moving
      EXPECT_GT(k.T_world_camera.translation().norm(), 0.03 * 40);
    }
  }
  EXPECT_TRUE(dense);
}

TEST(Pipeline, DenseFallbackWithoutAKnownMotionClaimsNothing) {
  // No feature registration ever: no velocity to keep along the unobserved direction, so the
  // degenerate dense results are refused and no segment starts (zero motion along a corridor's
  // axis would be a guess reported as a trajectory).
  const SyntheticWorld w(60, 0);
  const StepOutput o = run_blind(w, 0);
  EXPECT_TRUE(o.keyframes.empty());
  for (const auto& f : o.frames) EXPECT_FALSE(f.selected);
}

// RANSAC, except that frame 12 registered to frame 11 comes out turned by half a turn about
// the optical axis (the flip that symmetric structure gives), with all its inliers.
struct FlipsOneStep {
  RansacSvdEstimator inner;
  RigidResult estimate(const Correspondences& c, const FrameFeatures& origin, const FrameFeatures& candidate) const {
    RigidResult r = inner.estimate(c);
    if (origin.frame_index == 11 && candidate.frame_index == 12)
      r.T_origin_candidate.linear() = r.T_origin_candidate.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ());
    return r;
  }
};

// Every frame of `w` through `selector` (default: consecutive) with `Estimator`, under `settings`.
template <class Estimator, class Selector = ConsecutiveSelector>
StepOutput run_with_estimator(const SyntheticWorld& w, const PipelineSettings& settings, Selector selector = {}) {
  Pipeline<PushOnly, WindowFeatureStore<SyntheticExtractor>, BruteForceMatcher, Selector, Estimator> p;
  p.store.extractor.world = &w;
  p.selector = std::move(selector);
  p.settings = settings;
  StepOutput all;
  for (std::size_t k = 0; k < w.truth.size(); ++k) all.append(p.push(bare_frame(k, w.truth[k].timestamp_s)));
  all.append(p.finish());
  return all;
}

// Every keyframe of `o` on `truth` (position and rotation), and keyframe `frame` among them,
// registered to `reference` (the detour that replaced a refused registration).
void expect_exact_with_detour(const StepOutput& o, const Trajectory& truth, std::size_t frame, std::size_t reference) {
  bool seen = false;
  for (const auto& k : o.keyframes) {
    EXPECT_LT((truth[k.frame.index].T_world_camera.translation() - k.T_world_camera.translation()).norm(), 1e-6)
        << "keyframe " << k.frame.index;
    EXPECT_LT(pose_difference(truth[k.frame.index].T_world_camera, k.T_world_camera).rotation_deg, 1e-4)
        << "keyframe " << k.frame.index;
    if (k.frame.index == frame) {
      seen = true;
      EXPECT_EQ(k.reference_frame_index, std::optional<std::size_t>(reference));
    }
  }
  EXPECT_TRUE(seen) << "no keyframe " << frame;
}

StepOutput run_flipping(const SyntheticWorld& w, double max_rotation_rate_dps) {
  PipelineSettings s;
  s.max_rotation_rate_dps = max_rotation_rate_dps;
  return run_with_estimator<FlipsOneStep>(w, s);
}

TEST(Pipeline, AHalfTurnBetweenNeighbouringFramesIsNotARegistration) {
  const SyntheticWorld w(30, 0);
  const Trajectory truth = truth_from_first(w);
  // At the default bound (400 deg/s: 13.3 deg between frames 1/30 s apart) the flipped 11 -> 12
  // is invalid; the backtrack registers 12 to 10 instead and the trajectory stays exact.
  const StepOutput o = run_flipping(w, PipelineSettings{}.max_rotation_rate_dps);
  EXPECT_TRUE(o.breaks.empty());
  expect_exact_with_detour(o, truth, 12, 10);
  // Without the bound the flip is taken: keyframe 12 is half a turn off.
  const StepOutput flipped = run_flipping(w, 0.0);
  bool off = false;
  for (const auto& k : flipped.keyframes)
    if (k.frame.index == 12) off = pose_difference(truth[12].T_world_camera, k.T_world_camera).rotation_deg > 179.0;
  EXPECT_TRUE(off);
}

// RANSAC, except that frame To registered to frame From comes out 1.5 m off along x with all
// its inliers (repetitive texture matched one period off: a consistent but wrong motion).
template <std::size_t From, std::size_t To>
struct OnePeriodOff {
  RansacSvdEstimator inner;
  RigidResult estimate(const Correspondences& c, const FrameFeatures& origin, const FrameFeatures& candidate) const {
    RigidResult r = inner.estimate(c);
    if (origin.frame_index == From && candidate.frame_index == To) r.T_origin_candidate.translation().x() += 1.5;
    return r;
  }
};

// Every frame of `w` with frame To registered to frame From one period off, under the motion
// gate `motion_gate_m`.
template <std::size_t From, std::size_t To, class Selector = ConsecutiveSelector>
StepOutput run_one_period_off(const SyntheticWorld& w, double motion_gate_m, Selector selector = {}) {
  PipelineSettings s;
  s.motion_gate_m = motion_gate_m;
  return run_with_estimator<OnePeriodOff<From, To>>(w, s, std::move(selector));
}

// Whether keyframe `frame` of `o` is the one period (1.5 m) off that OnePeriodOff makes.
bool one_period_off_at(const StepOutput& o, const Trajectory& truth, std::size_t frame) {
  for (const auto& k : o.keyframes)
    if (k.frame.index == frame)
      return std::abs((truth[frame].T_world_camera.translation() - k.T_world_camera.translation()).norm() - 1.5) < 0.01;
  return false;
}

TEST(Pipeline, ARegistrationFarFromTheTracksVelocityIsNotTaken) {
  const SyntheticWorld w(40, 0);
  const Trajectory truth = truth_from_first(w);
  // At the default gate (0.5 m + half the predicted travel of a few centimetres) the wrong
  // 20 -> 21 is invalid; the backtrack registers 21 to 19 and the trajectory stays exact.
  const StepOutput o = run_one_period_off<20, 21>(w, PipelineSettings{}.motion_gate_m);
  EXPECT_TRUE(o.breaks.empty());
  expect_exact_with_detour(o, truth, 21, 19);
  // Without the gate the wrong motion is taken: keyframe 21 is 1.5 m off.
  const StepOutput off = run_one_period_off<20, 21>(w, 0.0);
  EXPECT_TRUE(one_period_off_at(off, truth, 21));
}

// Keyframe steps of 20 frames, longer than the gate's 15-frame horizon: the track keeps the
// keyframe before the last, so the velocity is known and the wrong 40 -> 60 is refused (the
// track once dropped every keyframe older than the horizon, and with it the gate).
TEST(Pipeline, TheMotionGateHoldsAfterKeyframeStepsLongerThanItsHorizon) {
  const SyntheticWorld w(100, 0);
  const Trajectory truth = truth_from_first(w);
  ASSERT_GT(PipelineSettings{}.motion_gate_horizon, 0u);
  ASSERT_LT(PipelineSettings{}.motion_gate_horizon, 20u);
  const StepOutput o = run_one_period_off<40, 60>(w, PipelineSettings{}.motion_gate_m, StrideSelector{20});
  expect_exact_with_detour(o, truth, 60, 20);  // the backtrack
  // Without the gate keyframe 60 is 1.5 m off.
  const StepOutput off = run_one_period_off<40, 60>(w, 0.0, StrideSelector{20});
  EXPECT_TRUE(one_period_off_at(off, truth, 60));
}

TEST(Pipeline, IsDeterministic) {
  const SyntheticWorld w(150, 8);
  const StepOutput a = run_synthetic(w, IfsSelector{}), b = run_synthetic(w, IfsSelector{});
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  for (std::size_t i = 0; i < a.keyframes.size(); ++i) {
    EXPECT_EQ(a.keyframes[i].frame.index, b.keyframes[i].frame.index);
    EXPECT_TRUE(a.keyframes[i].T_world_camera.isApprox(b.keyframes[i].T_world_camera, 0.0));
  }
}

// Pipeline::parallel: the window's registrations made up front on three threads give what the
// pipeline makes alone, window by window; and they were made that way (IFS asks for every
// position, the brute-force matcher matches concurrently).
TEST(Pipeline, RegistrationsMadeConcurrentlyGiveTheSameOutput) {
  const SyntheticWorld w(150, 8);
  OrderedPool<bool> pool(3);
  std::size_t calls = 0, bodies = 0;
  auto parallel = [&](std::size_t n, const std::function<void(std::size_t)>& body) {
    ++calls;
    parallel_for(pool, n, body);
    bodies += n;
  };
  const StepOutput a = run_synthetic(w, IfsSelector{});
  const StepOutput b = run_synthetic(w, IfsSelector{}, 30, nullptr, nullptr, true, parallel);
  EXPECT_GT(calls, 3u);
  EXPECT_GT(bodies, 100u);
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  for (std::size_t i = 0; i < a.keyframes.size(); ++i) {
    EXPECT_EQ(a.keyframes[i].frame.index, b.keyframes[i].frame.index);
    EXPECT_TRUE(a.keyframes[i].T_world_camera.isApprox(b.keyframes[i].T_world_camera, 0.0));
  }
  ASSERT_EQ(a.windows.size(), b.windows.size());
  for (std::size_t i = 0; i < a.windows.size(); ++i) {
    EXPECT_EQ(a.windows[i].frame_indices, b.windows[i].frame_indices);
    EXPECT_EQ(a.windows[i].inliers, b.windows[i].inliers);
  }
  // A selector that does not ask for every position is left to register lazily.
  calls = 0;
  run_synthetic(w, ConsecutiveSelector{}, 30, nullptr, nullptr, true, parallel);
  EXPECT_EQ(calls, 0u);
}

// The store's bytes are feature_bytes of what it keeps: 12 keypoints (8 bytes), 12 points (24),
// 12 ORB descriptors (32 bytes each), and nothing once released.
TEST(Pipeline, TheStoreCountsTheBytesOfTheFeaturesItKeeps) {
  struct TwelveFeatures {
    FrameFeatures extract(const Frame&) const {
      FrameFeatures f;
      f.keypoints.assign(12, Eigen::Vector2f::Zero());
      f.points.assign(12, Eigen::Vector3d::Zero());
      f.descriptors.rows = 12;
      f.descriptors.cols = 32;
      f.descriptors.bytes.assign(12 * 32, 0);
      f.keypoints.shrink_to_fit(), f.points.shrink_to_fit(), f.descriptors.bytes.shrink_to_fit();
      return f;
    }
  };
  WindowFeatureStore<TwelveFeatures> store;
  Frame a, b;
  a.index = 1;
  b.index = 2;
  const std::size_t one = 12 * (8 + 24 + 32);
  EXPECT_EQ(feature_bytes(*store.add(a)), one);
  store.add(b);
  EXPECT_EQ(store.bytes(), 2 * one);
  store.release(1);
  EXPECT_EQ(store.bytes(), one);
  store.release(2);
  EXPECT_EQ(store.bytes(), 0u);
}

}  // namespace
}  // namespace ifs
