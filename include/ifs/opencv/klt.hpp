// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Shi-Tomasi corners tracked with pyramidal Lucas-Kanade (KLT) as a correspondence policy:
// corners in the origin frame's gray image, tracked into the candidate, checked forward-
// backward, and lifted to 3D on both ends with the frames' depth. Two ways to get there:
//   KltTracker  origin -> candidate in one step (direct). Right for neighbouring frames only:
//               KLT assumes small motion, and the IFS window reaches 30 frames ahead.
//   KltChain    frame by frame through every frame between them (origin -> f+1 -> ... ->
//               candidate), each step forward-backward checked, a track dropped once lost;
//               incremental per origin, so the IFS's N registrations cost N steps.
// Needs ifs::opencv; this header itself includes no OpenCV header.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include <ifs/core/frame.hpp>
#include <ifs/registration/dense.hpp>
#include <ifs/registration/rigid.hpp>

namespace ifs {

struct KltSettings {
  // Shi-Tomasi (cv::goodFeaturesToTrack on the origin's gray image).
  int max_corners = 500;           ///< > 0
  double quality_level = 0.01;     ///< in (0, 1): fraction of the strongest corner's response
  double min_distance_px = 8.0;    ///< >= 0: between two corners
  int block_size = 3;              ///< >= 1: window of the structure tensor
  bool refine_subpixel = true;     ///< cv::cornerSubPix on the corners (5x5 half window 2)
  // Pyramidal Lucas-Kanade (cv::calcOpticalFlowPyrLK).
  int window_px = 21;              ///< odd, >= 5: search window side at each level
  int max_level = 3;               ///< >= 0: pyramid levels above the full image
  int max_iterations = 30;         ///< > 0: per level
  double epsilon = 0.01;           ///< > 0: stop when the update is below this [px]
  /// Forward-backward check: each track is followed back into the origin; tracks whose round
  /// trip lands more than this from the corner are rejected. <= 0 turns the check off.
  double fb_max_px = 1.0;
  // Depth, as in FeatureSettings: valid range and depth-edge rejection (3x3 neighbourhood with
  // a hole, or spanning more than max_depth_step * z, rejects; else its median is used).
  float min_depth_m = 0.1f;
  float max_depth_m = 8.0f;
  float max_depth_step = 0.05f;    ///< 0: nearest depth pixel, no edge check
};

/// One corner and where KLT put it in the candidate (color-image pixels of each frame).
/// Through a chain (KltChain), a track lost at an earlier step is not followed further: it has
/// tracked = fb_ok = false and candidate_px where it was last seen.
struct KltTrack {
  Eigen::Vector2f origin_px = Eigen::Vector2f::Zero();
  Eigen::Vector2f candidate_px = Eigen::Vector2f::Zero();
  /// Round-trip miss (0 when the check is off or the track was lost); through a chain, the
  /// largest of its steps' misses.
  float fb_error_px = 0.0f;
  bool tracked = false;      ///< KLT followed it into the candidate (inside the image), every step
  bool fb_ok = false;        ///< tracked and passed the forward-backward check, every step
  bool lifted = false;       ///< fb_ok and both ends have valid depth: it is a correspondence
};

struct KltResult {
  std::vector<KltTrack> tracks;     ///< one per corner, in detection order (strongest first)
  Correspondences correspondences;  ///< the lifted tracks, in track order
  std::vector<int> track_of;        ///< correspondence i comes from tracks[track_of[i]]
  std::size_t steps = 1;            ///< KLT steps from the origin to the candidate (1: direct)
  std::size_t corners() const noexcept { return tracks.size(); }
  std::size_t tracked() const noexcept;
  std::size_t fb_passed() const noexcept;
};

/// The KLT correspondence policy. Deterministic: the same frames give the same result.
class KltTracker {
 public:
  KltSettings settings;

  KltTracker() = default;
  explicit KltTracker(KltSettings s) : settings(s) {}

  /// 3D-3D correspondences origin -> candidate (points in each camera's frame).
  /// An image without corners (uniform, or under 32 px a side) gives an empty result.
  /// Throws InvalidArgument for bad settings, a frame without color, color images of
  /// different sizes, or zero focal lengths.
  Correspondences track(const Frame& origin, const Frame& candidate) const;

