// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The depth-noise study of the evaluation paper (its Fig. 1: the error of Kinect depth against
// distance): DepthNoiseStudy fits the dominant plane of each frame (a wall or a floor in view)
// and measures the spread of the depth about it per distance, and, for a static view, each
// pixel's spread over time. Eigen and the standard library only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <ifs/core/error.hpp>
#include <ifs/core/frame.hpp>

namespace ifs {

struct DepthNoiseSettings {
  int pixel_step = 2;            ///< every k-th pixel in u and v
  double bin_m = 0.25;           ///< distance bins centred on multiples of this [m]
  /// A point belongs to the plane when its depth is within band_per_m2 * z^2 (at least
  /// min_band_m) of the plane's along its ray: 6-10 sigma of the library's Kinect noise model
  /// (DepthNoiseModel, core/depth_noise_model.hpp: 1.2 mm + 1.9 mm (z - 0.4)^2) from 1 to 4 m, so the band keeps the noise whole but little
  /// of what stands in front of the surface (0.03 let a kitchen's clutter in).
  double band_per_m2 = 0.012;
  double min_band_m = 0.02;
  int ransac_iterations = 300;
  int refit_rounds = 3;          ///< weighted least-squares refits on the band's points
  double min_plane_share = 0.3;  ///< a plane holding fewer of the frame's points is not taken
  std::size_t min_bin_samples = 100;  ///< bins with fewer samples (or pixels) report no sigma
  /// Frames whose depths are kept per pixel for the spread over time (a static view's first
  /// ones; 60 frames at the default step: 18 MB for 640x480).
  std::size_t max_temporal_frames = 60;
  std::uint64_t seed = 1;        ///< RANSAC's draws (the same frame, the same plane)

  double band_m(double z) const { return std::max(min_band_m, band_per_m2 * z * z); }
};

/// A plane n . x + d = 0 in a camera's frame, n a unit vector.
struct DepthPlane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  std::size_t inliers = 0;
  /// The depth at which the ray (x, y, 1) meets the plane; NaN when it does not (in front).
  double depth_on_ray(double x, double y) const {
    const double nr = n.x() * x + n.y() * y + n.z();
    const double z = std::abs(nr) > 1e-9 ? -d / nr : std::numeric_limits<double>::quiet_NaN();
    return z > 0.0 ? z : std::numeric_limits<double>::quiet_NaN();
  }
};

/// One distance bin of the study.
struct DepthNoiseBin {
  double distance_m = 0.0;  ///< the bin's centre
  /// Spread of the depth about the frame's plane along each ray: 1.4826 x the median absolute
  /// deviation (a robust sigma) of the residuals of every frame's points in this bin.
  std::size_t spatial_samples = 0;
  double spatial_sigma_m = std::numeric_limits<double>::quiet_NaN();
  /// Spread over time: the RMS over the bin's pixels (by their median depth) of each pixel's
  /// standard deviation across the frames, its depths farther than the plane band from its
  /// median left out (a mixed pixel at an edge, a passer-by; pixels with 3+ depths left).
  /// Meaningful for a static view only.
  std::size_t temporal_pixels = 0;
  double temporal_sigma_m = std::numeric_limits<double>::quiet_NaN();
};

/// sigma(z) = c0 + c1 z + c2 z^2 [m], fitted to bins (the Kinect's axial model,
/// a + b (z - z0)^2, is of this form).
struct QuadraticNoise {
  Eigen::Vector3d c = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double at(double z) const { return c(0) + c(1) * z + c(2) * z * z; }
  bool valid() const { return c.allFinite(); }
};

class DepthNoiseStudy {
 public:
  explicit DepthNoiseStudy(DepthNoiseSettings s = {}) : s_(s) {
    if (s_.pixel_step < 1 || !(s_.bin_m > 0.0) || s_.ransac_iterations < 1 || !(s_.band_per_m2 > 0.0))
      throw InvalidArgument("depth-noise settings: pixel step, bin, iterations and band must be positive");
  }

