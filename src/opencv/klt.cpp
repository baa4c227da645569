// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <ifs/opencv/klt.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <ifs/core/error.hpp>

#include "depth_lookup.hpp"

namespace ifs {
namespace {

cv::Mat gray_of(const Frame& frame, const char* which) {
  const ImageView<const std::uint8_t>& c = frame.color;
  if (c.empty()) throw InvalidArgument(std::string("KLT: the ") + which + " frame has no color image");
  if (c.channels != 1 && c.channels != 3)
    throw InvalidArgument(std::string("KLT: the ") + which + " color image has " + std::to_string(c.channels) +
                          " channels; 1 or 3 expected");
  // The view is read-only; OpenCV only reads through this header.
  const cv::Mat wrapped(c.height, c.width, c.channels == 3 ? CV_8UC3 : CV_8UC1, const_cast<std::uint8_t*>(c.data),
                        std::size_t(c.row_stride));
  if (c.channels == 1) return wrapped;
  cv::Mat gray;
  cv::cvtColor(wrapped, gray, frame.color_order == ColorOrder::kBGR ? cv::COLOR_BGR2GRAY : cv::COLOR_RGB2GRAY);
  return gray;
}

bool inside(const cv::Point2f& p, int w, int h) {
  return p.x >= 0.0f && p.y >= 0.0f && p.x <= float(w - 1) && p.y <= float(h - 1);
}

void check_focal(const Frame& f) {
  if (f.intrinsics.fx == 0.0 || f.intrinsics.fy == 0.0)
    throw InvalidArgument("KLT: a frame's intrinsics have a zero focal length");
}

// Below this side no corner is detected (as for the feature extractor).
constexpr int kMinSide = 32;

using Pyramid = std::vector<cv::Mat>;

Pyramid pyramid_of(const cv::Mat& gray, const KltSettings& s) {
  Pyramid p;
  cv::buildOpticalFlowPyramid(gray, p, cv::Size(s.window_px, s.window_px), s.max_level);
  return p;
}

// Shi-Tomasi corners of the origin, strongest first, refined to sub-pixel when asked.
std::vector<cv::Point2f> detect_corners(const cv::Mat& g0, const KltSettings& s) {
  std::vector<cv::Point2f> p0;
  if (g0.cols < kMinSide || g0.rows < kMinSide) return p0;
  cv::goodFeaturesToTrack(g0, p0, s.max_corners, s.quality_level, s.min_distance_px, cv::noArray(), s.block_size);
  if (!p0.empty() && s.refine_subpixel)
    cv::cornerSubPix(g0, p0, cv::Size(2, 2), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.01));
  return p0;
}

std::vector<std::optional<Eigen::Vector3d>> lift_all(const Frame& f, const std::vector<cv::Point2f>& px, int w, int h,
                                                     const KltSettings& s) {
  const detail::DepthRules rules{s.min_depth_m, s.max_depth_m, s.max_depth_step};
  std::vector<std::optional<Eigen::Vector3d>> out(px.size());
  for (std::size_t i = 0; i < px.size(); ++i) out[i] = detail::lift_color_pixel(f, px[i].x, px[i].y, w, h, rules);
  return out;
}

// Each corner's state after a step.
enum TrackState : unsigned char {
  kFollowed,    // tracked into this frame and through the forward-backward check
  kNotTracked,  // KLT lost it at this step (status, or outside the image)
  kFbFailed,    // tracked at this step, but the round trip missed
  kDropped,     // lost at an earlier step: not followed any further
};

// Where every corner of an origin is in one frame of the chain.
struct Step {
  std::vector<cv::Point2f> px;
  std::vector<unsigned char> state;
  std::vector<float> fb;  // the largest round-trip miss of the steps so far
  std::size_t depth = 0;  // steps from the origin
};

Step start_step(const std::vector<cv::Point2f>& corners) {
  Step s;
  s.px = corners;
  s.state.assign(corners.size(), kFollowed);
  s.fb.assign(corners.size(), 0.0f);
  return s;
}

// One KLT step: the corners followed so far, from frame a (pyramid pa) into frame b, checked
// forward-backward against their positions in a.
Step klt_step(const Step& prev, const Pyramid& pa, const Pyramid& pb, int w, int h, const KltSettings& s) {
  Step next = prev;
  ++next.depth;
  std::vector<int> idx;
  std::vector<cv::Point2f> from;
  for (std::size_t i = 0; i < prev.px.size(); ++i) {
    if (prev.state[i] == kFollowed) {
      idx.push_back(int(i));
      from.push_back(prev.px[i]);
    } else {
      next.state[i] = kDropped;
    }
  }
  if (from.empty()) return next;

  const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, s.max_iterations, s.epsilon);
  const cv::Size win(s.window_px, s.window_px);
  std::vector<cv::Point2f> to;
  std::vector<unsigned char> st;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(pa, pb, from, to, st, err, win, s.max_level, term);

