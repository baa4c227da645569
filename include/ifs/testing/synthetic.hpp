// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Exactly known data for the conformance suites (Eigen only): a ray-traced textured room, its views, landmarks and correspondences.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <ifs/core/camera.hpp>
#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/core/image.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/core/trajectory.hpp>
#include <ifs/pipeline/frame_source.hpp>
#include <ifs/registration/rigid.hpp>

namespace ifs::testing {

/// SplitMix64: a tiny deterministic generator, the same on every standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform(double lo = 0.0, double hi = 1.0) { return lo + (hi - lo) * double(next() >> 11) * 0x1.0p-53; }
  std::size_t below(std::size_t n) { return n ? std::size_t(next() % n) : 0; }

 private:
  std::uint64_t s_;
};

/// A rotation by `deg` degrees about `axis` and a translation `t`.
inline Pose motion(const Eigen::Vector3d& t, double deg, const Eigen::Vector3d& axis) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(deg * 3.14159265358979323846 / 180.0, axis.normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

/// The camera of the synthetic views: 320x240, no distortion.
inline PinholeIntrinsics synthetic_intrinsics() {
  PinholeIntrinsics k;
  k.fx = k.fy = 290.0;
  k.cx = 159.5;
  k.cy = 119.5;
  k.width = 320;
  k.height = 240;
  return k;
}

/// A closed room (x in [-1.3, 1.2], y in [-1.2, 1.0] (y down: the floor at +1), z in [-1, 3])
/// with a box on the floor to the right (its left face seen: every direction constrained), every face textured with a checkerboard of random gray cells
/// (corners for KLT and keypoint detectors). The world frame is the first camera's.
class SyntheticScene {
 public:
  /// Ray from `o` along `d` (world): the distance t (hit = o + t d) to the first surface, the
  /// hit face's axis in `axis` (0..2) and whether it is the box. nullopt: no hit.
  std::optional<double> cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, int* axis = nullptr, bool* box = nullptr) const {
    double t_room = std::numeric_limits<double>::infinity();
    int a_room = -1;
    for (int a = 0; a < 3; ++a) {
      if (d(a) == 0.0) continue;
      const double t = ((d(a) > 0.0 ? room_hi_(a) : room_lo_(a)) - o(a)) / d(a);
      if (t > 0.0 && t < t_room) t_room = t, a_room = a;
    }
    if (a_room < 0) return std::nullopt;
    double t_in = 0.0, t_out = std::numeric_limits<double>::infinity();
    int a_in = -1;
    for (int a = 0; a < 3; ++a) {
      if (d(a) == 0.0) {
        if (o(a) < box_lo_(a) || o(a) > box_hi_(a)) t_out = -1.0;
        continue;
      }
      double t0 = (box_lo_(a) - o(a)) / d(a), t1 = (box_hi_(a) - o(a)) / d(a);
      if (t0 > t1) std::swap(t0, t1);
      if (t0 > t_in) t_in = t0, a_in = a;
      t_out = std::min(t_out, t1);
    }
    const bool hit_box = a_in >= 0 && t_in <= t_out && t_in > 0.0 && t_in < t_room;
    if (axis) *axis = hit_box ? a_in : a_room;
    if (box) *box = hit_box;
    return hit_box ? t_in : t_room;
  }

  /// Gray level of the texture at a surface point of a face with normal axis `axis`.
  static std::uint8_t texture(const Eigen::Vector3d& p, int axis, bool box) {
    const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
    const double cell = box ? 0.07 : 0.15;
    const auto i = std::int64_t(std::floor(p(u) / cell)), j = std::int64_t(std::floor(p(v) / cell));
    Rng h(std::uint64_t(i * 73856093) ^ std::uint64_t(j * 19349663) ^ std::uint64_t(axis * 83492791 + (box ? 7 : 0)));
    return std::uint8_t(25 + h.below(206));
  }

  /// The view from T_world_camera: RGB color (gray texture, tinted per face) and float depth.
  Frame render(const Pose& T_world_camera, std::size_t index, double timestamp_s,
               const PinholeIntrinsics& k = synthetic_intrinsics()) const {
    FramePixels px;
    px.color = Image<std::uint8_t>(k.width, k.height, 3);
    px.depth_m = Image<float>(k.width, k.height, 1);
    const Eigen::Matrix3d R = T_world_camera.linear();
    const Eigen::Vector3d o = T_world_camera.translation();
    for (int v = 0; v < k.height; ++v)
      for (int u = 0; u < k.width; ++u) {
        const Eigen::Vector3d d = R * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
        int axis = 0;
        bool box = false;
        const std::optional<double> t = cast(o, d, &axis, &box);
        if (!t) continue;
        px.depth_m(u, v) = float(*t);  // the camera ray has z = 1: t is the depth
        const std::uint8_t g = texture(o + *t * d, axis, box);
        for (int c = 0; c < 3; ++c) px.color(u, v, c) = std::uint8_t(std::min(255, g + (c == axis ? 20 : 0)));
      }
    return make_owning_frame(std::move(px), ColorOrder::kRGB, 1.0, k, index, timestamp_s);
  }

  /// Surface points seen by the camera at T_world_camera, sampled at random pixels.
  std::vector<Eigen::Vector3d> landmarks(const Pose& T_world_camera, std::size_t n, std::uint64_t seed,
                                         const PinholeIntrinsics& k = synthetic_intrinsics()) const {
    Rng rng(seed);
    std::vector<Eigen::Vector3d> out;
    for (std::size_t tries = 0; out.size() < n && tries < 20 * n; ++tries) {
      const double u = rng.uniform(8.0, k.width - 9.0), v = rng.uniform(8.0, k.height - 9.0);
      const Eigen::Vector3d d = T_world_camera.linear() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      if (const auto t = cast(T_world_camera.translation(), d)) out.push_back(T_world_camera.translation() + *t * d);
    }
    return out;
  }

  /// Whether the camera sees world point X (in the image, not occluded).
  bool sees(const Pose& T_world_camera, const Eigen::Vector3d& X, const PinholeIntrinsics& k = synthetic_intrinsics()) const {
    const Eigen::Vector3d p = T_world_camera.inverse() * X;
    if (p.z() < 0.1) return false;
    const Eigen::Vector2d px = k.project(p);
    if (px.x() < 2.0 || px.y() < 2.0 || px.x() > k.width - 3.0 || px.y() > k.height - 3.0) return false;
    const Eigen::Vector3d d = T_world_camera.linear() * (p / p.z());
    const auto t = cast(T_world_camera.translation(), d);
    return t && std::abs(*t - p.z()) < 1e-6;
  }

 private:
  Eigen::Vector3d room_lo_{-1.3, -1.2, -1.0}, room_hi_{1.2, 1.0, 3.0};
  Eigen::Vector3d box_lo_{0.2, 0.3, 1.6}, box_hi_{0.7, 1.0, 2.2};
};

