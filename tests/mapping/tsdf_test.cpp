// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// TsdfVolume: exact synthetic scenes (a sphere in a box room, ray cast analytically), noise
// weighting, colour, determinism, settings, and the synthetic hallway from ground-truth poses.
#include <ifs/mapping/tsdf.hpp>  // first: the header is self-contained

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/sim/hallway.hpp>

namespace ifs {
namespace {

// ---- an analytic scene: a red sphere in a green box room (z up) ------------------------------

struct Scene {
  Eigen::Vector3d room_min{-3.0, -3.0, 0.0}, room_max{3.0, 3.0, 2.5};
  Eigen::Vector3d centre{0.0, 0.0, 1.0};
  double radius = 0.4;
  bool sphere = true;
  std::array<std::uint8_t, 3> sphere_rgb{220, 30, 30};
  std::array<std::uint8_t, 3> room_rgb{30, 200, 40};

  double distance(const Eigen::Vector3d& p) const {
    double d = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) d = std::min({d, std::abs(p[a] - room_min[a]), std::abs(p[a] - room_max[a])});
    if (sphere) d = std::min(d, std::abs((p - centre).norm() - radius));
    return d;
  }
  /// Ray parameter (the ray's camera-z units when d has z-component 1 in the camera) of the
  /// first hit, and whether it is the sphere.
  double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, bool& on_sphere) const {
    double best = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a)
      for (double wall : {room_min[a], room_max[a]}) {
        if (d[a] == 0.0) continue;
        const double t = (wall - o[a]) / d[a];
        if (t > 1e-9) best = std::min(best, t);
      }
    on_sphere = false;
    if (sphere) {  // |o + t d - c|^2 = r^2
      const Eigen::Vector3d oc = o - centre;
      const double A = d.squaredNorm(), B = 2.0 * oc.dot(d), C = oc.squaredNorm() - radius * radius;
      const double disc = B * B - 4.0 * A * C;
      if (disc >= 0.0) {
        const double t = (-B - std::sqrt(disc)) / (2.0 * A);
        if (t > 1e-9 && t < best) {
          best = t;
          on_sphere = true;
        }
      }
    }
    return best;
  }
};

PinholeIntrinsics scaled_kinect(double scale) {  // 525/525/319.5/239.5 at 640x480, scaled
  PinholeIntrinsics k;
  k.fx = k.fy = 525.0 * scale;
  k.width = int(640 * scale);
  k.height = int(480 * scale);
  k.cx = (k.width - 1) / 2.0;
  k.cy = (k.height - 1) / 2.0;
  return k;
}

/// Camera at `eye` looking at `target`, world z up (camera x right, y down, z forward).
Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Pose T = Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

struct RenderOptions {
  double depth_bias_m = 0.0;
  ColorOrder order = ColorOrder::kRGB;
  bool color = true;
  std::optional<PinholeIntrinsics> color_k;  ///< unregistered colour camera (same centre)
};

/// Exact float-metre depth (and colour) of the scene from T_world_camera.
Frame render(const Scene& scene, const PinholeIntrinsics& k, const Pose& T, const RenderOptions& opt = {}) {
  FramePixels px;
  px.depth_m = Image<float>(k.width, k.height, 1, 0.0f);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      bool s = false;
      const double z = scene.cast(T.translation(), T.linear() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0), s);
      px.depth_m(u, v) = float(z + opt.depth_bias_m);
    }
  const PinholeIntrinsics ck = opt.color_k ? *opt.color_k : k;
  if (opt.color) {
    px.color = Image<std::uint8_t>(ck.width, ck.height, 3);
    for (int v = 0; v < ck.height; ++v)
      for (int u = 0; u < ck.width; ++u) {
        bool s = false;
        scene.cast(T.translation(), T.linear() * Eigen::Vector3d((u - ck.cx) / ck.fx, (v - ck.cy) / ck.fy, 1.0), s);
        const auto& rgb = s ? scene.sphere_rgb : scene.room_rgb;
        for (int c = 0; c < 3; ++c) px.color(u, v, c) = rgb[std::size_t(opt.order == ColorOrder::kBGR ? 2 - c : c)];
      }
  }
  Frame f = make_owning_frame(std::move(px), opt.order, 0.001, k, 0, 0.0);
  if (opt.color_k) f.color_intrinsics = *opt.color_k;
  return f;
}

