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
