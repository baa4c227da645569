// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "grid_orb.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>

#include <ifs/core/error.hpp>

namespace ifs::detail {
namespace {

constexpr int kPatchSize = 31;     // ORB's patch, as cv::ORB::compute describes it
constexpr int kOrientRadius = 15;  // the intensity-centroid patch
constexpr int kMinBorder = kOrientRadius + 4;  // the patch, and FAST's 3-px circle around it
// cv::FAST scores the pixels at least 3 px inside the image it is given; one more lets the
// non-max suppression of a pixel on the cell's edge see its neighbour outside the cell.
constexpr int kFastMargin = 4;
constexpr int kMinUsable = 8;      // a level whose usable area is narrower is not searched

struct Corner {
  cv::Point2f pt;  // level coordinates
  float response;  // FAST score
};

/// FAST corners (non-max suppressed) inside `cell` of the level image `img`, appended to `out`.
/// FAST runs on the cell plus a margin, and keeps the corners that lie in the cell itself, so
/// that neighbouring cells never report the same corner.
void cell_corners(const cv::Mat& img, const cv::Rect& cell, int threshold,
                  std::vector<cv::KeyPoint>& scratch, std::vector<Corner>& out) {
  const cv::Rect roi = cv::Rect(cell.x - kFastMargin, cell.y - kFastMargin, cell.width + 2 * kFastMargin,
                                cell.height + 2 * kFastMargin) &
                       cv::Rect(0, 0, img.cols, img.rows);
  scratch.clear();
  cv::FAST(img(roi), scratch, threshold, true);
  for (const cv::KeyPoint& kp : scratch) {
    const cv::Point2f p(kp.pt.x + float(roi.x), kp.pt.y + float(roi.y));
    if (cell.contains(cv::Point(int(p.x), int(p.y)))) out.push_back({p, kp.response});
  }
}

/// A quadtree node: a rectangle of the level and the corners in it (indices, ascending).
struct Node {
  float x0, y0, x1, y1;
  std::vector<int> idx;
};

bool splittable(const Node& n) { return n.idx.size() > 1 && n.x1 - n.x0 > 1.0f && n.y1 - n.y0 > 1.0f; }

/// Splits `n` into its four quadrants; the non-empty ones are appended to `out`.
void split(const Node& n, const std::vector<Corner>& corners, std::vector<Node>& out) {
  const float mx = 0.5f * (n.x0 + n.x1), my = 0.5f * (n.y0 + n.y1);
  Node q[4] = {{n.x0, n.y0, mx, my, {}}, {mx, n.y0, n.x1, my, {}}, {n.x0, my, mx, n.y1, {}}, {mx, my, n.x1, n.y1, {}}};
  for (int i : n.idx) {
    const cv::Point2f& p = corners[std::size_t(i)].pt;
    q[(p.x >= mx ? 1 : 0) + (p.y >= my ? 2 : 0)].idx.push_back(i);
  }
  for (Node& c : q)
    if (!c.idx.empty()) out.push_back(std::move(c));
}

/// Indices (ascending) of at most `budget` corners spread over `area`: the area is split as a
/// quadtree, all splittable nodes at once round by round (so the nodes stay alike in size
/// wherever there are corners), until the next round would pass the budget; then the most
/// populated nodes are split one by one up to it. Each node keeps its strongest corner (the
/// first on ties); an overshoot of the last split is trimmed by response.
std::vector<int> distribute(const std::vector<Corner>& corners, const cv::Rect& area, int budget) {
  if (budget <= 0 || corners.empty()) return {};
  const int roots = std::max(1, int(std::lround(double(area.width) / double(area.height))));
  std::vector<Node> nodes;
  {
    std::vector<Node> r(static_cast<std::size_t>(roots));
    for (int k = 0; k < roots; ++k)
      r[std::size_t(k)] = {float(area.x) + float(area.width) * float(k) / float(roots), float(area.y),
                           float(area.x) + float(area.width) * float(k + 1) / float(roots),
                           float(area.y + area.height), {}};
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const int k = int(float(roots) * (corners[i].pt.x - float(area.x)) / float(area.width));
      r[std::size_t(std::clamp(k, 0, roots - 1))].idx.push_back(int(i));
    }
    for (Node& n : r)
      if (!n.idx.empty()) nodes.push_back(std::move(n));
  }
  while (int(nodes.size()) < budget) {
    const auto to_split = std::size_t(std::count_if(nodes.begin(), nodes.end(), splittable));
    if (to_split == 0) break;
    if (nodes.size() + 3 * to_split <= std::size_t(budget)) {
      std::vector<Node> next;
      next.reserve(nodes.size() + 3 * to_split);
      for (Node& n : nodes) {
        if (splittable(n))
          split(n, corners, next);
        else
          next.push_back(std::move(n));
      }
      nodes.swap(next);
      continue;
    }
    // The last round: the most populated nodes first, one at a time, up to the budget.
    while (int(nodes.size()) < budget) {
      const auto it = std::max_element(nodes.begin(), nodes.end(), [](const Node& a, const Node& b) {
        return (splittable(a) ? a.idx.size() : 0u) < (splittable(b) ? b.idx.size() : 0u);
      });
      if (!splittable(*it)) break;
      const Node n = std::move(*it);
      nodes.erase(it);
      split(n, corners, nodes);
    }
    break;
  }
  std::vector<int> best;
  best.reserve(nodes.size());
  for (const Node& n : nodes) {
    int b = n.idx.front();
    for (int i : n.idx)
      if (corners[std::size_t(i)].response > corners[std::size_t(b)].response) b = i;
    best.push_back(b);
  }
  if (int(best.size()) > budget) {
    std::stable_sort(best.begin(), best.end(), [&](int a, int b) {
      return corners[std::size_t(a)].response > corners[std::size_t(b)].response;
    });
    best.resize(std::size_t(budget));
  }
  std::sort(best.begin(), best.end());
  return best;
}

/// Orientation by the intensity centroid: the angle [deg, 0..360) of (m10, m01), the first
/// moments of the gray levels over the disc of radius 15 around (x, y) (x right, y down, as
/// cv::ORB::compute rotates its pattern). (x, y) must lie at least 15 px inside `img`.
class CentroidAngle {
 public:
  CentroidAngle() {
    const double r = kOrientRadius + 0.5;
    for (int v = 0; v <= kOrientRadius; ++v) half_width_[v] = int(std::floor(std::sqrt(r * r - double(v * v))));
  }
  float operator()(const cv::Mat& img, int x, int y) const {
    long long m10 = 0, m01 = 0;
    for (int v = -kOrientRadius; v <= kOrientRadius; ++v) {
      const std::uint8_t* row = img.ptr<std::uint8_t>(y + v);
      const int w = half_width_[std::abs(v)];
      long long sum = 0;
      for (int u = -w; u <= w; ++u) {
        const int g = row[x + u];
        m10 += u * g;
        sum += g;
      }
      m01 += v * sum;
    }
    double deg = std::atan2(double(m01), double(m10)) * (180.0 / 3.14159265358979323846);
    if (deg < 0.0) deg += 360.0;
    return deg >= 360.0 ? 0.0f : float(deg);
  }