/// Eight views on a circle of radius 1.6 m around the sphere, 0.3 m above its centre.
std::vector<Pose> ring_poses(const Scene& scene, int n = 8) {
  std::vector<Pose> out;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * hallway::kPi * i / n;
    out.push_back(look_at(scene.centre + Eigen::Vector3d(1.6 * std::cos(a), 1.6 * std::sin(a), 0.3), scene.centre));
  }
  return out;
}

TsdfSettings scene_settings() {
  TsdfSettings s;
  s.voxel_m = 0.02;
  s.truncation_m = 0.08;
  s.min_depth_m = 0.2;
  s.max_depth_m = 10.0;
  return s;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t i = std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(i), v.end());
  return v[i];
}

/// Nearest-vertex queries within `radius` on a hash grid of cell `radius`.
class VertexGrid {
 public:
  VertexGrid(const TriangleMesh& m, double radius) : m_(m), r_(radius) {
    for (std::size_t i = 0; i < m.vertices.size(); ++i) cells_[key(m.vertices[i].cast<double>())].push_back(i);
  }
  bool has_vertex_within(const Eigen::Vector3d& p) const {
    const auto k = cell(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(pack(k[0] + dx, k[1] + dy, k[2] + dz));
          if (it == cells_.end()) continue;
          for (std::size_t i : it->second)
            if ((m_.vertices[i].cast<double>() - p).norm() <= r_) return true;
        }
    return false;
  }

 private:
  std::array<long long, 3> cell(const Eigen::Vector3d& p) const {
    return {(long long)std::floor(p.x() / r_), (long long)std::floor(p.y() / r_), (long long)std::floor(p.z() / r_)};
  }
  static long long pack(long long x, long long y, long long z) { return (x + (1 << 20)) << 42 | (y + (1 << 20)) << 21 | (z + (1 << 20)); }
  long long key(const Eigen::Vector3d& p) const {
    const auto c = cell(p);
    return pack(c[0], c[1], c[2]);
  }
  const TriangleMesh& m_;
  double r_;
  std::unordered_map<long long, std::vector<std::size_t>> cells_;
};

TriangleMesh fuse(const TsdfSettings& s, const std::vector<Frame>& frames, const std::vector<Pose>& poses,
                  TsdfVolume* out = nullptr) {
  TsdfVolume vol(s);
  for (std::size_t i = 0; i < frames.size(); ++i) vol.integrate(frames[i], poses[i]);
  if (out) *out = vol;
  return vol.extract_mesh();
}

struct SphereRoom : ::testing::Test {
  static void SetUpTestSuite() {
    k = scaled_kinect(0.5);
    poses = ring_poses(scene);
    for (const Pose& T : poses) frames.push_back(render(scene, k, T));
    mesh = fuse(scene_settings(), frames, poses);
  }
  static void TearDownTestSuite() { frames.clear(); }
  static inline Scene scene;
  static inline PinholeIntrinsics k;
  static inline std::vector<Pose> poses;
  static inline std::vector<Frame> frames;
  static inline TriangleMesh mesh;
};

TEST_F(SphereRoom, VerticesLieOnTheTrueSurface) {
  ASSERT_GT(mesh.triangles.size(), 1000u);
  std::vector<double> d;
  for (const auto& p : mesh.vertices) d.push_back(scene.distance(p.cast<double>()));
  const double voxel = scene_settings().voxel_m;
  // Exact depth: linear interpolation of a field that is linear across a plane is exact; the
  // sphere's curvature (r = 20 voxels) and the views' different projective scales cost little.
  EXPECT_LT(percentile(d, 0.5), 0.2 * voxel);
  EXPECT_LT(percentile(d, 0.95), 0.5 * voxel);
}

TEST_F(SphereRoom, CoversTheObservedSurface) {
  const double voxel = scene_settings().voxel_m;
  const VertexGrid grid(mesh, voxel);
  int seen = 0, covered = 0;
  for (std::size_t f = 0; f < frames.size(); ++f)
    for (int v = 8; v < k.height - 8; v += 9)
      for (int u = 8; u < k.width - 8; u += 9) {
        const double z = frames[f].depth.at_m(u, v);
        const Eigen::Vector3d p = poses[f] * k.back_project(u, v, z);
        ++seen;
        covered += grid.has_vertex_within(p) ? 1 : 0;
      }
  ASSERT_GT(seen, 1000);
  EXPECT_GT(double(covered) / seen, 0.9) << covered << " of " << seen;
}

