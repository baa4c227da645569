// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "surf.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>

#include <ifs/core/error.hpp>

namespace ifs::detail {
namespace {

constexpr int kLayers = 4;          // filter sizes per octave; maxima are sought in the inner two
constexpr float kDxyWeight = 0.9f;  // the paper's relative weight of the Dxy box approximation
constexpr float kScalePerSize = 1.2f / 9.0f;  // the 9x9 filters approximate a Gaussian of sigma 1.2
constexpr int kOriRadius = 6;                 // orientation samples within 6s
constexpr int kOriSlots = (2 * kOriRadius + 1) * (2 * kOriRadius + 1);
constexpr float kOriSigma = 2.0f;             // their Gaussian weight [s]
constexpr float kOriWindow = float(CV_PI / 3.0);
constexpr int kDescSamples = 20;              // 20x20 samples, s apart, in 4x4 subregions of 5x5
constexpr float kDescSigma = 3.3f;            // their Gaussian weight [s]

/// Box filter size L of `layer` (0..3) in `octave`: 9,15,21,27 / 15,27,39,51 / 27,51,75,99 / ...
int filter_size(int octave, int layer) { return 3 * ((2 << octave) * (layer + 1) + 1); }

/// The summed-area table of an 8-bit image (32-bit sums are exact up to 2^31 / 255 pixels, i.e.
/// about 8.4 million: far above any camera image that ifs reads).
class Integral {
 public:
  explicit Integral(const cv::Mat& gray) : cols_(gray.cols), rows_(gray.rows) {
    if (double(gray.total()) * 255.0 >= 2147483647.0)
      throw InvalidArgument("SURF: image too large for 32-bit integral sums");
    cv::integral(gray, sum_, CV_32S);
  }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  /// Sum of the pixels in columns [x0, x1) and rows [y0, y1); the box must lie inside the image.
  int box(int x0, int y0, int x1, int y1) const {
    const int* a = sum_.ptr<int>(y0);
    const int* b = sum_.ptr<int>(y1);
    return b[x1] - b[x0] - a[x1] + a[x0];
  }
  /// Haar wavelet responses of side w (even) centred on the pixel corner (x - 1/2, y - 1/2),
  /// the wavelet spanning columns [x - w/2, x + w/2) and rows [y - w/2, y + w/2): right minus left
  /// half, bottom minus top half. False (nothing written) where the wavelet does not lie inside
  /// the image: such samples carry no information, and clipped boxes would answer with a false
  /// edge.
  bool haar(int x, int y, int w, float& dx, float& dy) const {
    const int h = w / 2;
    if (x - h < 0 || y - h < 0 || x + h > cols_ || y + h > rows_) return false;
    // The integral image at the corners a b c / d e f / g h i (rows y - h, y, y + h; columns
    // x - h, x, x + h) of the four quarter boxes, e cancelling in both: right minus left =
    // i - c - 2h + 2b + g - a, bottom minus top = i - 2f + 2d - g + c - a.
    const int* top = sum_.ptr<int>(y - h);
    const int* mid = sum_.ptr<int>(y);
    const int* bot = sum_.ptr<int>(y + h);
    const int a = top[x - h], b = top[x], c = top[x + h];
    const int d = mid[x - h], f = mid[x + h];
    const int g = bot[x - h], hh = bot[x], i = bot[x + h];
    dx = float(i - c - 2 * hh + 2 * b + g - a);
    dy = float(i - 2 * f + 2 * d - g + c - a);
    return true;
  }
  /// The Haar responses of side w centred on the real position (x, y) (pixel centres at
  /// integers), interpolated bilinearly between the four nearest wavelet positions (those inside
  /// the image): the responses move continuously with (x, y), so that a rotated or shifted
  /// image's samples, which fall between pixels, give what the original's gave.
  bool haar_bilinear(float x, float y, int w, float& dx, float& dy) const {
    const float fx = x + 0.5f, fy = y + 0.5f;  // the wavelet at integer (X, Y) is centred on X - 1/2
    const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    const float ax = fx - float(x0), ay = fy - float(y0);
    float sx = 0.0f, sy = 0.0f, sw = 0.0f;
    for (int b = 0; b < 2; ++b)
      for (int a = 0; a < 2; ++a) {
        float hx = 0.0f, hy = 0.0f;
        if (!haar(x0 + a, y0 + b, w, hx, hy)) continue;
        const float wt = (a ? ax : 1.0f - ax) * (b ? ay : 1.0f - ay);
        sx += wt * hx;
        sy += wt * hy;
        sw += wt;
      }
    if (!(sw > 0.5f)) return false;
    dx = sx / sw;
    dy = sy / sw;
    return true;
  }

