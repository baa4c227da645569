// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The synthetic canine hallway: exact geometry, the gait's sharp and blurred frames, range
// rules and determinism.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <ifs/sim/hallway.hpp>

namespace ifs::hallway {
namespace {

/// Independent ray cast: the nearest positive hit among the six planes of the box.
double analytic_depth(const HallwaySpec& h, const Pose& T, const PinholeIntrinsics& k, double u, double v) {
  const Eigen::Vector3d o = T.translation();
  const Eigen::Vector3d d = T.linear() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
  const Eigen::ParametrizedLine<double, 3> ray(o, d.normalized());
  const Eigen::Hyperplane<double, 3> planes[] = {
      {Eigen::Vector3d::UnitX(), h.start_margin_m},         {Eigen::Vector3d::UnitX(), -(h.length_m + h.end_margin_m)},
      {Eigen::Vector3d::UnitY(), h.width_m / 2.0},          {Eigen::Vector3d::UnitY(), -h.width_m / 2.0},
      {Eigen::Vector3d::UnitZ(), 0.0},                      {Eigen::Vector3d::UnitZ(), -h.height_m}};
  double best = std::numeric_limits<double>::infinity();
  for (const auto& p : planes) {
    const double s = ray.intersectionParameter(p);
    if (s > 1e-9 && std::isfinite(s)) best = std::min(best, s);
  }
  const Eigen::Vector3d hit = ray.pointAt(best);
  return (T.inverse() * hit).z();  // z-depth in the camera
}

KinectModel exact_sensor() {
  KinectModel s;
  s.depth_noise = false;
  s.color_noise = 0.0;
  return s;
}

TEST(Hallway, DepthIsTheAnalyticDistanceToTheWall) {
  HallwaySpec hall;
  hall.length_m = 20.0;
  const KinectModel sensor = exact_sensor();
  const HallwayRenderer r(hall, sensor, 3);
  const PinholeIntrinsics k = r.intrinsics();
  EXPECT_NEAR(k.fx, 320.0 / std::tan(deg2rad(28.5)), 1e-9);
  EXPECT_NEAR(k.fy, 240.0 / std::tan(deg2rad(21.5)), 1e-9);

  // Facing the right wall (y = -1) from y = 0.2: every pixel sees it at z = 1.2 m.
  Pose facing = Pose::Identity();
  facing.linear().col(0) = Eigen::Vector3d(-1, 0, 0);  // image right
  facing.linear().col(1) = Eigen::Vector3d(0, 0, -1);  // image down
  facing.linear().col(2) = Eigen::Vector3d(0, -1, 0);  // optical axis
  facing.translation() = Eigen::Vector3d(5.0, 0.2, 1.2);
  std::vector<float> depth;
  r.depth_only(facing, depth);
  for (int v : {0, 100, 239, 479})
    for (int u : {0, 320, 639}) EXPECT_NEAR(depth[std::size_t(v) * 640 + std::size_t(u)], 1.2, 1e-6) << u << "," << v;

  // The dog's camera, oblique: walls, ceiling and the start wall at their analytic distances.
  const GaitModel g = GaitModel::for_speed(1.6, false, 3, hall);
  for (double t : {0.0, 0.7, 2.3, 5.0}) {
    const Pose T = g.camera_pose(t);
    r.depth_only(T, depth);
    int checked = 0;
    for (int v = 0; v < 480; v += 37)
      for (int u = 0; u < 640; u += 41) {
        const double z = analytic_depth(hall, T, k, u, v);
        EXPECT_NEAR(depth[std::size_t(v) * 640 + std::size_t(u)], z, 2e-6 * z) << "t " << t << " px " << u << "," << v;
        EXPECT_NEAR(r.exact_depth(T, u, v), z, 1e-9 * z);
        ++checked;
      }
    EXPECT_GT(checked, 100);
  }
  // Rendered (noise off) raw depth: the same within the 1/5000 m step, 0 outside 0.5-4.5 m.
  const HallwayFrame f = r.render(g, 1.0, 1);
  int valid = 0;
  for (int v = 0; v < 480; v += 13)
    for (int u = 0; u < 640; u += 17) {
      const double z = analytic_depth(hall, f.T_world_camera, k, u, v);
      const std::uint16_t raw = f.depth(u, v);
      if (z < 0.5 || z > 4.5) {
        EXPECT_EQ(raw, 0) << z;
      } else {
        EXPECT_NEAR(raw / 5000.0, z, 0.5 / 5000.0 + 1e-6 * z);
        ++valid;
      }
    }
  EXPECT_GT(valid, 500);
}

TEST(Hallway, SurfaceDistanceIsZeroOnTheRenderedDepthAndExactInside) {
  HallwaySpec hall;
  hall.length_m = 20.0;
  // Hand-picked points: the centre line at 1 m height is 1 m from either side wall; near the
  // floor the floor wins; near the start wall (x = -2.5) that one.
  EXPECT_DOUBLE_EQ(surface_distance(hall, {5.0, 0.0, 1.0}), 1.0);
  EXPECT_DOUBLE_EQ(surface_distance(hall, {5.0, 0.3, 0.1}), 0.1);
  EXPECT_NEAR(surface_distance(hall, {-2.3, 0.0, 1.2}), 0.2, 1e-12);
  EXPECT_NEAR(surface_distance(hall, {21.4, 0.0, 1.2}), 0.1, 1e-12);  // end wall at 20 + 1.5
  EXPECT_NEAR(surface_distance(hall, {5.0, -0.98, 2.0}), 0.02, 1e-12);
  // Every pixel of an exact render back-projects onto a surface.
  const KinectModel sensor = exact_sensor();
  const HallwayRenderer r(hall, sensor, 3);
  const PinholeIntrinsics k = r.intrinsics();
  const GaitModel g = GaitModel::for_speed(1.0, false, 3, hall);
  std::vector<float> depth;
  int checked = 0;
  for (double t : {0.0, 3.1}) {
    const Pose T = g.camera_pose(t);
    r.depth_only(T, depth);
    for (int v = 0; v < 480; v += 23)
      for (int u = 0; u < 640; u += 29) {
        const double z = depth[std::size_t(v) * 640 + std::size_t(u)];
        if (!(z > 0.0)) continue;
        EXPECT_LT(surface_distance(hall, T * k.back_project(u, v, z)), 1e-5 * z) << u << "," << v;
        ++checked;
      }
  }
  EXPECT_GT(checked, 500);
}

/// Mean squared gradient of the gray image: high when sharp.
double sharpness(const HallwayFrame& f) {
  const auto& c = f.color;
  double s = 0.0;
  auto gray = [&](int u, int v) { return 0.299 * c(u, v, 0) + 0.587 * c(u, v, 1) + 0.114 * c(u, v, 2); };
  for (int v = 0; v < c.height() - 1; ++v)
    for (int u = 0; u < c.width() - 1; ++u) {
      const double gx = gray(u + 1, v) - gray(u, v), gy = gray(u, v + 1) - gray(u, v);
      s += gx * gx + gy * gy;
    }
  return s / double(c.width() * c.height());
}

TEST(Hallway, RollRateVanishesAtInflectionsAndBlurIsLeastThere) {
  HallwaySpec hall;
  hall.length_m = 20.0;
  const double v = *trial_speed("medium1");
  const GaitModel g = GaitModel::for_speed(v, false, 7, hall);
  EXPECT_NEAR(g.stride_hz, 1.6 + 0.5 * v, 1e-12);
  EXPECT_NEAR(g.roll_amp_rad, deg2rad(4.0 + 3.0 * v), 0.051 * deg2rad(4.0 + 3.0 * v));
  const double h = 1e-4;
  auto body_rate = [&](double t) {  // full angular speed of the camera [rad/s]
    return rotation_angle_rad(g.camera_pose(t - h).linear().transpose() * g.camera_pose(t + h).linear()) / (2 * h);
  };
  for (int k = 0; k < 6; ++k) {
    const double ti = g.inflection_time(k), tm = g.midway_time(k);
    EXPECT_NEAR(g.roll_rate(ti), 0.0, 1e-9);
    EXPECT_NEAR(std::abs(g.roll(ti)), g.roll_amp_rad, 1e-9);
    EXPECT_NEAR(std::abs(g.roll_rate(tm)), g.roll_amp_rad * 2 * kPi * g.stride_hz, 1e-9);
    EXPECT_NEAR(g.roll(tm), 0.0, 1e-9);
    EXPECT_LT(body_rate(ti), 1e-3 * body_rate(tm));
  }

  // Blur by integrating the sub-frames: sharp at the inflections, blurred midway.
  KinectModel sensor = exact_sensor();
  const HallwayRenderer r(hall, sensor, 7);
  double sharp = 0.0, blurred = 0.0;
  for (int k = 2; k < 6; ++k) {
    const double si = sharpness(r.render(g, g.inflection_time(k), 0));
    const double sm = sharpness(r.render(g, g.midway_time(k), 0));
    EXPECT_GT(si, 1.2 * sm) << "half-stride " << k;
    sharp += si, blurred += sm;
  }
  EXPECT_GT(sharp, 1.5 * blurred);
  // With one sub-frame (no exposure integration) there is no such difference.
  sensor.subframes = 1;
  const HallwayRenderer r1(hall, sensor, 7);
  const double s1i = sharpness(r1.render(g, g.inflection_time(3), 0));
  const double s1m = sharpness(r1.render(g, g.midway_time(3), 0));
  EXPECT_LT(std::abs(s1i - s1m), 0.35 * std::max(s1i, s1m));
}

TEST(Hallway, DepthRangeRulesWithNoise) {
  HallwaySpec hall;
  hall.length_m = 12.0;
  const KinectModel sensor;  // noise on
  const HallwayRenderer r(hall, sensor, 11);
  // The fast trial runs close to the right wall: part of the view is inside the minimum range.
  const GaitModel g = GaitModel::for_speed(*trial_speed("fast1"), false, 11, hall);
  EXPECT_NEAR(g.lateral_m, -(hall.width_m / 2 - 0.25), 1e-12);
  std::size_t too_close = 0, zeros_for_close = 0, valid = 0;
  for (double t : {0.5, 1.3, 2.9}) {
    const HallwayFrame f = r.render(g, t, 5);
    std::vector<float> exact;
    r.depth_only(f.T_world_camera, exact);
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u) {
        const std::uint16_t raw = f.depth(u, v);
        if (raw != 0) {
          ++valid;
          ASSERT_GE(raw, 0.5 * 5000);
          ASSERT_LE(raw, 4.5 * 5000);
        }
        const float z = exact[std::size_t(v) * 640 + std::size_t(u)];
        if (z < 0.45f) {
          ++too_close;
          zeros_for_close += raw == 0;
        }
      }
  }
  EXPECT_GT(valid, 100000u);
  EXPECT_GT(too_close, 1000u);  // the near wall
  EXPECT_EQ(zeros_for_close, too_close);