TEST_F(SphereRoom, MeshIsConsistentlyOrientedAndFacesTheFreeSpace) {
  // Each directed edge at most once: the generated case table joins neighbouring cubes without
  // cracks or flipped triangles.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) ++directed[{t[std::size_t(e)], t[std::size_t((e + 1) % 3)]}];
  int repeated = 0;
  for (const auto& kv : directed) repeated += kv.second > 1 ? 1 : 0;
  EXPECT_EQ(repeated, 0);
  // The sphere's triangles face outwards (its outside is the free space).
  int sphere = 0, outward = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                          c = mesh.vertices[t[2]].cast<double>();
    const Eigen::Vector3d m = (a + b + c) / 3.0;
    if (std::abs((m - scene.centre).norm() - scene.radius) > 0.01) continue;
    ++sphere;
    outward += (b - a).cross(c - a).dot(m - scene.centre) > 0.0 ? 1 : 0;
  }
  ASSERT_GT(sphere, 200);
  EXPECT_GT(double(outward) / sphere, 0.99);
}

/// Fraction of vertices near the sphere that are red, and of those on the room that are green.
std::pair<double, double> colour_fractions(const Scene& scene, const TriangleMesh& m, double voxel) {
  int ns = 0, red = 0, nr = 0, green = 0;
  EXPECT_EQ(m.colors.size(), m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size() && i < m.colors.size(); ++i) {
    const Eigen::Vector3d p = m.vertices[i].cast<double>();
    const double ds = std::abs((p - scene.centre).norm() - scene.radius);
    const auto& c = m.colors[i];
    if (ds < 0.5 * voxel && (p - scene.centre).norm() < scene.radius + voxel) {
      ++ns;
      red += c[0] > 180 && c[1] < 80 && c[2] < 80 ? 1 : 0;
    } else if (ds > 3.0 * voxel) {
      ++nr;
      green += c[1] > 160 && c[0] < 80 && c[2] < 80 ? 1 : 0;
    }
  }
  EXPECT_GT(ns, 100);
  EXPECT_GT(nr, 100);
  return {ns ? double(red) / ns : 0.0, nr ? double(green) / nr : 0.0};
}

TEST_F(SphereRoom, CarriesTheColours) {
  const auto [red, green] = colour_fractions(scene, mesh, scene_settings().voxel_m);
  EXPECT_GT(red, 0.9);  // the sphere's rim blends with the wall behind it in a few vertices
  EXPECT_GT(green, 0.99);
}

TEST(Tsdf, ColourInBgrOrderAndFromAnUnregisteredCamera) {
  const Scene scene;
  const PinholeIntrinsics k = scaled_kinect(0.25);
  PinholeIntrinsics ck = scaled_kinect(0.5);  // a wider colour camera with its own intrinsics
  ck.fx = ck.fy = 230.0;
  ck.cx = 150.0;
  ck.cy = 125.0;
  const std::vector<Pose> poses = ring_poses(scene, 4);
  for (const RenderOptions& opt : {RenderOptions{0.0, ColorOrder::kBGR, true, std::nullopt},
                                   RenderOptions{0.0, ColorOrder::kRGB, true, ck}}) {
    std::vector<Frame> frames;
    for (const Pose& T : poses) frames.push_back(render(scene, k, T, opt));
    TsdfSettings s = scene_settings();
    s.voxel_m = 0.03;
    s.truncation_m = 0.12;
    const auto [red, green] = colour_fractions(scene, fuse(s, frames, poses), s.voxel_m);
    EXPECT_GT(red, 0.85) << (opt.color_k ? "unregistered" : "BGR");
    EXPECT_GT(green, 0.99) << (opt.color_k ? "unregistered" : "BGR");
  }
}

TEST(Tsdf, WithoutColourTheMeshHasNone) {
  Scene scene;
  const PinholeIntrinsics k = scaled_kinect(0.125);
  const Pose T = ring_poses(scene, 1)[0];
  RenderOptions opt;
  opt.color = false;
  const TriangleMesh m = fuse(scene_settings(), {render(scene, k, T, opt)}, {T});
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.colors.size(), m.vertices.size());  // colour-less vertices are black
  TsdfSettings s = scene_settings();
  s.integrate_color = false;
  const TriangleMesh n = fuse(s, {render(scene, k, T)}, {T});
  EXPECT_TRUE(n.colors.empty());
  EXPECT_EQ(n.vertices, m.vertices);
}

