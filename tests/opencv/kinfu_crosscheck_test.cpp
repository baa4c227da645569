// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Cross-check of ifs's TsdfVolume against OpenCV's packaged KinectFusion volume (cv::kinfu, the
// rgbd contrib module): the same 20 real 7-Scenes frames at their ground-truth poses, the same
// voxel and truncation, fused by both. OpenCV 4.6 extracts no mesh from its volume, but points
// on the zero crossing (fetchPointsNormals): they must lie on ifs's mesh, and ifs's mesh must
// lie on them. Not the implementation: a check that two independent TSDFs agree on real data.
//
// kinfu's conventions, as used here: depth is CV_32F divided by depthFactor (metres here, factor
// 1); cameraPose is camera-to-world (it integrates through cameraPose.inv() * volume pose);
// the volume's pose is the world pose of voxel (0, 0, 0), voxel (x, y, z) at pose * (x, y, z) *
// voxelSize; the intrinsics are the depth camera's (7-Scenes colour is not registered, depth
// alone is fused). kinfu's sdf runs along the ray, ifs's along the optical axis: equal on the
// surface, a little different inside the band.
#if __has_include(<opencv2/rgbd/volume.hpp>) && defined(IFS_TEST_HAVE_KINFU)

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/rgbd/volume.hpp>

#include <ifs/eval/mesh_distance.hpp>
#include <ifs/mapping/tsdf.hpp>
#include <ifs/opencv/folder_sources.hpp>
#include <ifs/registration/kdtree.hpp>

#include "test_data.hpp"

