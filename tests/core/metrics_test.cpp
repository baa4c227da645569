// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <ifs/eval/coverage.hpp>
#include <ifs/eval/metrics.hpp>
#include <ifs/eval/waypoints.hpp>
#include <ifs/io/redwood_log.hpp>
#include <ifs/io/tum_io.hpp>

#include "test_data.hpp"

namespace {

using ifs::AlignMode;
using ifs::Association;
using ifs::DeltaUnit;
using ifs::Pose;
using ifs::Trajectory;

Pose pose(const Eigen::Vector3d& t, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

Eigen::Matrix3d rot(double angle_rad, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
}

/// A helix with varying orientation, n poses at 30 Hz.
Trajectory helix(std::size_t n, double t0 = 0.0) {
  Trajectory t;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = double(k) / 30.0;
    t.push_back(t0 + s, pose({std::cos(s), std::sin(s), 0.2 * s}, rot(0.3 * s, {0.2, 0.3, 1.0})));
  }
  return t;
}

Trajectory transformed(const Trajectory& in, const Pose& T, double scale = 1.0) {
  Trajectory out;
  for (const auto& p : in) {
    Pose P = T * p.T_world_camera;
    P.translation() = scale * (T.linear() * p.T_world_camera.translation()) + T.translation();
    out.push_back(p.timestamp_s, P);
  }
  return out;
}

ifs::EvalOptions opts(AlignMode m, Association a = Association::kTum) {
  ifs::EvalOptions o;
  o.align = m;
  o.association = a;
  return o;
}

// ---- independent reference: brute-force association, Horn (1987) quaternion alignment ---

/// All candidate pairs below max_diff, greedily by difference, one-to-one (TUM associate.py),
/// computed by brute force over all pairs.
std::vector<std::pair<std::size_t, std::size_t>> brute_tum(const Trajectory& a, const Trajectory& b, double max_diff) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> c;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      const double d = std::abs(a[i].timestamp_s - b[j].timestamp_s);
      if (d < max_diff) c.emplace_back(d, i, j);
    }
  std::sort(c.begin(), c.end());
  std::vector<char> ua(a.size(), 0), ub(b.size(), 0);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const auto& [d, i, j] : c)
    if (!ua[i] && !ub[j]) ua[i] = ub[j] = 1, out.emplace_back(i, j);
  std::sort(out.begin(), out.end());
  return out;
}

/// evo: each stamp of the shorter trajectory to the first minimum of |difference| over the
/// longer one, kept when <= max_diff. Brute force.
std::vector<std::pair<std::size_t, std::size_t>> brute_nearest(const Trajectory& gt, const Trajectory& est,
                                                               double max_diff) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  const bool est_longer = est.size() > gt.size();
  const Trajectory& s = est_longer ? gt : est;
  const Trajectory& l = est_longer ? est : gt;
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::size_t best = 0;
    for (std::size_t j = 1; j < l.size(); ++j)
      if (std::abs(l[j].timestamp_s - s[i].timestamp_s) < std::abs(l[best].timestamp_s - s[i].timestamp_s)) best = j;
    if (std::abs(l[best].timestamp_s - s[i].timestamp_s) <= max_diff)
      out.emplace_back(est_longer ? i : best, est_longer ? best : i);
  }
  return out;
}

/// Horn's closed-form absolute orientation with unit quaternions; returns the RMSE of the
/// aligned estimate positions.
double horn_rmse(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& gt) {
  Eigen::Vector3d ce = Eigen::Vector3d::Zero(), cg = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < est.size(); ++k) ce += est[k], cg += gt[k];
  ce /= double(est.size());
  cg /= double(gt.size());
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();  // S(a, b) = sum est'_a gt'_b
  for (std::size_t k = 0; k < est.size(); ++k) S += (est[k] - ce) * (gt[k] - cg).transpose();
  const double xx = S(0, 0), xy = S(0, 1), xz = S(0, 2), yx = S(1, 0), yy = S(1, 1), yz = S(1, 2), zx = S(2, 0),
               zy = S(2, 1), zz = S(2, 2);
  Eigen::Matrix4d N;
  N << xx + yy + zz, yz - zy, zx - xz, xy - yx,  //
      yz - zy, xx - yy - zz, xy + yx, zx + xz,   //
      zx - xz, xy + yx, -xx + yy - zz, yz + zy,  //
      xy - yx, zx + xz, yz + zy, -xx - yy + zz;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(N);
  const Eigen::Vector4d q = es.eigenvectors().col(3);  // largest eigenvalue
  const Eigen::Matrix3d R = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
  const Eigen::Vector3d t = cg - R * ce;
  double sse = 0.0;
  for (std::size_t k = 0; k < est.size(); ++k) sse += (R * est[k] + t - gt[k]).squaredNorm();
  return std::sqrt(sse / double(est.size()));
}