 private:
  int half_width_[kOrientRadius + 1] = {};
};

}  // namespace

std::vector<int> grid_orb_level_budgets(const GridOrbParams& p) {
  const int levels = std::max(1, p.levels);
  std::vector<int> b(std::size_t(levels), 0);
  const double r = 1.0 / (double(p.scale_factor) * double(p.scale_factor));
  const double first = double(p.max_features) * (1.0 - r) / (1.0 - std::pow(r, levels));
  int sum = 0;
  for (int l = 0; l + 1 < levels; ++l) {
    b[std::size_t(l)] = std::min(int(std::lround(first * std::pow(r, l))), p.max_features - sum);
    sum += b[std::size_t(l)];
  }
  b.back() = std::max(0, p.max_features - sum);
  return b;
}

int grid_orb_border(const GridOrbParams& p, int level) {
  const double scale = std::pow(double(p.scale_factor), level);
  return std::max(kMinBorder, int(std::ceil(double(kPatchSize) / scale)) + 1);
}

std::vector<cv::KeyPoint> detect_grid_orb(const cv::Mat& gray, const GridOrbParams& p) {
  if (gray.type() != CV_8UC1) throw InvalidArgument("grid ORB: an 8-bit one-channel image expected");
  if (p.max_features <= 0 || !(p.scale_factor > 1.0f) || p.levels < 1 || p.fast_threshold < 0 ||
      p.fast_min_threshold < 0 || p.cell_px < 8)
    throw InvalidArgument("grid ORB: parameters out of their domain");
  static const CentroidAngle angle_at;
  const std::vector<int> budgets = grid_orb_level_budgets(p);
  std::vector<cv::KeyPoint> out;
  std::vector<cv::KeyPoint> scratch;
  std::vector<Corner> corners;
  cv::Mat level = gray;
  for (int l = 0; l < p.levels; ++l) {
    const double scale = std::pow(double(p.scale_factor), l);
    if (l > 0) {
      const cv::Size size(cvRound(double(gray.cols) / scale), cvRound(double(gray.rows) / scale));
      cv::Mat next;  // from the level above, as cv::ORB builds its pyramid
      cv::resize(level, next, size, 0, 0, cv::INTER_LINEAR_EXACT);
      level = next;
    }
    const int border = grid_orb_border(p, l);
    const cv::Rect usable(border, border, level.cols - 2 * border, level.rows - 2 * border);
    if (usable.width < kMinUsable || usable.height < kMinUsable) break;  // the next levels are smaller
    const int cols = std::max(1, int(std::lround(double(usable.width) / p.cell_px)));
    const int rows = std::max(1, int(std::lround(double(usable.height) / p.cell_px)));
    corners.clear();
    for (int r = 0; r < rows; ++r) {
      const int y0 = usable.y + usable.height * r / rows, y1 = usable.y + usable.height * (r + 1) / rows;
      for (int c = 0; c < cols; ++c) {
        const int x0 = usable.x + usable.width * c / cols, x1 = usable.x + usable.width * (c + 1) / cols;
        const cv::Rect cell(x0, y0, x1 - x0, y1 - y0);
        const std::size_t before = corners.size();
        cell_corners(level, cell, p.fast_threshold, scratch, corners);
        if (corners.size() == before && p.fast_min_threshold < p.fast_threshold)
          cell_corners(level, cell, p.fast_min_threshold, scratch, corners);
      }
    }
    const float s = float(scale);
    for (int i : distribute(corners, usable, budgets[std::size_t(l)])) {
      const Corner& c = corners[std::size_t(i)];
      const float a = angle_at(level, int(c.pt.x), int(c.pt.y));
      out.emplace_back(cv::Point2f(c.pt.x * s, c.pt.y * s), float(kPatchSize) * s, a, c.response, l);
    }
  }
  return out;
}

GridOrb::GridOrb(const GridOrbParams& p)
    : params_(p),
      describer_(cv::ORB::create(p.max_features, p.scale_factor, p.levels, kPatchSize, 0, 2,
                                 cv::ORB::HARRIS_SCORE, kPatchSize, p.fast_threshold)) {}

void GridOrb::detectAndCompute(cv::InputArray image, cv::InputArray mask, std::vector<cv::KeyPoint>& keypoints,
                               cv::OutputArray descriptors, bool useProvidedKeypoints) {
  if (!mask.empty()) throw InvalidArgument("grid ORB: masks are not supported");
  const cv::Mat gray = image.getMat();
  if (!useProvidedKeypoints) keypoints = detect_grid_orb(gray, params_);
  if (!descriptors.needed()) return;
  if (keypoints.empty()) {
    descriptors.release();
    return;
  }
  // Describes each keypoint at its octave with its angle (coordinates are level-0): rBRIEF.
  describer_->compute(gray, keypoints, descriptors);
}

}  // namespace ifs::detail
