// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The shared rule of a model's TSDF settings (mapping/mesh_settings.hpp), on known depths.
#include <ifs/mapping/mesh_settings.hpp>  // first: the header is self-contained

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

namespace ifs {
namespace {

TEST(MeshSettings, PercentilesOfTheDepthSamplesThenTheDepthRangeRule) {
  std::vector<float> z;
  for (int i = 0; i < 1000; ++i) z.push_back(0.5f + 4.0f * float(i) / 999.0f);
  std::reverse(z.begin(), z.end());  // order does not matter
  const auto [lo, hi] = depth_range_of(z);
  std::vector<float> sorted = z;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(lo, sorted[20]);
  EXPECT_EQ(hi, sorted[980]);
  const TsdfSettings rule = TsdfSettings::for_depth_range(lo, hi);
  const TsdfSettings s = mesh_tsdf_settings(z);  // min voxel 0.02 (ifs run's default)
  EXPECT_DOUBLE_EQ(s.voxel_m, std::max(rule.voxel_m, 0.02));
  EXPECT_DOUBLE_EQ(s.voxel_m, 0.02);  // Kinect range: the rule's ~1 cm, raised to the floor
  EXPECT_DOUBLE_EQ(s.truncation_m, std::max(rule.truncation_m, 4.0 * s.voxel_m));
  EXPECT_DOUBLE_EQ(s.min_depth_m, lo);
  EXPECT_DOUBLE_EQ(s.max_depth_m, hi);
  // A smaller floor lets the rule's voxel through; given values win.
  EXPECT_DOUBLE_EQ(mesh_tsdf_settings(z, 0.0, 0.0, 0.005).voxel_m, rule.voxel_m);
  const TsdfSettings given = mesh_tsdf_settings(z, 0.03, 0.05);
  EXPECT_DOUBLE_EQ(given.voxel_m, 0.03);
  EXPECT_DOUBLE_EQ(given.truncation_m, 0.05);
  EXPECT_THROW(mesh_tsdf_settings(z, 0.03, 0.02), InvalidArgument);  // truncation below the voxel
}

TEST(MeshSettings, FewSamplesFallBackToTheRoomScaleRange) {
  const std::vector<float> few(49, 1.0f);
  EXPECT_EQ(depth_range_of(few), std::make_pair(0.3, 4.0));
  const TsdfSettings s = mesh_tsdf_settings({});
  EXPECT_DOUBLE_EQ(s.min_depth_m, 0.3);
  EXPECT_DOUBLE_EQ(s.max_depth_m, 4.0);
}

}  // namespace
}  // namespace ifs

namespace ifs {
namespace {

// A 641x481 frame (odd sizes: the last row and column are kept) whose depth and colour encode
// their pixel position, with an unregistered colour camera.
Frame position_frame() {
  FramePixels px;
  px.color = Image<std::uint8_t>(641, 481, 3);
  px.depth_raw = Image<std::uint16_t>(641, 481, 1);
  for (int v = 0; v < 481; ++v)
    for (int u = 0; u < 641; ++u) {
      px.depth_raw(u, v) = std::uint16_t(1000 + u + 641 * (v % 50));
      for (int c = 0; c < 3; ++c) px.color(u, v, c) = std::uint8_t((u + 7 * v + 50 * c) % 251);
    }
  PinholeIntrinsics k;
  k.fx = 585, k.fy = 587, k.cx = 320.25, k.cy = 240.75, k.width = 641, k.height = 481;
  Frame f = make_owning_frame(std::move(px), ColorOrder::kBGR, 0.001, k, 17, 1.25);
  f.color_intrinsics = k;
  f.color_intrinsics.fx = 525;
  return f;
}

TEST(ModelFrame, KeepsEveryKthPixelWithIntrinsicsThatSeeTheSameRays) {
  const Frame f = position_frame();
  const Frame m = model_frame(f, 2);
  EXPECT_EQ(m.index, 17u);
  EXPECT_EQ(m.timestamp_s, 1.25);
  EXPECT_EQ(m.color_order, ColorOrder::kBGR);
  ASSERT_TRUE(m.owning());
  ASSERT_EQ(m.depth.width(), 321);
  ASSERT_EQ(m.depth.height(), 241);
  ASSERT_EQ(m.color.width, 321);
  ASSERT_EQ(m.color.height, 241);
  EXPECT_EQ(m.intrinsics.width, 321);
  EXPECT_EQ(m.intrinsics.height, 241);
  for (int v = 0; v < 241; v += 7)
    for (int u = 0; u < 321; u += 5) {
      ASSERT_EQ(m.depth.raw(u, v), f.depth.raw(2 * u, 2 * v)) << u << "," << v;
      for (int c = 0; c < 3; ++c) ASSERT_EQ(m.color(u, v, c), f.color(2 * u, 2 * v, c));
      // Pixel (u, v) of the model frame and (2u, 2v) of the frame are the same ray.
      const Eigen::Vector3d a = m.intrinsics.back_project(u, v, 1.0), b = f.intrinsics.back_project(2 * u, 2 * v, 1.0);
      ASSERT_NEAR((a - b).norm(), 0.0, 1e-12);
      const Eigen::Vector3d ca = m.color_intrinsics.back_project(u, v, 1.0);
      const Eigen::Vector3d cb = f.color_intrinsics.back_project(2 * u, 2 * v, 1.0);
      ASSERT_NEAR((ca - cb).norm(), 0.0, 1e-12);
    }
  EXPECT_FALSE(m.color_registered());
  EXPECT_EQ(model_frame(f, 1).depth.raw.data, f.depth.raw.data);  // step 1: the frame itself
  EXPECT_THROW(model_frame(f, 0), InvalidArgument);
}

}  // namespace
}  // namespace ifs