TEST(Tsdf, NoiseWeightingTrustsTheNearObservation) {
  // A wall seen head-on from 1 m with exact depth and from 3 m with a depth 2 cm too long.
  // Weighted, the 3 m view counts (sigma(1) / sigma(3))^2 ~ 1/50 of the 1 m view: the surface
  // stays at the wall. Unweighted, both count alike: the surface is half the bias behind.
  Scene scene;
  scene.sphere = false;
  const PinholeIntrinsics k = scaled_kinect(0.25);
  const Pose near = look_at({2.0, 0.0, 1.2}, {3.0, 0.0, 1.2}), far = look_at({0.0, 0.0, 1.2}, {3.0, 0.0, 1.2});
  const double bias = 0.02;
  RenderOptions biased;
  biased.depth_bias_m = bias;
  const std::vector<Frame> frames = {render(scene, k, near), render(scene, k, far, biased)};
  TsdfSettings s = scene_settings();
  s.voxel_m = 0.01;
  s.truncation_m = 0.05;
  auto median_offset = [&](bool weighting) {
    s.noise_weighting = weighting;
    const TriangleMesh m = fuse(s, frames, {near, far});
    std::vector<double> dx;
    for (const auto& p : m.vertices)  // the wall x = 3 inside the near view's footprint
      if (std::abs(p.x() - 3.0) < 0.04 && std::abs(p.y()) < 0.4 && std::abs(p.z() - 1.2) < 0.3) dx.push_back(p.x() - 3.0);
    EXPECT_GT(dx.size(), 500u);
    return percentile(dx, 0.5);
  };
  EXPECT_NEAR(median_offset(true), 0.0, 0.1 * bias);
  EXPECT_NEAR(median_offset(false), 0.5 * bias, 0.1 * bias);
}

TEST(Tsdf, SameInputSameMesh) {
  Scene scene;
  const PinholeIntrinsics k = scaled_kinect(0.25);
  const std::vector<Pose> poses = ring_poses(scene, 3);
  std::vector<Frame> frames;
  for (const Pose& T : poses) frames.push_back(render(scene, k, T));
  TsdfVolume a(scene_settings());
  const TriangleMesh ma = fuse(scene_settings(), frames, poses, &a);
  const TriangleMesh mb = fuse(scene_settings(), frames, poses);
  EXPECT_EQ(ma.vertices, mb.vertices);
  EXPECT_EQ(ma.colors, mb.colors);
  EXPECT_EQ(ma.triangles, mb.triangles);
  EXPECT_GT(a.block_count(), 0u);
  EXPECT_GE(a.memory_bytes(), a.block_count() * 512 * sizeof(TsdfVolume::Voxel));
  EXPECT_EQ(sizeof(TsdfVolume::Voxel), 24u);
}

TEST(Tsdf, BadSettingsAndFramesThrow) {
  auto with = [](auto change) {
    TsdfSettings s;
    change(s);
    return s;
  };
  EXPECT_NO_THROW(TsdfVolume{TsdfSettings{}});
  EXPECT_THROW(TsdfVolume(with([](TsdfSettings& s) { s.voxel_m = 0.0; })), InvalidArgument);
  EXPECT_THROW(TsdfVolume(with([](TsdfSettings& s) { s.voxel_m = -0.01; })), InvalidArgument);
  EXPECT_THROW(TsdfVolume(with([](TsdfSettings& s) { s.voxel_m = std::nan(""); })), InvalidArgument);
  EXPECT_THROW(TsdfVolume(with([](TsdfSettings& s) { s.truncation_m = 0.5 * s.voxel_m; })), InvalidArgument);
  EXPECT_THROW(TsdfVolume(with([](TsdfSettings& s) { s.max_depth_m = s.min_depth_m; })), InvalidArgument);
  EXPECT_THROW(TsdfVolume(with([](TsdfSettings& s) { s.min_depth_m = -1.0; })), InvalidArgument);
  EXPECT_THROW(TsdfVolume(with([](TsdfSettings& s) { s.block_size = 1; })), InvalidArgument);
  EXPECT_THROW(TsdfVolume(with([](TsdfSettings& s) { s.max_weight = 0.0f; })), InvalidArgument);
  EXPECT_THROW(TsdfVolume(with([](TsdfSettings& s) { s.allocation_stride = 0; })), InvalidArgument);
  EXPECT_THROW(TsdfSettings::for_depth_range(2.0, 1.0), InvalidArgument);
  EXPECT_THROW(TsdfSettings::for_depth_range(-1.0, 1.0), InvalidArgument);

  TsdfVolume vol{TsdfSettings{}};
  EXPECT_THROW(vol.integrate(Frame{}, Pose::Identity()), InvalidArgument);
  Frame f = render(Scene{}, scaled_kinect(0.125), Pose::Identity());
  f.intrinsics.width += 1;
  EXPECT_THROW(vol.integrate(f, Pose::Identity()), InvalidArgument);
}