  const bool fb = s.fb_max_px > 0.0;
  std::vector<cv::Point2f> back;
  std::vector<unsigned char> stb;
  if (fb) {
    back = from;  // initial guess: where the corners were
    cv::calcOpticalFlowPyrLK(pb, pa, to, back, stb, err, win, s.max_level, term, cv::OPTFLOW_USE_INITIAL_FLOW);
  }
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const std::size_t i = std::size_t(idx[k]);
    next.px[i] = to[k];
    if (st[k] == 0 || !inside(to[k], w, h)) {
      next.state[i] = kNotTracked;
      continue;
    }
    if (!fb) continue;  // kFollowed
    const float dx = back[k].x - from[k].x, dy = back[k].y - from[k].y;
    const float e = std::sqrt(dx * dx + dy * dy);
    if (!(e <= prev.fb[i])) next.fb[i] = e;  // the largest miss so far (a NaN miss is kept)
    if (stb[k] == 0 || !(double(e) <= s.fb_max_px)) next.state[i] = kFbFailed;
  }
  return next;
}

// The outcome at the step's frame (the candidate): tracks, and the correspondences of the
// followed tracks with depth at both ends.
KltResult result_of(const std::vector<cv::Point2f>& corners, const std::vector<std::optional<Eigen::Vector3d>>& origin_points,
                    const Step& at, const Frame& candidate, int w, int h, const KltSettings& s) {
  KltResult out;
  out.steps = at.depth;
  const detail::DepthRules rules{s.min_depth_m, s.max_depth_m, s.max_depth_step};
  out.tracks.resize(corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    KltTrack& t = out.tracks[i];
    t.origin_px = {corners[i].x, corners[i].y};
    t.candidate_px = {at.px[i].x, at.px[i].y};
    t.tracked = at.state[i] == kFollowed || at.state[i] == kFbFailed;
    if (!t.tracked) continue;
    t.fb_error_px = at.fb[i];
    t.fb_ok = at.state[i] == kFollowed;
    if (!t.fb_ok || !origin_points[i]) continue;
    const auto b = detail::lift_color_pixel(candidate, at.px[i].x, at.px[i].y, w, h, rules);
    if (!b) continue;
    t.lifted = true;
    out.correspondences.origin.push_back(*origin_points[i]);
    out.correspondences.candidate.push_back(*b);
    out.track_of.push_back(int(i));
  }
  return out;
}

}  // namespace

std::size_t KltResult::tracked() const noexcept {
  return std::size_t(std::count_if(tracks.begin(), tracks.end(), [](const KltTrack& t) { return t.tracked; }));
}

std::size_t KltResult::fb_passed() const noexcept {
  return std::size_t(std::count_if(tracks.begin(), tracks.end(), [](const KltTrack& t) { return t.fb_ok; }));
}

void check_klt_settings(const KltSettings& s) {
  auto fail = [](const std::string& what) { throw InvalidArgument("KLT settings: " + what); };
  if (s.max_corners <= 0) fail("max_corners must be positive");
  if (!(s.quality_level > 0.0 && s.quality_level < 1.0)) fail("quality_level must be in (0, 1)");
  if (!(s.min_distance_px >= 0.0)) fail("min_distance_px must not be negative");
  if (s.block_size < 1) fail("block_size must be at least 1");
  if (s.window_px < 5 || s.window_px % 2 == 0) fail("window_px must be odd and at least 5");
  if (s.max_level < 0) fail("max_level must not be negative");
  if (s.max_iterations <= 0) fail("max_iterations must be positive");
  if (!(s.epsilon > 0.0)) fail("epsilon must be positive");
  if (!(s.min_depth_m > 0.0f && s.max_depth_m >= s.min_depth_m)) fail("need 0 < min_depth_m <= max_depth_m");
  if (!(s.max_depth_step >= 0.0f)) fail("max_depth_step must not be negative");
}