  // Noise: sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2, quantised, unbiased on average.
  double sum = 0.0, sum2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double z = r.sensor_z(3.0, std::uint64_t(i));
    ASSERT_GT(z, 0.0);
    sum += z - 3.0, sum2 += (z - 3.0) * (z - 3.0);
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  const double expect_sd = 0.0012 + 0.0019 * 2.6 * 2.6;
  EXPECT_NEAR(mean, 0.0, 0.002);
  EXPECT_NEAR(sd, std::sqrt(expect_sd * expect_sd + 3.0 * 3.0 * 3.0 * 3.0 / (348.0 * 348.0) / 12.0), 0.15 * expect_sd);
  EXPECT_EQ(r.sensor_z(0.3, 1), 0.0);
  EXPECT_EQ(r.sensor_z(6.0, 1), 0.0);
}

TEST(Hallway, DeterministicForASeed) {
  HallwaySpec hall;
  hall.length_m = 10.0;
  const KinectModel sensor;
  const HallwayTrial a = make_trial("slow1", std::nullopt, hall, sensor, 42);
  const HallwayTrial b = make_trial("slow1", std::nullopt, hall, sensor, 42);
  const HallwayTrial c = make_trial("slow1", std::nullopt, hall, sensor, 43);
  const HallwayRenderer ra(a.hall, a.sensor, a.seed), rb(b.hall, b.sensor, b.seed), rc(c.hall, c.sensor, c.seed);
  const HallwayFrame fa = ra.render(a.gait, a.frame_time(17), 17);
  const HallwayFrame fb = rb.render(b.gait, b.frame_time(17), 17);
  const HallwayFrame fc = rc.render(c.gait, c.frame_time(17), 17);
  const std::size_t nc = std::size_t(640) * 480 * 3, nd = std::size_t(640) * 480;
  EXPECT_TRUE(std::equal(fa.color.data(), fa.color.data() + nc, fb.color.data()));
  EXPECT_TRUE(std::equal(fa.depth.data(), fa.depth.data() + nd, fb.depth.data()));
  EXPECT_TRUE(fa.T_world_camera.isApprox(fb.T_world_camera, 0.0));
  EXPECT_FALSE(std::equal(fa.color.data(), fa.color.data() + nc, fc.color.data()));
}

TEST(Hallway, TrialsOfTableOne) {
  EXPECT_EQ(*trial_speed("slow1"), 1.00);
  EXPECT_EQ(*trial_speed("slow2"), 1.08);
  EXPECT_EQ(*trial_speed("medium1"), 1.60);
  EXPECT_EQ(*trial_speed("medium2"), 1.65);
  EXPECT_EQ(*trial_speed("fast1"), 2.35);
  EXPECT_EQ(*trial_speed("fast2"), 2.37);
  EXPECT_EQ(*trial_speed("cart"), 0.65);
  EXPECT_FALSE(trial_speed("walk"));
  const HallwaySpec hall;
  const KinectModel sensor;
  const HallwayTrial slow = make_trial("slow1", std::nullopt, hall, sensor, 1);
  EXPECT_EQ(slow.frame_count(), 1320u);
  EXPECT_NEAR(slow.hall.featureless_begin(), 24.2, 1e-9);
  EXPECT_NEAR(slow.hall.featureless_end(), 31.2, 1e-9);
  const HallwayTrial cart = make_trial("cart", std::nullopt, hall, sensor, 1);
  EXPECT_FALSE(cart.gait.gait);
  EXPECT_EQ(cart.gait.roll(1.234), 0.0);
  // The camera looks back (-x) and up; the path goes down the hallway at the speed.
  const Pose T0 = slow.gait.camera_pose(0.0), T1 = slow.gait.camera_pose(10.0);
  EXPECT_NEAR(T1.translation().x() - T0.translation().x(), 10.0, 1e-9);
  const Eigen::Vector3d axis = cart.gait.camera_pose(3.0).linear().col(2);
  EXPECT_LT(axis.x(), -0.8);
  EXPECT_GT(axis.z(), 0.3);
  EXPECT_THROW(make_trial("walk", std::nullopt, hall, sensor, 1), InvalidArgument);
  EXPECT_THROW(make_trial("", -1.0, hall, sensor, 1), InvalidArgument);
}

}  // namespace
}  // namespace ifs::hallway
