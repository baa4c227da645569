// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// GICP's covariance sources: Segal et al.'s plane-to-plane form from the normals (the default)
// and the k-nearest-neighbour one.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/registration/icp.hpp>
#include <ifs/registration/point_cloud.hpp>
#include "test_util.hpp"

namespace ifs {
namespace {

using test::kPi;


// A noise-free depth image (float metres) of the plane z = z0 + a x in the camera frame.
Frame tilted_plane(double z0, double a) {
  const PinholeIntrinsics k = PinholeIntrinsics::from_fov(160, 120, 57.0 * kPi / 180.0, 43.0 * kPi / 180.0);
  FramePixels px;
  px.depth_m = Image<float>(k.width, k.height, 1);
  px.color = Image<std::uint8_t>(k.width, k.height, 3);
  float* depth = px.depth_m.data();
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u)  // x = rx z on the pixel's ray
      depth[std::size_t(v) * std::size_t(k.width) + std::size_t(u)] = float(z0 / (1.0 - a * k.back_project(u, v, 1.0).x()));
  return make_owning_frame(std::move(px), ColorOrder::kRGB, 1.0, k, 0, 0.0);
}

TEST(GicpCovariances, FromNormalsIsSegalsPlaneToPlaneForm) {
  PointCloud c;
  const double eps = 1e-3;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    c.points.emplace_back(g(rng), g(rng), 2.0 + g(rng));
    c.normals.push_back(Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
  }
  covariances_from_normals(c, eps);
  ASSERT_TRUE(c.has_covariances());
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector3d& n = c.normals[i];
    // R diag(eps, 1, 1) R^T with R's first column n, built explicitly.
    Eigen::Matrix3d R;
    const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    R << n, t1, t2;
    const Eigen::Matrix3d expected = R * Eigen::Vector3d(eps, 1.0, 1.0).asDiagonal() * R.transpose();
    EXPECT_LT((c.covariances[i] - expected).norm(), 1e-12) << i;
    EXPECT_LT((c.covariances[i] * n - eps * n).norm(), 1e-12) << i;
    EXPECT_LT((c.covariances[i] * t1 - t1).norm(), 1e-12) << i;
    // The residual's normal (what run_icp's RMSE uses) is the normal again, up to sign.
    EXPECT_GT(std::abs(detail::covariance_normal(c.covariances[i]).dot(n)), 1.0 - 1e-9) << i;
  }
}

TEST(GicpCovariances, FromNormalsHandlesDegenerateNormalsAndMissingOnes) {
  PointCloud c;
  c.points = {{0.0, 0.0, 1.0}, {0.1, 0.0, 1.0}, {0.0, 0.1, 1.0}};
  c.normals = {{0.0, 0.0, -2.0}, Eigen::Vector3d::Zero(), {std::nan(""), 0.0, 1.0}};
  covariances_from_normals(c, 0.01);
  ASSERT_TRUE(c.has_covariances());
  EXPECT_LT((c.covariances[0] - Eigen::Vector3d(1.0, 1.0, 0.01).asDiagonal().toDenseMatrix()).norm(), 1e-12);
  EXPECT_EQ(c.covariances[1], Eigen::Matrix3d::Identity());  // no direction: point-to-point
  EXPECT_EQ(c.covariances[2], Eigen::Matrix3d::Identity());
  PointCloud bare;
  bare.points = c.points;
  covariances_from_normals(bare);  // no normals: nothing to build from
  EXPECT_TRUE(bare.covariances.empty());
}

TEST(GicpCovariances, DefaultSourceIsTheOrganisedNormals) {
  const GeneralizedIcp est;
  EXPECT_EQ(est.settings.covariance_source, CovarianceSource::kNormals);
  const double a = 0.4;  // plane z = 1.5 + a x: normal along (a, 0, -1), facing the camera
  const Frame f = tilted_plane(1.5, a);
  const PointCloud c = est.make_cloud(f);
  ASSERT_GT(c.size(), 1000u);
  ASSERT_TRUE(c.has_normals());
  ASSERT_TRUE(c.has_covariances());
  const Eigen::Vector3d n_true = Eigen::Vector3d(a, 0.0, -1.0).normalized();
  PointCloud same = c;
  same.covariances.clear();
  covariances_from_normals(same, est.settings.covariance_epsilon);
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(c.covariances[i], same.covariances[i]) << i;
    EXPECT_LT((c.covariances[i] * n_true - est.settings.covariance_epsilon * n_true).norm(), 0.03) << i;
  }
  // Normals are computed for the covariances even where the cloud settings turn them off.
  GeneralizedIcp off;
  off.settings.cloud.normals = false;
  const PointCloud d = off.make_cloud(f);
  EXPECT_TRUE(d.has_normals());
  EXPECT_TRUE(d.has_covariances());
}

TEST(GicpCovariances, KnnSourceAndFallbackUseTheNeighbours) {
  const Frame f = tilted_plane(1.5, -0.3);
  GeneralizedIcp knn;
  knn.settings.covariance_source = CovarianceSource::kKnn;
  const PointCloud c = knn.make_cloud(f);
  ASSERT_TRUE(c.has_covariances());
  PointCloud expected = c;
  expected.covariances.clear();
  estimate_covariances(expected, knn.settings.covariance_neighbours, knn.settings.covariance_epsilon);
  ASSERT_EQ(expected.covariances.size(), c.size());
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_EQ(c.covariances[i], expected.covariances[i]) << i;
  // kNormals on a cloud without normals falls back to the neighbours.
  PointCloud bare;
  bare.points = c.points;
  GeneralizedIcp().prepare(bare);
  ASSERT_TRUE(bare.has_covariances());
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_EQ(bare.covariances[i], expected.covariances[i]) << i;
}

}  // namespace
}  // namespace ifs