Correspondences KltTracker::track(const Frame& origin, const Frame& candidate) const {
  return track_detailed(origin, candidate).correspondences;
}

KltResult KltTracker::track_detailed(const Frame& origin, const Frame& candidate) const {
  const KltSettings& s = settings;
  check_klt_settings(s);
  check_focal(origin);
  check_focal(candidate);
  const cv::Mat g0 = gray_of(origin, "origin");
  const cv::Mat g1 = gray_of(candidate, "candidate");
  if (g0.size() != g1.size()) throw InvalidArgument("KLT: the origin and candidate color images differ in size");

  const std::vector<cv::Point2f> corners = detect_corners(g0, s);
  if (corners.empty()) return KltResult{};
  const int w = g0.cols, h = g0.rows;
  const Step at = klt_step(start_step(corners), pyramid_of(g0, s), pyramid_of(g1, s), w, h, s);
  return result_of(corners, lift_all(origin, corners, w, h, s), at, candidate, w, h, s);
}

// ---- KltChain ---------------------------------------------------------------------------------

struct KltChain::Impl {
  KltSettings settings;

  struct Held {
    std::size_t index;
    std::weak_ptr<const Frame> frame;
  };
  std::deque<Held> held;  // in the order added (increasing index)
  std::optional<std::size_t> last_added;

  struct Chain {
    int w = 0, h = 0;
    std::vector<cv::Point2f> corners;
    std::vector<std::optional<Eigen::Vector3d>> origin_points;
    std::map<std::size_t, Step> steps;  // by the frame index reached; the origin's is the start
    std::size_t pyr_index = 0;          // the frame whose pyramid is kept (the last one stepped into)
    Pyramid pyr;
  };
  std::map<std::size_t, Chain> chains;  // by origin frame index
  std::size_t steps_computed = 0;

  void forget_released() {
    held.erase(std::remove_if(held.begin(), held.end(), [](const Held& h) { return h.frame.expired(); }), held.end());
  }
  bool holds(std::size_t index) const {
    for (const Held& h : held)
      if (h.index == index) return !h.frame.expired();
    return false;
  }
};

KltChain::KltChain() : KltChain(KltSettings{}) {}
KltChain::KltChain(KltSettings s) : impl_(std::make_unique<Impl>()) {
  check_klt_settings(s);
  impl_->settings = s;
}
KltChain::~KltChain() = default;
KltChain::KltChain(KltChain&&) noexcept = default;
KltChain& KltChain::operator=(KltChain&&) noexcept = default;

const KltSettings& KltChain::settings() const noexcept { return impl_->settings; }
std::size_t KltChain::chains() const noexcept { return impl_->chains.size(); }
std::size_t KltChain::steps_computed() const noexcept { return impl_->steps_computed; }

std::size_t KltChain::frames_held() const {
  return std::size_t(std::count_if(impl_->held.begin(), impl_->held.end(),
                                   [](const Impl::Held& h) { return !h.frame.expired(); }));
}

void KltChain::clear() {
  impl_->held.clear();
  impl_->last_added.reset();
  impl_->chains.clear();
}

void KltChain::add(std::shared_ptr<const Frame> frame) {
  if (!frame) throw InvalidArgument("KLT chain: add() needs a frame");
  Impl& m = *impl_;
  if (m.last_added && frame->index <= *m.last_added)
    throw InvalidArgument("KLT chain: frame " + std::to_string(frame->index) + " added after frame " +
                          std::to_string(*m.last_added) + "; frames must come in increasing index order");
  m.forget_released();
  m.held.push_back({frame->index, frame});
  m.last_added = frame->index;
}