double reference_rmse(const Trajectory& gt, const Trajectory& est,
                      const std::vector<std::pair<std::size_t, std::size_t>>& pairs) {
  std::vector<Eigen::Vector3d> g, e;
  for (const auto& [i, j] : pairs)
    g.push_back(gt[i].T_world_camera.translation()), e.push_back(est[j].T_world_camera.translation());
  return horn_rmse(e, g);
}

// ---- the real reference pair: TUM fr1/xyz ground truth and RGBD-SLAM's estimate --------------

struct Fr1Xyz : ::testing::Test {
  Trajectory gt = ifs::read_tum(ifs::test::data("tum-trajectories/freiburg1_xyz-groundtruth.txt").string());
  Trajectory est = ifs::read_tum(ifs::test::data("tum-trajectories/freiburg1_xyz-rgbdslam.txt").string());
};

TEST_F(Fr1Xyz, TumAssociationApeMatchesEvaluateAte) {
  const auto r = ifs::absolute_pose_error(gt, est, opts(AlignMode::kSE3, Association::kTum));
  const auto pairs = brute_tum(gt, est, 0.02);
  EXPECT_EQ(r.data.pairs, pairs);
  EXPECT_EQ(r.translation.pairs, 786u);
  EXPECT_NEAR(r.translation.rmse, reference_rmse(gt, est, pairs), 1e-9);
  // 0.013473 m: TUM evaluate_ate.py's definition (associate max_difference 0.02, offset 0,
  // Horn/SVD alignment of the estimate onto the associated GT positions) recomputed with numpy
  // (/usr/bin/python3, an independent script outside the repo): rmse 0.0134734678, 786 pairs.
  EXPECT_NEAR(r.translation.rmse, 0.013473, 0.5e-6);
  // The same script's mean and median: 0.0120294764, 0.0111757511.
  EXPECT_NEAR(r.translation.mean, 0.012029, 0.5e-6);
  EXPECT_NEAR(r.translation.median, 0.011176, 0.5e-6);
}

TEST_F(Fr1Xyz, NearestAssociationApeMatchesEvo) {
  const auto r = ifs::absolute_pose_error(gt, est, opts(AlignMode::kSE3, Association::kNearest));
  const auto pairs = brute_nearest(gt, est, 0.01);
  std::vector<std::pair<std::size_t, std::size_t>> sorted = pairs;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(r.data.pairs, sorted);
  EXPECT_EQ(r.translation.pairs, 785u);
  EXPECT_NEAR(r.translation.rmse, reference_rmse(gt, est, pairs), 1e-9);
  // evo's rule (sync.associate_trajectories, max_diff 0.01, then SE(3) Umeyama) recomputed with
  // numpy outside the repo: rmse 0.0134700888, 785 pairs.
  EXPECT_NEAR(r.translation.rmse, 0.013470, 0.5e-6);
}