/// Camera i of the synthetic sequence: a smooth handheld-like path (about 1 cm and 0.4 deg
/// per frame), T_world_camera.
inline Pose synthetic_camera(std::size_t i) {
  const double s = double(i);
  return motion({0.008 * s, 0.003 * std::sin(0.3 * s), 0.006 * s}, 0.4 * s, {0.2, 1.0, 0.1});
}

/// A fixed descriptor per landmark id: 32 random bytes (binary) or 32 floats.
inline void append_descriptor(Descriptors& d, std::size_t id) {
  Rng rng(0xde5c0000ULL + id);
  if (d.kind == Descriptors::Kind::kBinary) {
    for (int b = 0; b < 32; ++b) d.bytes.push_back(std::uint8_t(rng.next() & 0xff));
  } else {
    for (int b = 0; b < 32; ++b) d.floats.push_back(float(rng.uniform()));
  }
  d.cols = 32;
  ++d.rows;
}

/// Features of a synthetic view with known identities: every visible landmark becomes a
/// keypoint with its camera-frame point and its landmark's descriptor; `ids` says which.
struct LabelledFeatures {
  FrameFeatures features;
  std::vector<std::size_t> ids;  ///< landmark of each row
};
inline LabelledFeatures labelled_features(const SyntheticScene& scene, const std::vector<Eigen::Vector3d>& landmarks,
                                          const Pose& T_world_camera, std::size_t frame_index,
                                          Descriptors::Kind kind = Descriptors::Kind::kBinary,
                                          const PinholeIntrinsics& k = synthetic_intrinsics()) {
  LabelledFeatures out;
  out.features.frame_index = frame_index;
  out.features.descriptors.kind = kind;
  const Pose T_camera_world = T_world_camera.inverse();
  for (std::size_t id = 0; id < landmarks.size(); ++id) {
    if (!scene.sees(T_world_camera, landmarks[id], k)) continue;
    const Eigen::Vector3d p = T_camera_world * landmarks[id];
    out.features.points.push_back(p);
    out.features.keypoints.push_back(k.project(p).cast<float>());
    append_descriptor(out.features.descriptors, id);
    out.ids.push_back(id);
  }
  out.features.detected = out.features.points.size();
  return out;
}

