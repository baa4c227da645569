// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <ifs/opencv/klt.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <ifs/core/error.hpp>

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

// The 3D point (depth camera frame) seen at color pixel p, by the FeatureExtractor's rules:
// along the ray when color is not registered to depth (else the same pixel, scaled across
// sizes), nearest depth pixel, valid range, 3x3 depth-edge rejection and median.
std::optional<Eigen::Vector3d> lift(const Frame& f, const cv::Point2f& p, int color_w, int color_h,
                                    const KltSettings& s) {
  const DepthView& depth = f.depth;
  if (depth.empty()) return std::nullopt;
  const int dw = depth.width(), dh = depth.height();
  double ud, vd;
  if (!f.color_registered()) {
    const Eigen::Vector2d d = f.color_to_depth_pixel(p.x, p.y);
    ud = d.x();
    vd = d.y();
  } else if (dw == color_w && dh == color_h) {
    ud = p.x;
    vd = p.y;
  } else {
    ud = (p.x + 0.5) * double(dw) / color_w - 0.5;
    vd = (p.y + 0.5) * double(dh) / color_h - 0.5;
  }
  if (!(ud > -0.5 && vd > -0.5 && ud < dw - 0.5 && vd < dh - 0.5)) return std::nullopt;
  const int u = int(std::lround(ud)), v = int(std::lround(vd));
  if (u < 0 || v < 0 || u >= dw || v >= dh) return std::nullopt;
  float z = depth.at_m(u, v);
  if (!(z >= s.min_depth_m && z <= s.max_depth_m)) return std::nullopt;
  if (s.max_depth_step > 0.0f) {
    if (u < 1 || v < 1 || u + 1 >= dw || v + 1 >= dh) return std::nullopt;
    float nb[9];
    int n = 0;
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du) nb[n++] = depth.at_m(u + du, v + dv);
    std::sort(nb, nb + 9);
    if (!(nb[0] > 0.0f) || nb[8] - nb[0] > s.max_depth_step * z) return std::nullopt;
    z = nb[4];
    if (!(z >= s.min_depth_m && z <= s.max_depth_m)) return std::nullopt;
  }
  return f.intrinsics.back_project(ud, vd, z);
}

bool inside(const cv::Point2f& p, int w, int h) {
  return p.x >= 0.0f && p.y >= 0.0f && p.x <= float(w - 1) && p.y <= float(h - 1);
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
  for (const Frame* f : {&origin, &candidate})
    if (f->intrinsics.fx == 0.0 || f->intrinsics.fy == 0.0)
      throw InvalidArgument("KLT: a frame's intrinsics have a zero focal length");
  const cv::Mat g0 = gray_of(origin, "origin");
  const cv::Mat g1 = gray_of(candidate, "candidate");
  if (g0.size() != g1.size()) throw InvalidArgument("KLT: the origin and candidate color images differ in size");

  KltResult out;
  constexpr int kMinSide = 32;
  if (g0.cols < kMinSide || g0.rows < kMinSide) return out;

  std::vector<cv::Point2f> p0;
  cv::goodFeaturesToTrack(g0, p0, s.max_corners, s.quality_level, s.min_distance_px, cv::noArray(), s.block_size);
  if (p0.empty()) return out;
  if (s.refine_subpixel)
    cv::cornerSubPix(g0, p0, cv::Size(2, 2), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.01));

  const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, s.max_iterations, s.epsilon);
  const cv::Size win(s.window_px, s.window_px);
  std::vector<cv::Mat> pyr0, pyr1;
  cv::buildOpticalFlowPyramid(g0, pyr0, win, s.max_level);
  cv::buildOpticalFlowPyramid(g1, pyr1, win, s.max_level);
  std::vector<cv::Point2f> p1;
  std::vector<unsigned char> st1;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(pyr0, pyr1, p0, p1, st1, err, win, s.max_level, term);

  const bool fb = s.fb_max_px > 0.0;
  std::vector<cv::Point2f> back;
  std::vector<unsigned char> stb;
  if (fb) {
    back = p0;  // initial guess: the corners themselves
    cv::calcOpticalFlowPyrLK(pyr1, pyr0, p1, back, stb, err, win, s.max_level, term,
                             cv::OPTFLOW_USE_INITIAL_FLOW);
  }

  const int w = g0.cols, h = g0.rows;
  out.tracks.resize(p0.size());
  for (std::size_t i = 0; i < p0.size(); ++i) {
    KltTrack& t = out.tracks[i];
    t.origin_px = {p0[i].x, p0[i].y};
    t.candidate_px = {p1[i].x, p1[i].y};
    t.tracked = st1[i] != 0 && inside(p1[i], w, h);
    if (!t.tracked) continue;
    if (fb) {
      const float dx = back[i].x - p0[i].x, dy = back[i].y - p0[i].y;
      t.fb_error_px = std::sqrt(dx * dx + dy * dy);
      t.fb_ok = stb[i] != 0 && double(t.fb_error_px) <= s.fb_max_px;
    } else {
      t.fb_ok = true;
    }
    if (!t.fb_ok) continue;
    const auto a = lift(origin, p0[i], w, h, s);
    if (!a) continue;
    const auto b = lift(candidate, p1[i], w, h, s);
    if (!b) continue;
    t.lifted = true;
    out.correspondences.origin.push_back(*a);
    out.correspondences.candidate.push_back(*b);
    out.track_of.push_back(int(i));
  }
  return out;
}

}  // namespace ifs