TEST_F(Fr1Xyz, RpeOneSecondMatchesEvaluateRpe) {
  // Brute-force TUM evaluate_rpe --fixed_delta --delta 1 --delta_unit s: over all estimate
  // poses, j = argmin |t_j - (t_i + 1)| (dropped when j is the last), ground truth = the nearest
  // stamp, kept within 2 x the median ground-truth interval.
  std::vector<double> gaps;
  for (std::size_t k = 1; k < gt.size(); ++k) gaps.push_back(gt[k].timestamp_s - gt[k - 1].timestamp_s);
  std::nth_element(gaps.begin(), gaps.begin() + std::ptrdiff_t(gaps.size() / 2), gaps.end());
  const double max_gt = 2.0 * gaps[gaps.size() / 2];
  auto argmin = [](const Trajectory& t, double x) {
    std::size_t b = 0;
    for (std::size_t k = 1; k < t.size(); ++k)
      if (std::abs(t[k].timestamp_s - x) < std::abs(t[b].timestamp_s - x)) b = k;
    return b;
  };
  std::vector<double> err;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const std::size_t j = argmin(est, est[i].timestamp_s + 1.0);
    if (j == est.size() - 1) continue;
    const std::size_t g0 = argmin(gt, est[i].timestamp_s), g1 = argmin(gt, est[j].timestamp_s);
    if (std::abs(gt[g0].timestamp_s - est[i].timestamp_s) > max_gt ||
        std::abs(gt[g1].timestamp_s - est[j].timestamp_s) > max_gt)
      continue;
    const Pose E = (gt[g0].T_world_camera.inverse() * gt[g1].T_world_camera).inverse() *
                   (est[i].T_world_camera.inverse() * est[j].T_world_camera);
    err.push_back(E.translation().norm());
  }
  double sse = 0.0;
  for (double e : err) sse += e * e;
  const double expect_rmse = std::sqrt(sse / double(err.size()));

  ifs::RpeOptions o;
  o.delta = 1.0;
  o.unit = DeltaUnit::kSeconds;
  o.association = Association::kNearest;
  o.max_diff_s = max_gt;
  const auto r = ifs::relative_pose_error(gt, est, o);
  EXPECT_EQ(r.translation.pairs, err.size());
  EXPECT_NEAR(r.translation.rmse, expect_rmse, 1e-9);
  // numpy re-computation of evaluate_rpe's definition (outside the repo): 753 pairs, rmse
  // 0.0215537804 m/s, rotation rmse 0.9344804594 deg.
  EXPECT_EQ(r.translation.pairs, 753u);
  EXPECT_NEAR(r.translation.rmse, 0.021554, 0.5e-6);
  EXPECT_NEAR(r.rotation_deg.rmse, 0.93448, 0.5e-5);
  // The default TUM association gives the same ground-truth poses here.
  o.association = Association::kTum;
  o.max_diff_s = -1.0;
  EXPECT_NEAR(ifs::relative_pose_error(gt, est, o).translation.rmse, 0.021554, 0.5e-6);
}

TEST_F(Fr1Xyz, OffsetShiftsTheAssociation) {
  auto o = opts(AlignMode::kSE3);
  o.offset_s = 0.5;  // a wrong offset: fewer pairs are not the point, a worse fit is
  const auto r = ifs::absolute_pose_error(gt, est, o);
  Trajectory shifted;
  for (const auto& p : est) shifted.push_back(p.timestamp_s + 0.5, p.T_world_camera);
  const auto pairs = brute_tum(gt, shifted, 0.02);
  EXPECT_EQ(r.data.pairs, pairs);
  EXPECT_NEAR(r.translation.rmse, reference_rmse(gt, shifted, pairs), 1e-9);
  EXPECT_GT(r.translation.rmse, 0.03);
}

// ---- known answers on exact synthetic trajectories ----------------------------------------

TEST(Ape, RigidOffsetVanishesAfterSe3Alignment) {
  const Trajectory gt = helix(300);
  const Pose T = pose({0.5, -1.0, 2.0}, rot(0.7, {1, 2, 3}));
  const auto r = ifs::absolute_pose_error(gt, transformed(gt, T), opts(AlignMode::kSE3));
  EXPECT_EQ(r.translation.pairs, 300u);
  EXPECT_LT(r.translation.rmse, 1e-9);
  EXPECT_LT(r.rotation_deg.max, 1e-4);
  EXPECT_TRUE(r.data.alignment.R.isApprox(T.linear().transpose(), 1e-9));
}