  /// The same with the 2D tracks and the per-track outcome.
  KltResult track_detailed(const Frame& origin, const Frame& candidate) const;
};

/// KLT through the frames between the origin and the candidate, incrementally.
///
/// Feed it every frame of the stream, in order (add); then track(origin, candidate) follows
/// the origin's corners frame by frame through the frames added between the two (their index
/// strictly between the origin's and the candidate's) and finally into the candidate. Each
/// step is KltTracker's step (forward, then the forward-backward check against the previous
/// frame); a track lost at a step is dropped for the rest of the chain. The path of one
/// origin is computed once and kept: tracking the origin into its window's frames in order
/// (what the IFS does) costs one KLT step per frame, not one chain per candidate, and asking
/// again for a frame already reached returns the kept step. Chains are keyed by the origin's
/// frame index; when the origin changes, a new chain starts from it (the old one is kept
/// only while its origin frame is still held, so alternating origins, as `--full-matrix`
/// does, stay incremental too).
///
/// With no frame added between the two, the chain is one step and gives exactly
/// KltTracker's result (the consecutive selector: chain length 1 = direct KLT).
///
/// Frames are identified by Frame::index and held weakly: add() keeps a weak_ptr, so a frame
/// lives as long as the caller keeps it (in a pipeline, the feature store holds each buffered
/// frame in FrameData::frame until the window has passed it); frames the caller
/// has let go are forgotten, and the chain goes through the frames it still holds. The origin
/// and the candidate are passed to track() and need not have been added.
///
/// In a Pipeline, KltChainMatcher (below) is the WindowMatcher that feeds and uses a chain.
///
/// Deterministic; not thread-safe (track() updates the chains). A moved-from chain may only be
/// assigned to or destroyed.
class KltChain {
 public:
  KltChain();
  /// Throws InvalidArgument for bad settings (check_klt_settings).
  explicit KltChain(KltSettings s);
  ~KltChain();
  KltChain(KltChain&&) noexcept;
  KltChain& operator=(KltChain&&) noexcept;
  KltChain(const KltChain&) = delete;
  KltChain& operator=(const KltChain&) = delete;

  /// Settings of detection and of every step (fixed: the kept chains were computed with them).
  const KltSettings& settings() const noexcept;

  /// The next frame of the stream (held weakly, see above). Throws InvalidArgument for a null
  /// frame or an index not above the last one added.
  void add(std::shared_ptr<const Frame> frame);

  /// 3D-3D correspondences origin -> candidate through the added frames between them. Throws
  /// as KltTracker::track does, and for a candidate whose index is not above the origin's.
  Correspondences track(const Frame& origin, const Frame& candidate);
  /// The same with the 2D tracks, the per-track outcome and the number of steps.
  KltResult track_detailed(const Frame& origin, const Frame& candidate);

  std::size_t frames_held() const;         ///< frames added and still alive
  std::size_t chains() const noexcept;     ///< origins whose chain is kept
  std::size_t steps_computed() const noexcept;  ///< KLT steps computed since construction
  void clear();                             ///< forgets every frame and chain

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Throws InvalidArgument for settings outside the ranges documented at KltSettings.
void check_klt_settings(const KltSettings& s);

/// KLT straight from the origin to the candidate as a WindowMatcher over FrameData (the store
/// keeps each frame: WithFrame, or WithDenseCloud with keep_frame). A frame without its image
/// gives no correspondences.
struct KltMatcher {
  KltTracker tracker;
  Correspondences match(const FrameData& origin, const FrameData& candidate) const {
    if (!origin.frame || !candidate.frame || origin.frame->color.empty() || candidate.frame->color.empty()) return {};
    return tracker.track(*origin.frame, *candidate.frame);
  }
};

/// KLT frame by frame through the window (KltChain) as a WindowMatcher over FrameData: it
/// observes every frame the store adds (held weakly: the chain forgets a frame once the store
/// has released it) and tracks the origin's corners through them into the candidate. Copies
/// share one chain.
class KltChainMatcher {
 public:
  KltChainMatcher() : chain_(std::make_shared<KltChain>()) {}
  explicit KltChainMatcher(KltSettings s) : chain_(std::make_shared<KltChain>(s)) {}

  void observe(const FrameData& f) {
    if (f.frame && !f.frame->color.empty()) chain_->add(f.frame);
  }
  Correspondences match(const FrameData& origin, const FrameData& candidate) {
    if (!origin.frame || !candidate.frame || origin.frame->color.empty() || candidate.frame->color.empty()) return {};
    return chain_->track(*origin.frame, *candidate.frame);
  }
  KltChain& chain() noexcept { return *chain_; }

 private:
  std::shared_ptr<KltChain> chain_;
};

}  // namespace ifs