Correspondences KltChain::track(const Frame& origin, const Frame& candidate) {
  return track_detailed(origin, candidate).correspondences;
}

KltResult KltChain::track_detailed(const Frame& origin, const Frame& candidate) {
  Impl& m = *impl_;
  const KltSettings& s = m.settings;
  check_focal(origin);
  check_focal(candidate);
  if (candidate.index <= origin.index)
    throw InvalidArgument("KLT chain: the candidate (frame " + std::to_string(candidate.index) +
                          ") must come after the origin (frame " + std::to_string(origin.index) + ")");
  const cv::Mat g1 = gray_of(candidate, "candidate");

  // Chains live while their origin frame is held; the one asked for now is kept regardless.
  m.forget_released();
  for (auto it = m.chains.begin(); it != m.chains.end();)
    it = it->first != origin.index && !m.holds(it->first) ? m.chains.erase(it) : std::next(it);

  auto [it, fresh] = m.chains.try_emplace(origin.index);
  Impl::Chain& c = it->second;
  if (fresh) {
    const cv::Mat g0 = gray_of(origin, "origin");
    if (g0.size() != g1.size()) {
      m.chains.erase(it);
      throw InvalidArgument("KLT: the origin and candidate color images differ in size");
    }
    c.w = g0.cols;
    c.h = g0.rows;
    c.corners = detect_corners(g0, s);
    c.origin_points = lift_all(origin, c.corners, c.w, c.h, s);
    c.steps.emplace(origin.index, start_step(c.corners));
    c.pyr_index = origin.index;
    if (!c.corners.empty()) c.pyr = pyramid_of(g0, s);
  } else if (g1.cols != c.w || g1.rows != c.h) {
    throw InvalidArgument("KLT: the origin and candidate color images differ in size");
  }

  auto reached = c.steps.find(candidate.index);
  if (reached == c.steps.end()) {
    // Continue from the furthest kept step before the candidate whose frame is still at hand
    // (the origin's always is), through the held frames up to the candidate.
    std::optional<Frame> from_frame;
    auto from = c.steps.lower_bound(candidate.index);
    while (from != c.steps.begin()) {
      --from;
      if (from->first == origin.index || from->first == c.pyr_index) break;
      std::shared_ptr<const Frame> f;
      for (const Impl::Held& h : m.held)
        if (h.index == from->first) f = h.frame.lock();
      if (f) {
        from_frame = *f;
        break;
      }
    }
    std::vector<std::shared_ptr<const Frame>> path;  // frames between, then the candidate
    for (const Impl::Held& h : m.held)
      if (h.index > from->first && h.index < candidate.index)
        if (auto f = h.frame.lock()) path.push_back(std::move(f));

    if (c.corners.empty()) {  // nothing to follow: only count the steps
      Step at = from->second;
      at.depth += path.size() + 1;
      reached = c.steps.emplace(candidate.index, std::move(at)).first;
    } else {
      if (c.pyr_index != from->first) {
        c.pyr = pyramid_of(from->first == origin.index ? gray_of(origin, "origin") : gray_of(*from_frame, "intermediate"), s);
        c.pyr_index = from->first;
      }
      const Step* at = &from->second;
      auto step_into = [&](std::size_t index, const cv::Mat& gray) {
        if (gray.cols != c.w || gray.rows != c.h)
          throw InvalidArgument("KLT: frame " + std::to_string(index) + "'s color image differs in size from the origin's");
        Pyramid next = pyramid_of(gray, s);
        Step st = klt_step(*at, c.pyr, next, c.w, c.h, s);
        ++m.steps_computed;
        c.pyr = std::move(next);
        c.pyr_index = index;
        at = &c.steps.insert_or_assign(index, std::move(st)).first->second;
      };
      for (const auto& f : path) step_into(f->index, gray_of(*f, "intermediate"));
      step_into(candidate.index, g1);
      reached = c.steps.find(candidate.index);
    }
  }
  if (c.corners.empty()) {
    KltResult none;
    none.steps = reached->second.depth;
    return none;
  }
  return result_of(c.corners, c.origin_points, reached->second, candidate, c.w, c.h, s);
}

}  // namespace ifs