TEST(Ape, PureOffsetWithoutAlignmentIsTheOffsetNorm) {
  const Trajectory gt = helix(300);
  const Eigen::Vector3d d(0.3, -0.4, 1.2);  // norm 1.3
  const auto est = transformed(gt, pose(d));
  const auto r = ifs::absolute_pose_error(gt, est, opts(AlignMode::kNone));
  EXPECT_NEAR(r.translation.rmse, 1.3, 1e-12);
  EXPECT_NEAR(r.translation.min, 1.3, 1e-12);
  EXPECT_NEAR(r.translation.max, 1.3, 1e-12);
  EXPECT_NEAR(r.translation.sse, 300 * 1.69, 1e-9);
  EXPECT_NEAR(ifs::absolute_pose_error(gt, est, opts(AlignMode::kSE3)).translation.rmse, 0.0, 1e-9);
}

TEST(Ape, RotationErrorInDegrees) {
  const Trajectory gt = helix(100);
  Trajectory est;
  for (const auto& p : gt) {
    Pose P = p.T_world_camera;
    P.linear() = P.linear() * rot(5.0 / ifs::detail::kDegPerRad, {0, 1, 0});  // camera-frame 5 deg
    est.push_back(p.timestamp_s, P);
  }
  const auto r = ifs::absolute_pose_error(gt, est, opts(AlignMode::kNone));
  EXPECT_NEAR(r.rotation_deg.mean, 5.0, 1e-6);
  EXPECT_NEAR(r.rotation_deg.rmse, 5.0, 1e-6);
  EXPECT_NEAR(r.translation.rmse, 0.0, 1e-12);
}

TEST(Ape, Sim3RecoversScaleSe3DoesNot) {
  const Trajectory gt = helix(300);
  const Pose T = pose({1.0, 2.0, -0.5}, rot(-0.4, {0, 1, 1}));
  const auto est = transformed(gt, T, 0.25);
  const auto sim = ifs::absolute_pose_error(gt, est, opts(AlignMode::kSim3));
  EXPECT_NEAR(sim.data.alignment.scale, 4.0, 1e-9);
  EXPECT_LT(sim.translation.rmse, 1e-9);
  const auto se3 = ifs::absolute_pose_error(gt, est, opts(AlignMode::kSE3));
  EXPECT_DOUBLE_EQ(se3.data.alignment.scale, 1.0);
  EXPECT_GT(se3.translation.rmse, 0.3);
}

TEST(Ape, GaussianNoiseGivesSigmaSqrt3) {
  const Trajectory gt = helix(3000);
  std::mt19937 rng(12345);
  std::normal_distribution<double> n(0.0, 0.01);
  Trajectory est;
  for (const auto& p : gt) {
    Pose P = p.T_world_camera;
    P.translation() += Eigen::Vector3d(n(rng), n(rng), n(rng));
    est.push_back(p.timestamp_s, P);
  }
  const auto r = ifs::absolute_pose_error(gt, est, opts(AlignMode::kSE3));
  EXPECT_NEAR(r.translation.rmse, 0.01 * std::sqrt(3.0), 0.01 * std::sqrt(3.0) * 0.04);
}

TEST(Ape, AlignOriginMatchesFirstPose) {
  const Trajectory gt = helix(200);
  const Pose T = pose({0.5, 0.5, 0.5}, rot(1.0, {0, 0, 1}));
  const auto r = ifs::absolute_pose_error(gt, transformed(gt, T), opts(AlignMode::kOrigin));
  EXPECT_LT(r.translation.max, 1e-9);
  // The origin alignment uses the first pair only: a perturbed first pose spoils the rest.
  Trajectory est = transformed(gt, T);
  est[0].T_world_camera.translation() += Eigen::Vector3d(0.1, 0, 0);
  const auto r2 = ifs::absolute_pose_error(gt, est, opts(AlignMode::kOrigin));
  EXPECT_NEAR(r2.translation.max, 0.1, 1e-9);
  EXPECT_NEAR(r2.translation.min, 0.0, 1e-9);  // the first pair itself
}