/// `n` exact correspondences of random points 1-3 m in front of the origin camera under the
/// motion T_origin_candidate (origin[i] = T * candidate[i]).
inline Correspondences exact_correspondences(std::size_t n, const Pose& T_origin_candidate, std::uint64_t seed) {
  Rng rng(seed);
  Correspondences c;
  const Pose T_candidate_origin = T_origin_candidate.inverse();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p(rng.uniform(-1.0, 1.0), rng.uniform(-0.8, 0.8), rng.uniform(1.0, 3.0));
    c.origin.push_back(p);
    c.candidate.push_back(T_candidate_origin * p);
  }
  return c;
}

/// A FrameSource of `n` synthetic views along synthetic_camera (30 Hz), with ground truth.
class SyntheticSequence : public FrameSource {
 public:
  explicit SyntheticSequence(std::size_t n = 12, double fps = 30.0) : n_(n), fps_(fps) {
    for (std::size_t i = 0; i < n_; ++i) gt_.push_back(double(i) / fps_, synthetic_camera(i));
  }
  std::optional<Frame> next() override {
    if (i_ >= n_) return std::nullopt;
    const std::size_t i = i_++;
    return scene_.render(synthetic_camera(i), i, double(i) / fps_);
  }
  std::optional<std::size_t> size() const override { return n_; }
  const Trajectory* ground_truth() const override { return &gt_; }
  std::string kind() const override { return "synthetic"; }
  double fps() const override { return fps_; }

 private:
  SyntheticScene scene_;
  std::size_t n_, i_ = 0;
  double fps_;
  Trajectory gt_;
};

/// A trivial Eigen-only extractor for WindowFeatureStore: a keypoint every `step_px` pixels
/// with valid depth, its back-projected point, and a 24-bit binary descriptor of the gray
/// levels around it (brighter than the centre or not), padded to 4 bytes.
struct GridExtractor {
  int step_px = 12;
  FrameFeatures extract(const Frame& f) const {
    FrameFeatures out;
    if (f.color.empty() || f.depth.empty() || step_px < 1) return out;
    const int w = std::min(f.color.width, f.depth.width()), h = std::min(f.color.height, f.depth.height());
    auto gray = [&](int u, int v) {
      int s = 0;
      for (int c = 0; c < f.color.channels; ++c) s += f.color(u, v, c);
      return s / std::max(1, f.color.channels);
    };
    for (int v = 3; v + 3 < h; v += step_px)
      for (int u = 3; u + 3 < w; u += step_px) {
        const float z = f.depth.at_m(u, v);
        if (!(z > 0.0f)) continue;
        out.keypoints.emplace_back(float(u), float(v));
        out.points.push_back(f.intrinsics.back_project(u, v, z));
        std::uint32_t bits = 0;
        int b = 0;
        for (int dv = -2; dv <= 2; ++dv)
          for (int du = -2; du <= 2; ++du)
            if (du || dv) bits |= std::uint32_t(gray(u + du, v + dv) > gray(u, v)) << b++;
        for (int k = 0; k < 4; ++k) out.descriptors.bytes.push_back(std::uint8_t(bits >> (8 * k)));
        ++out.descriptors.rows;
      }
    out.descriptors.cols = 4;
    out.detected = out.points.size();
    return out;
  }
};

}  // namespace ifs::testing