  /// Adds a frame: fits its dominant plane and collects the depth residuals about it. Returns
  /// the plane, or nullopt when the frame has none (too few depth pixels, or no plane holding
  /// min_plane_share of them); such a frame adds nothing.
  /// Every depth pixel of the frame (its first max_temporal_frames frames of one size) also
  /// counts for the spread over time, plane or not.
  std::optional<DepthPlane> add(const Frame& f) {
    ++frames_;
    const std::vector<Sample> pts = samples(f);
    const int cols = (f.depth.width() + s_.pixel_step - 1) / s_.pixel_step;
    const int rows = (f.depth.height() + s_.pixel_step - 1) / s_.pixel_step;
    if (pixels_.empty() && !pts.empty()) cols_ = cols, pixels_.assign(std::size_t(cols) * std::size_t(rows), {});
    if (cols == cols_ && std::size_t(cols) * std::size_t(rows) == pixels_.size() && temporal_frames_ < s_.max_temporal_frames) {
      ++temporal_frames_;
      for (const Sample& p : pts)
        pixels_[std::size_t(p.v / s_.pixel_step) * std::size_t(cols_) + std::size_t(p.u / s_.pixel_step)].push_back(float(p.z));
    }
    std::optional<DepthPlane> plane = fit(pts);
    if (!plane) return std::nullopt;
    ++planes_;
    for (const Sample& p : pts) {
      const double z_plane = plane->depth_on_ray(p.x, p.y);
      if (!std::isfinite(z_plane)) continue;
      const double r = p.z - z_plane;
      if (std::abs(r) <= s_.band_m(z_plane)) residuals_[bin_of(z_plane)].push_back(r);
    }
    return plane;
  }

  std::size_t frames() const noexcept { return frames_; }
  std::size_t planes() const noexcept { return planes_; }  ///< frames a plane was found in
  std::size_t temporal_frames() const noexcept { return temporal_frames_; }  ///< frames kept per pixel

  /// The bins with samples, nearest first.
  std::vector<DepthNoiseBin> bins() const {
    std::map<int, DepthNoiseBin> out;
    for (const auto& [b, r] : residuals_) {
      DepthNoiseBin& o = out[b];
      o.distance_m = b * s_.bin_m;
      o.spatial_samples = r.size();
      if (r.size() >= s_.min_bin_samples) o.spatial_sigma_m = robust_sigma(r);
    }
    std::map<int, std::pair<std::size_t, double>> var;  // pixels, sum of variances
    std::vector<double> z;
    for (const std::vector<float>& depths : pixels_) {
      if (depths.size() < 3) continue;
      z.assign(depths.begin(), depths.end());
      const double med = median(z);
      const int b = bin_of(med);
      const double clip = s_.band_m(med);
      double sum = 0.0, sum2 = 0.0;
      std::size_t n = 0;
      for (float d : depths)
        if (std::abs(d - med) <= clip) ++n, sum += d, sum2 += double(d) * d;
      if (n < 3) continue;
      const double mean = sum / double(n);
      auto& [pixels, total] = var[b];
      ++pixels;
      total += std::max(0.0, (sum2 - double(n) * mean * mean) / double(n - 1));
    }
    for (const auto& [b, v] : var) {
      DepthNoiseBin& o = out[b];
      o.distance_m = b * s_.bin_m;
      o.temporal_pixels = v.first;
      if (v.first >= s_.min_bin_samples) o.temporal_sigma_m = std::sqrt(v.second / double(v.first));
    }
    std::vector<DepthNoiseBin> list;
    for (const auto& [b, o] : out) list.push_back(o);
    return list;
  }