TEST(Ape, MirroredEstimateGetsAProperRotation) {
  const Trajectory gt = helix(200);
  Trajectory est;
  for (const auto& p : gt) {
    Pose P = p.T_world_camera;
    P.translation().x() *= -1.0;
    est.push_back(p.timestamp_s, P);
  }
  const auto r = ifs::absolute_pose_error(gt, est, opts(AlignMode::kSE3));
  EXPECT_NEAR(r.data.alignment.R.determinant(), 1.0, 1e-9);
  EXPECT_GT(r.translation.rmse, 0.1);  // a reflection cannot be aligned away
}

TEST(Ape, BadInputThrowsNamingTheEstimate) {
  const Trajectory gt = helix(100);
  auto o = opts(AlignMode::kSE3);
  o.est_name = "est.txt";
  try {
    ifs::absolute_pose_error(gt, helix(100, 1000.0), o);
    FAIL() << "no pairs must throw";
  } catch (const ifs::InputError& e) {
    EXPECT_EQ(e.path(), "est.txt");
    EXPECT_NE(std::string(e.what()).find("no pose associates"), std::string::npos);
  }
  Trajectory two;
  two.push_back(gt[0]);
  two.push_back(gt[1]);
  try {
    ifs::absolute_pose_error(gt, two, o);
    FAIL() << "2 pairs must throw";
  } catch (const ifs::InputError& e) {
    EXPECT_EQ(e.path(), "est.txt");
    EXPECT_NE(std::string(e.what()).find("at least 3"), std::string::npos);
  }
  o.align = AlignMode::kNone;
  EXPECT_EQ(ifs::absolute_pose_error(gt, two, o).translation.pairs, 2u);
}

// ---- association rules ----------------------------------------------------------------

Trajectory stamps(std::initializer_list<double> ts) {
  Trajectory t;
  for (double s : ts) t.push_back(s, Pose::Identity());
  return t;
}

TEST(Association, NearestIsNotOneToOneAndWalksTheShorter) {
  const Trajectory gt = stamps({0.0, 0.1, 0.2});
  const Trajectory est = stamps({0.098, 0.104});  // shorter: both take gt 0.1
  const auto p = ifs::associate_nearest(gt, est, 0.01);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0], std::make_pair(std::size_t(1), std::size_t(0)));
  EXPECT_EQ(p[1], std::make_pair(std::size_t(1), std::size_t(1)));
  // TUM's rule is one-to-one: only the closer one (0.098) pairs with 0.1.
  const auto t = ifs::associate_tum(gt, est, 0.02);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0], std::make_pair(std::size_t(1), std::size_t(0)));
}

TEST(Association, NearestBoundaryIsInclusiveAndTieTakesTheEarlier) {
  const Trajectory gt = stamps({0.0, 0.5, 1.0, 1.5});
  const Trajectory est = stamps({0.25, 1.0 + 0.0078125});  // 0.25 is halfway: earlier (0.0) wins
  const auto p = ifs::associate_nearest(gt, est, 0.25);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].first, 0u);
  EXPECT_EQ(p[1].first, 2u);
  EXPECT_EQ(ifs::associate_nearest(gt, est, 0.0078125).size(), 1u);  // exactly max_diff is kept
  EXPECT_EQ(ifs::associate_nearest(gt, est, 0.0078).size(), 0u);
}

TEST(Association, NearestMatchesBruteForceWithOffsetAndEqualSizes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 0.03);
  for (int rep = 0; rep < 20; ++rep) {
    Trajectory a, b;
    double ta = 0, tb = 0;
    for (int k = 0; k < 60; ++k) a.push_back(ta += u(rng), Pose::Identity());
    for (int k = 0; k < 60 + (rep % 3) * 10 - 10; ++k) b.push_back(tb += u(rng), Pose::Identity());
    Trajectory b_shifted;
    for (const auto& p : b) b_shifted.push_back(p.timestamp_s + 0.004, p.T_world_camera);
    auto expect = brute_nearest(a, b_shifted, 0.01);
    std::sort(expect.begin(), expect.end());
    EXPECT_EQ(ifs::associate_nearest(a, b, 0.01, 0.004), expect) << rep;
  }
}