 private:
  cv::Mat sum_;
  int cols_, rows_;
};

struct Hessian {
  float dxx, dyy, dxy;  // box responses divided by the filter area
  float det() const { return dxx * dyy - (kDxyWeight * dxy) * (kDxyWeight * dxy); }
};

/// The box-filter Hessian of size L (odd, a multiple of 3) centred on pixel (x, y); the filter
/// must fit: L / 2 <= x <= cols - 1 - L / 2, the same for y.
Hessian hessian_at(const Integral& ii, int x, int y, int L) {
  const int l = L / 3;         // lobe length
  const int half = L / 2;      // the filter spans [-half, half]
  const int wing = l - 1;      // Dxx/Dyy lobes are 2l - 1 wide: [-(l - 1), l - 1]
  const int mid = (l - 1) / 2;  // the middle lobe spans [-mid, mid] (l is odd)
  // Dyy: the whole band weighted +1, the middle lobe -3 more: +1, -2, +1.
  const int yy = ii.box(x - wing, y - half, x + wing + 1, y + half + 1) -
                 3 * ii.box(x - wing, y - mid, x + wing + 1, y + mid + 1);
  const int xx = ii.box(x - half, y - wing, x + half + 1, y + wing + 1) -
                 3 * ii.box(x - mid, y - wing, x + mid + 1, y + wing + 1);
  // Dxy: four l x l squares one pixel off the axes, + in the top-left and bottom-right quadrants.
  const int xy = ii.box(x - l, y - l, x, y) + ii.box(x + 1, y + 1, x + l + 1, y + l + 1) -
                 ii.box(x + 1, y - l, x + l + 1, y) - ii.box(x - l, y + 1, x, y + l + 1);
  const float inv_area = 1.0f / float(L * L);
  return {float(xx) * inv_area, float(yy) * inv_area, float(xy) * inv_area};
}

/// det(H) of one layer on its octave's sample grid (sample (i, j) at pixel (i * step, j * step));
/// 0 where the filter does not fit.
cv::Mat layer_responses(const Integral& ii, int L, int step, int nx, int ny) {
  cv::Mat det(ny, nx, CV_32F, cv::Scalar(0));
  const int half = L / 2;
  const int jx0 = (half + step - 1) / step, jx1 = (ii.cols() - 1 - half) / step;
  const int jy0 = (half + step - 1) / step, jy1 = (ii.rows() - 1 - half) / step;
  if (jx0 > jx1 || jy0 > jy1) return det;
  // Rows are independent: each worker writes its own rows, so the result does not depend on
  // the split.
  cv::parallel_for_(cv::Range(jy0, jy1 + 1), [&](const cv::Range& r) {
    for (int j = r.start; j < r.end; ++j) {
      float* row = det.ptr<float>(j);
      for (int i = jx0; i <= jx1; ++i) row[i] = hessian_at(ii, i * step, j * step, L).det();
    }
  });
  return det;
}

/// Quadratic fit of det(H) over the 3x3x3 neighbourhood of sample (i, j) of the middle map:
/// the offset of its extremum in (x, y, layer) sample units; false when the fit is degenerate
/// or its extremum lies a whole sample or more away (then the sample is not a stable maximum).
bool interpolate(const cv::Mat& below, const cv::Mat& at, const cv::Mat& above, int i, int j,
                 cv::Vec3d& offset) {
  auto v = [&](const cv::Mat& m, int di, int dj) { return double(m.at<float>(j + dj, i + di)); };
  const double c = v(at, 0, 0);
  const cv::Vec3d g(0.5 * (v(at, 1, 0) - v(at, -1, 0)), 0.5 * (v(at, 0, 1) - v(at, 0, -1)),
                    0.5 * (v(above, 0, 0) - v(below, 0, 0)));
  const double dxx = v(at, 1, 0) + v(at, -1, 0) - 2.0 * c;
  const double dyy = v(at, 0, 1) + v(at, 0, -1) - 2.0 * c;
  const double dss = v(above, 0, 0) + v(below, 0, 0) - 2.0 * c;
  const double dxy = 0.25 * (v(at, 1, 1) - v(at, -1, 1) - v(at, 1, -1) + v(at, -1, -1));
  const double dxs = 0.25 * (v(above, 1, 0) - v(above, -1, 0) - v(below, 1, 0) + v(below, -1, 0));
  const double dys = 0.25 * (v(above, 0, 1) - v(above, 0, -1) - v(below, 0, 1) + v(below, 0, -1));
  const cv::Matx33d H(dxx, dxy, dxs, dxy, dyy, dys, dxs, dys, dss);
  cv::Vec3d x;
  if (!cv::solve(H, -g, x, cv::DECOMP_LU)) return false;
  if (!(std::abs(x[0]) < 1.0 && std::abs(x[1]) < 1.0 && std::abs(x[2]) < 1.0)) return false;
  offset = x;
  return true;
}

/// Whether sample (i, j) of `at` is above every one of its 26 neighbours in the three maps. Ties
/// go to the later sample in (layer, row, column) order, so that of two equal neighbours (a blob
/// centred between two samples) exactly one is kept.
bool is_maximum(const cv::Mat* maps[3], int i, int j, float v) {
  for (int m = 0; m < 3; ++m)
    for (int dj = -1; dj <= 1; ++dj) {
      const float* row = maps[m]->ptr<float>(j + dj);
      for (int di = -1; di <= 1; ++di) {
        if (m == 1 && dj == 0 && di == 0) continue;
        const bool earlier = m < 1 || (m == 1 && (dj < 0 || (dj == 0 && di < 0)));
        const float n = row[i + di];
        if (earlier ? n > v : n >= v) return false;
      }
    }
  return true;
}

/// Every other sample of the map `finer` (the previous octave's grid), as an nx x ny map.
cv::Mat every_other(const cv::Mat& finer, int nx, int ny) {
  cv::Mat out(ny, nx, CV_32F);
  for (int j = 0; j < ny; ++j) {
    const float* src = finer.ptr<float>(2 * j);
    float* dst = out.ptr<float>(j);
    for (int i = 0; i < nx; ++i) dst[i] = src[2 * i];
  }
  return out;
}

/// Whether v is above the 3x3 samples of `m` around sample (i, j) (ties lose: `m` is a finer
/// scale, earlier in the scale order).
bool above_all(const cv::Mat& m, int i, int j, float v) {
  for (int dj = -1; dj <= 1; ++dj) {
    const float* row = m.ptr<float>(j + dj);
    for (int di = -1; di <= 1; ++di)
      if (row[i + di] >= v) return false;
  }
  return true;
}

/// The dominant orientation [rad, in image coordinates] at (x, y) of scale s: the longest sum of
/// the Gaussian-weighted Haar responses (side 4s, samples s apart within 6s) whose directions
/// fall in a pi/3 window, the window slid round the circle. The window starts at each response's
/// direction in turn (every distinct set of responses a pi/3 window can hold): unlike a fixed
/// step, the choice turns with the image.
float orientation(const Integral& ii, float x, float y, float s) {
  const int w = 2 * std::max(1, int(std::lround(2.0f * s)));
  std::array<float, kOriSlots> rx{}, ry{}, ang{};
  int n = 0;
  for (int b = -kOriRadius; b <= kOriRadius; ++b)
    for (int a = -kOriRadius; a <= kOriRadius; ++a) {
      if (a * a + b * b >= kOriRadius * kOriRadius) continue;
      float dx = 0.0f, dy = 0.0f;
      if (!ii.haar_bilinear(x + float(a) * s, y + float(b) * s, w, dx, dy)) continue;
      if (dx == 0.0f && dy == 0.0f) continue;  // no direction
      const float g = std::exp(-float(a * a + b * b) / (2.0f * kOriSigma * kOriSigma));
      rx[std::size_t(n)] = g * dx;
      ry[std::size_t(n)] = g * dy;
      ang[std::size_t(n)] = std::atan2(dy, dx);
      ++n;
    }
  // In the order of their directions, twice round the circle (the second time 2 pi on), with
  // prefix sums: the window starting at response k holds those from k up to the first at or past
  // its start + pi/3, found by a pointer that only moves on.
  std::array<int, kOriSlots> order{};
  for (int q = 0; q < n; ++q) order[std::size_t(q)] = q;
  std::stable_sort(order.begin(), order.begin() + n,
                   [&](int a, int b) { return ang[std::size_t(a)] < ang[std::size_t(b)]; });
  std::array<double, 2 * kOriSlots + 1> px{}, py{};
  auto dir = [&](int q) { return q < n ? ang[std::size_t(order[std::size_t(q)])]
                                       : ang[std::size_t(order[std::size_t(q - n)])] + float(2.0 * CV_PI); };
  for (int q = 0; q < 2 * n; ++q) {
    const int r = order[std::size_t(q % n)];
    px[std::size_t(q + 1)] = px[std::size_t(q)] + double(rx[std::size_t(r)]);
    py[std::size_t(q + 1)] = py[std::size_t(q)] + double(ry[std::size_t(r)]);
  }
  double best = -1.0, best_x = 0.0, best_y = 0.0;
  int end = 0;
  for (int k = 0; k < n; ++k) {
    end = std::max(end, k);
    while (end < k + n && dir(end) - dir(k) < kOriWindow) ++end;
    const double sx = px[std::size_t(end)] - px[std::size_t(k)], sy = py[std::size_t(end)] - py[std::size_t(k)];
    const double len = sx * sx + sy * sy;
    if (len > best) {
      best = len;
      best_x = sx;
      best_y = sy;
    }
  }
  if (!(best > 0.0)) return 0.0f;  // flat (or outside the image): no direction
  float t = float(std::atan2(best_y, best_x));
  if (t < 0.0f) t += float(2.0 * CV_PI);
  return t;
}

/// The 64-float descriptor at (x, y) of scale s in the frame turned by `angle` [rad]: a 20s
/// square of 20x20 samples, axis-aligned Haar responses (side 2s, bilinear) turned into the frame,
/// Gaussian-weighted (sigma 3.3s), per 5x5 subregion sum dx, sum dy, sum |dx|, sum |dy|; unit
/// length (all zero where no sample lies in the image).
void describe(const Integral& ii, float x, float y, float s, float angle, const float* weights, float* out) {
  const int w = 2 * std::max(1, int(std::lround(s)));
  const float c = std::cos(angle), sn = std::sin(angle);
  std::fill(out, out + 64, 0.0f);
  for (int l = 0; l < kDescSamples; ++l)
    for (int k = 0; k < kDescSamples; ++k) {
      const float u = (float(k) - 9.5f) * s, v = (float(l) - 9.5f) * s;  // in the frame
      float dx = 0.0f, dy = 0.0f;
      if (!ii.haar_bilinear(x + u * c - v * sn, y + u * sn + v * c, w, dx, dy)) continue;
      const float g = weights[l * kDescSamples + k];
      const float fx = g * (dx * c + dy * sn), fy = g * (-dx * sn + dy * c);
      float* d = out + 4 * ((l / 5) * 4 + k / 5);
      d[0] += fx;
      d[1] += fy;
      d[2] += std::abs(fx);
      d[3] += std::abs(fy);
    }
  double norm = 0.0;
  for (int q = 0; q < 64; ++q) norm += double(out[q]) * double(out[q]);
  if (norm > 0.0) {
    const float inv = float(1.0 / std::sqrt(norm));
    for (int q = 0; q < 64; ++q) out[q] *= inv;
  }
}

cv::Mat gray_input(cv::InputArray image) {
  const cv::Mat img = image.getMat();
  if (img.empty()) return img;
  if (img.depth() != CV_8U || (img.channels() != 1 && img.channels() != 3))
    throw InvalidArgument("SURF: the image must be 8-bit with 1 or 3 channels");
  if (img.channels() == 1) return img;
  cv::Mat gray;
  cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
  return gray;
}

}  // namespace

std::vector<SurfPoint> surf_detect(const cv::Mat& gray, const SurfParams& p) {
  if (gray.type() != CV_8UC1) throw InvalidArgument("surf_detect: the image must be 8-bit, one channel");
  std::vector<SurfPoint> out;
  if (gray.empty()) return out;
  const Integral ii(gray);
  const float threshold = float(p.hessian_threshold);
  std::array<cv::Mat, kLayers> prev;  // the previous octave's responses
  for (int o = 0; o < p.octaves; ++o) {
    const int step = 1 << o;  // the sampling step doubles with the octave, as the filter sizes
    // A maximum needs its neighbours' filters of the largest layer inside the image.
    const int largest_half = filter_size(o, kLayers - 1) / 2;
    if (2 * (largest_half + step) >= std::min(gray.cols, gray.rows)) break;
    const int nx = (gray.cols - 1) / step + 1, ny = (gray.rows - 1) / step + 1;
    std::array<cv::Mat, kLayers> det;
    for (int k = 0; k < kLayers; ++k) {
      // An octave's first two sizes are the previous octave's second and fourth (15 and 27 of
      // 9..27): the same filters at every other sample of it.
      if (o > 0 && k < 2)
        det[std::size_t(k)] = every_other(prev[std::size_t(2 * k + 1)], nx, ny);
      else
        det[std::size_t(k)] = layer_responses(ii, filter_size(o, k), step, nx, ny);
    }
    // The previous octave's third size lies between this octave's first two (21 between 15 and
    // 27, 39 between 27 and 51, ...): a blob of that scale is a maximum of both octaves, the
    // finer one's third layer and this one's second (which does not see the third size). It is
    // kept in the finer octave only: a maximum of this octave's second layer must also be above
    // that layer's responses (3x3 samples at this octave's spacing).
    const cv::Mat finer = o > 0 ? every_other(prev[2], nx, ny) : cv::Mat();
    for (int k = 1; k + 1 < kLayers; ++k) {
      const int half = filter_size(o, k + 1) / 2;
      const int i0 = (half + step - 1) / step + 1, i1 = (gray.cols - 1 - half) / step - 1;
      const int j0 = (half + step - 1) / step + 1, j1 = (gray.rows - 1 - half) / step - 1;
      const cv::Mat* maps[3] = {&det[std::size_t(k - 1)], &det[std::size_t(k)], &det[std::size_t(k + 1)]};
      const int L = filter_size(o, k), dL = filter_size(o, k + 1) - L;
      for (int j = j0; j <= j1; ++j) {
        const float* row = det[std::size_t(k)].ptr<float>(j);
        for (int i = i0; i <= i1; ++i) {
          const float v = row[i];
          if (!(v > threshold) || !is_maximum(maps, i, j, v)) continue;
          if (k == 1 && !finer.empty() && !above_all(finer, i, j, v)) continue;
          cv::Vec3d off;
          if (!interpolate(*maps[0], *maps[1], *maps[2], i, j, off)) continue;
          const Hessian h = hessian_at(ii, i * step, j * step, L);
          SurfPoint sp;
          sp.x = float((double(i) + off[0]) * step);
          sp.y = float((double(j) + off[1]) * step);
          sp.scale = kScalePerSize * float(double(L) + off[2] * double(dL));
          sp.response = v;
          sp.octave = o;
          sp.laplacian = h.dxx + h.dyy >= 0.0f ? 1 : -1;
          out.push_back(sp);
        }
      }
    }
    prev = std::move(det);
  }
  return out;
}

Surf::Surf(const SurfParams& p) : params_(p) {
  if (!(p.hessian_threshold >= 0.0)) throw InvalidArgument("SURF: the Hessian threshold must be >= 0");
  if (p.octaves < 1) throw InvalidArgument("SURF: octaves must be >= 1, got " + std::to_string(p.octaves));
  if (p.max_features < 0) throw InvalidArgument("SURF: max_features must be >= 0");
}

void Surf::detectAndCompute(cv::InputArray image, cv::InputArray mask, std::vector<cv::KeyPoint>& keypoints,
                            cv::OutputArray descriptors, bool useProvidedKeypoints) {
  const cv::Mat gray = gray_input(image);
  if (!useProvidedKeypoints) {
    keypoints.clear();
    if (!gray.empty()) {
      std::vector<SurfPoint> pts = surf_detect(gray, params_);
      if (params_.max_features > 0 && pts.size() > std::size_t(params_.max_features)) {
        std::vector<std::size_t> idx(pts.size());
        for (std::size_t q = 0; q < idx.size(); ++q) idx[q] = q;
        std::stable_sort(idx.begin(), idx.end(),
                         [&](std::size_t a, std::size_t b) { return pts[a].response > pts[b].response; });
        idx.resize(std::size_t(params_.max_features));
        std::sort(idx.begin(), idx.end());
        std::vector<SurfPoint> kept;
        kept.reserve(idx.size());
        for (std::size_t q : idx) kept.push_back(pts[q]);
        pts = std::move(kept);
      }
      keypoints.reserve(pts.size());
      for (const SurfPoint& sp : pts)
        keypoints.emplace_back(cv::Point2f(sp.x, sp.y), 2.0f * sp.scale, 0.0f, sp.response, sp.octave,
                               sp.laplacian);
    }
  }
  if (!mask.empty()) {
    const cv::Mat m = mask.getMat();
    if (m.type() != CV_8UC1 || m.size() != gray.size())
      throw InvalidArgument("SURF: the mask must be 8-bit, one channel, of the image's size");
    std::vector<cv::KeyPoint> kept;
    kept.reserve(keypoints.size());
    for (const cv::KeyPoint& kp : keypoints) {
      const int x = int(std::lround(kp.pt.x)), y = int(std::lround(kp.pt.y));
      if (x >= 0 && y >= 0 && x < m.cols && y < m.rows && m.at<unsigned char>(y, x) != 0) kept.push_back(kp);
    }
    keypoints = std::move(kept);
  }
  if (gray.empty()) keypoints.clear();
  const bool want_descriptors = descriptors.needed();
  if (keypoints.empty()) {
    if (want_descriptors) descriptors.release();
    return;
  }
  const Integral ii(gray);
  std::array<float, kDescSamples * kDescSamples> weights{};
  for (int l = 0; l < kDescSamples; ++l)
    for (int k = 0; k < kDescSamples; ++k) {
      const float u = float(k) - 9.5f, v = float(l) - 9.5f;
      weights[std::size_t(l * kDescSamples + k)] = std::exp(-(u * u + v * v) / (2.0f * kDescSigma * kDescSigma));
    }
  cv::Mat desc;
  if (want_descriptors) desc.create(int(keypoints.size()), 64, CV_32F);
  // Each keypoint is oriented and described on its own (its own keypoint and descriptor row):
  // the split between workers does not change the result.
  cv::parallel_for_(cv::Range(0, int(keypoints.size())), [&](const cv::Range& r) {
    for (int q = r.start; q < r.end; ++q) {
      cv::KeyPoint& kp = keypoints[std::size_t(q)];
      const float s = kp.size > 0.0f ? 0.5f * kp.size : 1.2f;
      const float angle = params_.upright ? 0.0f : orientation(ii, kp.pt.x, kp.pt.y, s);
      kp.angle = float(angle * 180.0 / CV_PI);
      if (kp.angle >= 360.0f) kp.angle -= 360.0f;
      if (want_descriptors) describe(ii, kp.pt.x, kp.pt.y, s, angle, weights.data(), desc.ptr<float>(q));
    }
  });
  if (want_descriptors) desc.copyTo(descriptors);
}

}  // namespace ifs::detail