  /// sigma(z) = c0 + c1 z + c2 z^2 fitted by least squares to the spatial (or temporal) sigmas
  /// of `bins` (those of bins()), each bin weighted by its samples over sigma^2 (relative errors
  /// count alike); invalid with fewer than three bins.
  static QuadraticNoise fit_quadratic(const std::vector<DepthNoiseBin>& bins, bool temporal = false) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d y = Eigen::Vector3d::Zero();
    int used = 0;
    for (const DepthNoiseBin& b : bins) {
      const double s = temporal ? b.temporal_sigma_m : b.spatial_sigma_m;
      if (!std::isfinite(s) || !(s > 0.0)) continue;
      const double w = double(temporal ? b.temporal_pixels : b.spatial_samples) / (s * s);
      const Eigen::Vector3d x(1.0, b.distance_m, b.distance_m * b.distance_m);
      A += w * x * x.transpose();
      y += w * s * x;
      ++used;
    }
    QuadraticNoise q;
    if (used < 3) return q;
    const Eigen::Vector3d c = A.ldlt().solve(y);
    if (c.allFinite()) q.c = c;
    return q;
  }

 private:
  struct Sample {
    int u, v;
    double x, y, z;  // ray (x, y, 1) and the measured depth
  };

  int bin_of(double z) const { return int(std::lround(z / s_.bin_m)); }

  std::vector<Sample> samples(const Frame& f) const {
    std::vector<Sample> pts;
    const PinholeIntrinsics& k = f.intrinsics;
    if (f.depth.empty() || !(k.fx != 0.0) || !(k.fy != 0.0)) return pts;
    for (int v = 0; v < f.depth.height(); v += s_.pixel_step)
      for (int u = 0; u < f.depth.width(); u += s_.pixel_step) {
        const double z = f.depth.at_m(u, v);
        if (z > 0.0 && std::isfinite(z)) pts.push_back({u, v, (u - k.cx) / k.fx, (v - k.cy) / k.fy, z});
      }
    return pts;
  }

  std::size_t count_in_band(const std::vector<Sample>& pts, const DepthPlane& p) const {
    std::size_t n = 0;
    for (const Sample& q : pts) {
      const double z = p.depth_on_ray(q.x, q.y);
      n += std::isfinite(z) && std::abs(q.z - z) <= s_.band_m(z) ? 1 : 0;
    }
    return n;
  }

  std::optional<DepthPlane> fit(const std::vector<Sample>& pts) const {
    if (pts.size() < 100) return std::nullopt;
    std::mt19937_64 rng(s_.seed);
    auto point = [](const Sample& q) { return Eigen::Vector3d(q.x * q.z, q.y * q.z, q.z); };
    DepthPlane best;
    for (int it = 0; it < s_.ransac_iterations; ++it) {
      const Eigen::Vector3d a = point(pts[rng() % pts.size()]), b = point(pts[rng() % pts.size()]),
                            c = point(pts[rng() % pts.size()]);
      Eigen::Vector3d n = (b - a).cross(c - a);
      if (!(n.norm() > 1e-6)) continue;
      DepthPlane p;
      p.n = n.normalized();
      p.d = -p.n.dot(a);
      p.inliers = count_in_band(pts, p);
      if (p.inliers > best.inliers) best = p;
    }
    // Weighted least squares on the band's points, weights 1 / band(z)^2 (the noise grows as
    // z^2: far points pull less), re-selecting the band each round.
    for (int round = 0; round < s_.refit_rounds && best.inliers > 0; ++round) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      double wsum = 0.0;
      std::vector<std::pair<Eigen::Vector3d, double>> in;
      for (const Sample& q : pts) {
        const double z = best.depth_on_ray(q.x, q.y);
        if (!std::isfinite(z) || std::abs(q.z - z) > s_.band_m(z)) continue;
        const double w = 1.0 / (s_.band_m(z) * s_.band_m(z));
        in.emplace_back(point(q), w);
        mean += w * in.back().first;
        wsum += w;
      }
      if (in.size() < 3) break;
      mean /= wsum;
      Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
      for (const auto& [p, w] : in) C += w * (p - mean) * (p - mean).transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
      DepthPlane p;
      p.n = es.eigenvectors().col(0);
      p.d = -p.n.dot(mean);
      p.inliers = count_in_band(pts, p);
      best = p;
    }
    if (double(best.inliers) < s_.min_plane_share * double(pts.size())) return std::nullopt;
    return best;
  }

  static double median(std::vector<double>& v) {
    const std::size_t m = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(m), v.end());
    return v[m];
  }
  static double robust_sigma(std::vector<double> r) {
    const double med = median(r);
    for (double& x : r) x = std::abs(x - med);
    return 1.4826 * median(r);
  }

  DepthNoiseSettings s_;
  std::size_t frames_ = 0, planes_ = 0, temporal_frames_ = 0;
  std::map<int, std::vector<double>> residuals_;  // by bin
  std::vector<std::vector<float>> pixels_;        // depths by sampled pixel (the first frame's size)
  int cols_ = 0;
};

}  // namespace ifs