// ---- RPE ----------------------------------------------------------------------------

/// Estimate with a constant translational drift d per frame (world frame) and a rotational
/// drift of w rad per frame (about world z), on a ground truth with identity orientations.
struct Drift {
  Trajectory gt, est;
  Drift(std::size_t n, const Eigen::Vector3d& d, double w) {
    for (std::size_t k = 0; k < n; ++k) {
      const double s = double(k) / 30.0;
      const Eigen::Vector3d p(std::cos(s), std::sin(s), 0.1 * s);
      gt.push_back(s, pose(p));
      est.push_back(s, pose(p + double(k) * d, rot(double(k) * w, {0, 0, 1})));
    }
  }
};

ifs::RpeOptions rpe_opts(double delta, DeltaUnit unit, AlignMode m = AlignMode::kNone) {
  ifs::RpeOptions o;
  o.delta = delta;
  o.unit = unit;
  o.align = m;
  return o;
}

TEST(Rpe, ConstantTranslationDriftPerDelta) {
  const Drift dr(200, {0.003, -0.004, 0.0}, 0.0);  // 5 mm per frame
  for (const AlignMode m : {AlignMode::kNone, AlignMode::kSE3}) {
    const auto r1 = ifs::relative_pose_error(dr.gt, dr.est, rpe_opts(1, DeltaUnit::kFrames, m));
    EXPECT_EQ(r1.translation.pairs, 199u);
    EXPECT_NEAR(r1.translation.rmse, 0.005, 1e-9);
    EXPECT_NEAR(r1.translation.max, 0.005, 1e-9);
    const auto r5 = ifs::relative_pose_error(dr.gt, dr.est, rpe_opts(5, DeltaUnit::kFrames, m));
    EXPECT_EQ(r5.translation.pairs, 195u);
    EXPECT_NEAR(r5.translation.mean, 0.025, 1e-9);
  }
  // Seconds (30 Hz): delta 1 s = 30 frames, so 0.15 m/s; TUM's rule drops pairs ending on the
  // last index: starts 0..168 end on 30..198.
  const auto rs = ifs::relative_pose_error(dr.gt, dr.est, rpe_opts(1.0, DeltaUnit::kSeconds));
  EXPECT_EQ(rs.translation.pairs, 169u);
  EXPECT_NEAR(rs.translation.rmse, 0.15, 1e-9);
  EXPECT_NEAR(rs.translation.min, 0.15, 1e-9);
}

TEST(Rpe, ConstantRotationDriftPerDelta) {
  const double w = 0.2 / ifs::detail::kDegPerRad;  // 0.2 deg per frame
  const Drift dr(100, Eigen::Vector3d::Zero(), w);
  const auto r = ifs::relative_pose_error(dr.gt, dr.est, rpe_opts(3, DeltaUnit::kFrames));
  EXPECT_NEAR(r.rotation_deg.rmse, 0.6, 1e-6);
  EXPECT_NEAR(r.rotation_deg.min, 0.6, 1e-6);
}

TEST(Rpe, MetresPairsReachTheDistance) {
  // Straight line, 1 cm per frame, drift 1 mm per frame: 10 cm pairs are 10 frames apart.
  Trajectory gt, est;
  for (int k = 0; k < 101; ++k) {
    gt.push_back(k / 30.0, pose({0.01 * k, 0, 0}));
    est.push_back(k / 30.0, pose({0.01 * k, 0.001 * k, 0}));
  }
  const auto r = ifs::relative_pose_error(gt, est, rpe_opts(0.0999999, DeltaUnit::kMetres));
  EXPECT_EQ(r.translation.pairs, 91u);
  for (const auto& [i, j] : r.index_pairs) EXPECT_EQ(j - i, 10u);
  EXPECT_NEAR(r.translation.rmse, 0.01, 1e-9);
}