namespace ifs {
namespace {

/// The point of triangle (a, b, c) closest to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double den = 1.0 / (va + vb + vc);
  return a + ab * (vb * den) + ac * (vc * den);
}

/// Distance from each point to the mesh's surface: the nearest of the triangles around its 8
/// nearest vertices (exact where the nearest triangle touches one of them: at a 2 cm voxel, any
/// point within a voxel or so of the surface).
std::vector<double> point_to_mesh(const std::vector<Eigen::Vector3d>& pts, const std::vector<Eigen::Vector3d>& v,
                                  const TriangleMesh& m) {
  std::vector<std::vector<std::uint32_t>> around(v.size());
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
    for (std::uint32_t i : m.triangles[t]) around[i].push_back(t);
  const KdTree3 tree(v);
  std::vector<double> out;
  for (const auto& p : pts) {
    double best = std::numeric_limits<double>::infinity();
    for (int i : tree.knn(p, 8))
      for (std::uint32_t t : around[std::size_t(i)]) {
        const auto& tri = m.triangles[t];
        best = std::min(best, (p - closest_on_triangle(p, v[tri[0]], v[tri[1]], v[tri[2]])).norm());
      }
    out.push_back(best);
  }
  return out;
}

TEST(KinfuCrossCheck, KinfuPointsLieOnTheIfsMeshOfTheSameRealFrames) {
  // Every 10th of the first 200 frames (a 20-frame sweep of the kitchen) at the ground truth.
  auto src = open_7scenes(test::data("7scenes-seq").string());
  const Trajectory* gt = src->ground_truth();
  ASSERT_NE(gt, nullptr);
  std::vector<Frame> frames;
  std::vector<Pose> poses;
  for (std::size_t i = 0; i < 200; ++i) {
    std::optional<Frame> f = src->next();
    ASSERT_TRUE(f);
    if (i % 10) continue;
    ASSERT_LT(i, gt->size());
    ASSERT_NEAR((*gt)[i].timestamp_s, f->timestamp_s, 1e-9);
    poses.push_back((*gt)[i].T_world_camera);
    frames.push_back(std::move(*f));
  }
  ASSERT_EQ(frames.size(), 20u);

  TsdfSettings s;
  s.voxel_m = 0.02;
  s.truncation_m = 0.08;
  s.min_depth_m = 0.3;
  s.max_depth_m = 4.0;
  s.noise_weighting = false;  // kinfu's running average weighs every frame alike
  s.max_weight = 64.0f;
  s.integrate_color = false;
  s.allocation_stride = 1;
  TsdfVolume ifs_volume(s);
  for (std::size_t k = 0; k < frames.size(); ++k) ifs_volume.integrate(frames[k], poses[k]);
  const TriangleMesh mesh = ifs_volume.extract_mesh();
  ASSERT_GT(mesh.vertices.size(), 20000u);

  // kinfu's dense volume over ifs's mesh bounds plus the truncation band, its voxel (0, 0, 0) on
  // ifs's voxel grid (voxel centres at integer multiples of the voxel) so that both sample the
  // same points.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const auto& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const float voxel = float(s.voxel_m), margin = float(s.truncation_m) + 2.0f * voxel;
  cv::Vec3i resolution;
  cv::Matx44f volume_pose = cv::Matx44f::eye();
  for (int a = 0; a < 3; ++a) {
    const float origin = std::floor((lo[a] - margin) / voxel) * voxel;
    volume_pose(a, 3) = origin;
    resolution[a] = int(std::ceil((hi[a] + margin - origin) / voxel)) + 1;
  }
  ASSERT_LT(double(resolution[0]) * resolution[1] * resolution[2], 60e6);  // a kitchen corner, not more
  cv::Ptr<cv::kinfu::Volume> kinfu = cv::kinfu::makeVolume(cv::kinfu::VolumeType::TSDF, voxel, volume_pose,
                                                            /*raycastStepFactor*/ 0.25f, float(s.truncation_m),
                                                            /*maxWeight*/ 64, /*truncateThreshold*/ 0.0f, resolution);
  ASSERT_TRUE(kinfu);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Frame& f = frames[k];
    cv::Mat depth(f.depth.height(), f.depth.width(), CV_32F);
    for (int v = 0; v < depth.rows; ++v)
      for (int u = 0; u < depth.cols; ++u) {
        const float d = f.depth.at_m(u, v);
        depth.at<float>(v, u) = d >= s.min_depth_m && d <= s.max_depth_m ? d : 0.0f;
      }
    cv::Matx44f cam = cv::Matx44f::eye();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) cam(r, c) = float(poses[k].matrix()(r, c));
    const PinholeIntrinsics& K = f.intrinsics;
    kinfu->integrate(depth, /*depthFactor*/ 1.0f, cam, cv::kinfu::Intr(float(K.fx), float(K.fy), float(K.cx), float(K.cy)),
                     int(k));
  }
  cv::Mat points, normals;
  kinfu->fetchPointsNormals(points, normals);
  ASSERT_GT(points.total(), 20000u);
  std::vector<Eigen::Vector3d> kp;
  const cv::Mat p = points.reshape(1, int(points.total()));
  ASSERT_GE(p.cols, 3);
  ASSERT_EQ(p.type(), CV_32F);
  for (int i = 0; i < p.rows; ++i) kp.emplace_back(p.at<float>(i, 0), p.at<float>(i, 1), p.at<float>(i, 2));
  std::vector<Eigen::Vector3d> iv;
  for (const auto& v : mesh.vertices) iv.push_back(v.cast<double>());

  const DistanceStats to_surface = distance_stats(point_to_mesh(kp, iv, mesh));
  const ChamferResult r = chamfer_distance(kp, iv, "kinfu points", "ifs mesh");
  std::vector<double> ifs_to_kinfu = nearest_distances(iv, kp);
  const double near_share =
      double(std::count_if(ifs_to_kinfu.begin(), ifs_to_kinfu.end(), [&](double d) { return d <= s.voxel_m; })) /
      double(ifs_to_kinfu.size());
  std::printf("[ kinfu    ] %zu kinfu points, %zu ifs vertices; kinfu points to ifs triangles: median %.2f mm, p90 "
              "%.2f mm; to ifs vertices: median %.2f mm, p90 %.2f mm; ifs vertices to kinfu points: median %.2f mm, "
              "%.1f %% within a voxel\n",
              kp.size(), iv.size(), to_surface.median * 1e3, to_surface.p90 * 1e3, r.a_to_b.median * 1e3,
              r.a_to_b.p90 * 1e3, r.b_to_a.median * 1e3, 100.0 * near_share);
  // Measured (2 cm voxels): kinfu points to ifs's triangles median 9.3 mm, p90 15.7 mm; to ifs's
  // vertices median 14.4 mm, p90 17.4 mm; 94.9% of ifs's vertices within a voxel of a kinfu point;
  // 45.6k points vs 48.4k vertices. The two surfaces agree to about half a voxel, not exactly:
  // kinfu takes the nearest pixel's depth and the distance along the ray, ifs interpolates inverse
  // depth and takes the distance along the optical axis, and kinfu reports its crossings from
  // voxel centres at (x + 0.5) voxel (moving its volume by half a voxel does not make the gap
  // vanish: 8.9 mm; this test does not settle which convention causes it). A wrong pose convention,
  // depth factor or intrinsics puts them decimetres apart.
  EXPECT_LT(to_surface.median, 0.75 * s.voxel_m);  // kinfu's surface on ifs's
  EXPECT_LT(to_surface.p90, 1.0 * s.voxel_m);
  EXPECT_LT(r.a_to_b.median, 1.0 * s.voxel_m);  // the brief's check: kinfu points near ifs vertices
  EXPECT_GT(near_share, 0.85);                  // and ifs's surface where kinfu's is
  // The same amount of surface: neither misses a part the other has.
  EXPECT_GT(double(kp.size()), 0.5 * double(iv.size()));
  EXPECT_LT(double(kp.size()), 2.0 * double(iv.size()));
}

}  // namespace
}  // namespace ifs

#endif