TEST(Tsdf, SettingsForADepthRange) {
  const TsdfSettings kinect = TsdfSettings::for_depth_range(0.5, 4.5);
  EXPECT_NEAR(kinect.voxel_m, 0.0095, 1e-12);  // sigma(2.5 m) = 9.6 mm
  EXPECT_NEAR(kinect.truncation_m, 3.0 * DepthNoiseModel{}.axial_sigma_m(4.5), 1e-12);
  EXPECT_DOUBLE_EQ(kinect.min_depth_m, 0.5);
  EXPECT_DOUBLE_EQ(kinect.max_depth_m, 4.5);
  const TsdfSettings close = TsdfSettings::for_depth_range(0.3, 2.0);
  EXPECT_NEAR(close.voxel_m, 0.005, 1e-12);
  EXPECT_NEAR(close.truncation_m, 0.02, 1e-12);  // four voxels beat 3 sigma(2 m) = 1.8 cm
  EXPECT_NEAR(TsdfSettings::for_depth_range(0.1, 0.3).voxel_m, 0.005, 1e-12);
  EXPECT_NEAR(TsdfSettings::for_depth_range(10.0, 40.0).voxel_m, 0.05, 1e-12);
}

// ---- the synthetic hallway from ground truth ---------------------------------------------------

TEST(TsdfHallway, Slow1FromGroundTruthPosesIsWithinOnePointFiveCentimetres) {
  // slow1 with the Kinect's depth noise and disparity quantisation; one colour sub-frame (no
  // blur) to keep the render cheap. Every 5th of the first 100 frames at its ground-truth pose.
  hallway::KinectModel sensor;
  sensor.subframes = 1;
  const hallway::HallwayTrial trial = hallway::make_trial("slow1", std::nullopt, hallway::HallwaySpec{}, sensor, 1);
  const hallway::HallwayRenderer renderer(trial.hall, trial.sensor, trial.seed);
  const TsdfSettings s = TsdfSettings::for_depth_range(sensor.min_depth_m, sensor.max_depth_m);
  TsdfVolume vol(s);
  double integrate_s = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < 100; i += 5) {
    const hallway::HallwayFrame hf = renderer.render(trial.gait, trial.frame_time(i), i);
    Frame f;
    f.index = i;
    f.color = hf.color.view();
    f.depth.raw = hf.depth.view();
    f.depth.metres_per_unit = 1.0 / sensor.depth_scale;
    f.intrinsics = renderer.intrinsics();
    const auto t0 = std::chrono::steady_clock::now();
    vol.integrate(f, hf.T_world_camera);
    integrate_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++n;
  }
  const TriangleMesh m = vol.extract_mesh();
  ASSERT_GT(m.vertices.size(), 10000u);
  std::vector<double> d;
  for (const auto& p : m.vertices) d.push_back(hallway::surface_distance(trial.hall, p.cast<double>()));
  const double median = percentile(d, 0.5), p95 = percentile(d, 0.95);
  EXPECT_LE(median, 0.015);
  RecordProperty("voxel_mm", std::to_string(s.voxel_m * 1e3));
  RecordProperty("median_mm", std::to_string(median * 1e3));
  RecordProperty("p95_mm", std::to_string(p95 * 1e3));
  RecordProperty("integrate_ms_per_frame", std::to_string(integrate_s / n * 1e3));
  RecordProperty("blocks", std::to_string(vol.block_count()));
  RecordProperty("memory_MiB", std::to_string(double(vol.memory_bytes()) / (1 << 20)));
  std::printf("[ hallway  ] voxel %.1f mm, truncation %.1f mm: median %.2f mm, p95 %.2f mm, %zu vertices, "
              "%.1f ms/integrate (640x480), %zu blocks, %.1f MiB\n",
              s.voxel_m * 1e3, s.truncation_m * 1e3, median * 1e3, p95 * 1e3, m.vertices.size(), integrate_s / n * 1e3,
              vol.block_count(), double(vol.memory_bytes()) / (1 << 20));
}

}  // namespace
}  // namespace ifs