TEST(Rpe, DegreesPairsReachTheAngle) {
  Trajectory gt, est;
  for (int k = 0; k < 50; ++k) {
    gt.push_back(k / 30.0, pose({0.0, 0, 0}, rot(k * 1.0 / ifs::detail::kDegPerRad, {1, 0, 0})));
    est.push_back(k / 30.0, pose({0.002 * k, 0, 0}, rot(k * 1.0 / ifs::detail::kDegPerRad, {1, 0, 0})));
  }
  const auto r = ifs::relative_pose_error(gt, est, rpe_opts(4.9999, DeltaUnit::kDegrees));
  EXPECT_EQ(r.translation.pairs, 45u);
  for (const auto& [i, j] : r.index_pairs) EXPECT_EQ(j - i, 5u);
  EXPECT_NEAR(r.translation.rmse, 0.01, 1e-9);
}

TEST(Rpe, ScaleMattersOnlyThroughSim3) {
  const Trajectory gt = helix(200);
  const auto est = transformed(gt, pose({1, 0, 0}, rot(0.3, {1, 0, 0})), 2.0);
  EXPECT_LT(ifs::relative_pose_error(gt, est, rpe_opts(1, DeltaUnit::kFrames, AlignMode::kSim3)).translation.max,
            1e-9);
  EXPECT_GT(ifs::relative_pose_error(gt, est, rpe_opts(1, DeltaUnit::kFrames, AlignMode::kSE3)).translation.min,
            0.01);
}

TEST(Rpe, TooLargeDeltaThrows) {
  const Drift dr(20, {0.001, 0, 0}, 0.0);
  EXPECT_THROW(ifs::relative_pose_error(dr.gt, dr.est, rpe_opts(25, DeltaUnit::kFrames)), ifs::InputError);
  EXPECT_THROW(ifs::relative_pose_error(dr.gt, dr.est, rpe_opts(0, DeltaUnit::kFrames)), ifs::InvalidArgument);
}

// ---- waypoints --------------------------------------------------------------------------

TEST(Waypoints, AlignedErrorAtKnownFrames) {
  const Trajectory gt = helix(300);
  const Pose T = pose({2, 0, 0}, rot(0.5, {0, 0, 1}));
  const Trajectory est = transformed(gt, T);
  std::vector<ifs::Waypoint> wp;
  for (long f : {0L, 50L, 120L, 200L, 299L, 400L}) {
    const double s = double(f) / 30.0;
    wp.push_back({f, {std::cos(s), std::sin(s), 0.2 * s}});
  }
  wp[2].position.z() += 0.05;  // one waypoint 5 cm off
  const auto r = ifs::waypoint_error(wp, est, 30.0, AlignMode::kSE3);
  EXPECT_EQ(r.matched.size(), 5u);
  EXPECT_EQ(r.unmatched, 1u);  // frame 400 is past the estimate
  EXPECT_GT(r.translation.max, 0.03);
  EXPECT_LT(r.translation.max, 0.05);
  wp[2].position.z() -= 0.05;
  EXPECT_LT(ifs::waypoint_error(wp, est, 30.0, AlignMode::kSE3).translation.max, 1e-9);
  EXPECT_GT(ifs::waypoint_error(wp, est, 30.0, AlignMode::kNone).translation.min, 1.0);
  EXPECT_THROW(ifs::waypoint_error({{1000, {0, 0, 0}}}, est, 30.0), ifs::InputError);
}

// ---- Redwood .log -------------------------------------------------------------------------

TEST(RedwoodLog, ReadsPosesAndStampsByIndex) {
  std::istringstream in(
      "0 0 1\n1 0 0 0.5\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"
      "1 1 2\n0 -1 0 1\n1 0 0 2\n0 0 1 3\n0 0 0 1\n");
  const Trajectory t = ifs::read_redwood_log(in, "x.log", 10.0);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[1].timestamp_s, 0.1);
  EXPECT_TRUE(t[1].T_world_camera.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_NEAR(t[1].T_world_camera.linear()(1, 0), 1.0, 1e-12);
}

TEST(RedwoodLog, MalformedLinesNameFileAndLine) {
  std::istringstream a("0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 x\n0 0 0 1\n");
  try {
    ifs::read_redwood_log(a, "x.log");
    FAIL();
  } catch (const ifs::InputError& e) {
    EXPECT_EQ(e.line(), 4u);
  }
  std::istringstream b("0 0\n");
  EXPECT_THROW(ifs::read_redwood_log(b, "x.log"), ifs::InputError);
  std::istringstream c("0 0 1\n1 0 0 0\n0 1 0 0\n");
  EXPECT_THROW(ifs::read_redwood_log(c, "x.log"), ifs::InputError);
}

TEST(RedwoodLog, ReadsOpen3dTestData) {
  const Trajectory t = ifs::read_redwood_log(ifs::test::data("open3d-testdata/RGBD/trajectory.log").string());
  EXPECT_EQ(t.size(), 5u);
  EXPECT_NEAR(t[0].T_world_camera.translation().z(), 2.12648, 1e-5);
}

// An estimate equal to the ground truth up to a rigid offset is one consistent stretch; a
// wrong step (one 3 m jump, as a repetitive texture matched one period off gives) splits it,
// and so does a segment change; the longer part in time is the answer.
TEST(ConsistentStretch, AWrongStepOrASegmentChangeEndsIt) {
  const Trajectory gt = helix(100);  // 0 .. 3.3 s
  const Trajectory same = transformed(gt, pose({1, 2, 3}, rot(0.4, {1, 0, 0})));
  std::vector<int> seg(same.size(), 0);
  auto whole = ifs::longest_consistent_stretch(gt, same, seg, 0.01, 0.5);
  EXPECT_EQ(whole.keyframes, 100u);
  EXPECT_DOUBLE_EQ(whole.first_s, 0.0);
  EXPECT_DOUBLE_EQ(whole.last_s, 99 / 30.0);

  // Keyframe 30 on: everything 3 m further along x (one wrong step between 29 and 30).
  Trajectory jumped;
  for (std::size_t k = 0; k < same.size(); ++k) {
    Pose P = same[k].T_world_camera;
    if (k >= 30) P.translation().x() += 3.0;
    jumped.push_back(same[k].timestamp_s, P);
  }
  const auto split = ifs::longest_consistent_stretch(gt, jumped, seg, 0.01, 0.5);
  EXPECT_EQ(split.keyframes, 70u);
  EXPECT_DOUBLE_EQ(split.first_s, 1.0);
  // Tolerances above the jump keep it whole.
  EXPECT_EQ(ifs::longest_consistent_stretch(gt, jumped, seg, 3.5, 0.5).keyframes, 100u);

  // A segment change at keyframe 80: the stretch 0..79 (no wrong step) wins.
  for (std::size_t k = 80; k < seg.size(); ++k) seg[k] = 1;
  const auto segs = ifs::longest_consistent_stretch(gt, same, seg, 0.01, 0.5);
  EXPECT_EQ(segs.keyframes, 80u);
  EXPECT_DOUBLE_EQ(segs.last_s, 79 / 30.0);

  // A rotation error of 1 deg in one step ends a stretch at a 0.5-deg bound, not at 2 deg.
  Trajectory turned;
  for (std::size_t k = 0; k < same.size(); ++k) {
    Pose P = same[k].T_world_camera;
    if (k >= 60) P = P * pose(Eigen::Vector3d::Zero(), rot(1.0 * M_PI / 180.0, {0, 0, 1}));
    turned.push_back(same[k].timestamp_s, P);
  }
  std::vector<int> one(same.size(), 0);
  EXPECT_EQ(ifs::longest_consistent_stretch(gt, turned, one, 0.01, 0.5).keyframes, 60u);
  EXPECT_EQ(ifs::longest_consistent_stretch(gt, turned, one, 0.01, 2.0).keyframes, 100u);

  // No association at all: nothing; a size mismatch is a bad argument.
  Trajectory later;
  for (const auto& p : same) later.push_back(p.timestamp_s + 100.0, p.T_world_camera);
  EXPECT_EQ(ifs::longest_consistent_stretch(gt, later, one, 0.01, 0.5).keyframes, 0u);
  EXPECT_THROW(ifs::longest_consistent_stretch(gt, same, std::vector<int>(3, 0), 0.01, 0.5), ifs::InvalidArgument);
}

}  // namespace
