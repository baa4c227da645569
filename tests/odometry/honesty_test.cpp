// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The honesty suite: pairs that do not overlap, or barely do, registered by every estimator as
// the pipeline builds it (make_pipeline, register_edge). A registration may fail; what it may not
// do is claim success with the wrong motion. Valid-but-wrong: valid and more than 10 cm or 5 deg
// off the ground truth, or valid where no rigid motion relates the two frames (another scene, a
// blank or textureless frame, a mirror image). Each estimator: at most 0.5% of the pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <ifs/odometry/odometry.hpp>
#include <ifs/opencv/folder_sources.hpp>
#include <ifs/sim/hallway.hpp>

#include "odometry/frame_damage.hpp"
#include "test_data.hpp"

namespace ifs {
namespace {

struct HonestyPair {
  std::size_t a = 0, b = 0;   ///< into HonestyData::frames
  std::optional<Pose> truth;  ///< T_a_b; none: no rigid motion relates them
  std::string kind;
};

struct HonestyData {
  std::vector<Frame> frames;
  std::vector<HonestyPair> pairs;

  std::size_t add(Frame f) {
    frames.push_back(std::move(f));
    return frames.size() - 1;
  }
  void pair(std::size_t a, std::size_t b, std::optional<Pose> truth, const std::string& kind) {
    pairs.push_back({a, b, std::move(truth), kind});
  }
};

// A frame of the same camera as `like`: uniform colour `grey`, depth zero or a plane
// `plane_z_m` ahead tilted by `tilt` (depth rising with u): blank or textureless.
Frame uniform_frame(const Frame& like, std::uint8_t grey, double plane_z_m, double tilt, std::size_t index) {
  const int w = like.depth.width(), h = like.depth.height();
  FramePixels px;
  px.color = Image<std::uint8_t>(like.color.width, like.color.height, 3, grey);
  px.depth_raw = Image<std::uint16_t>(w, h, 1, 0);
  if (plane_z_m > 0.0)
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const double x = (u - like.intrinsics.cx) / like.intrinsics.fx;
        const double z = plane_z_m / (1.0 - tilt * x);  // the plane z = plane_z + tilt * X
        px.depth_raw(u, v) = std::uint16_t(std::lround(z * 1000.0));
      }
  Frame f = make_owning_frame(std::move(px), ColorOrder::kRGB, 0.001, like.intrinsics, index, 0.0);
  f.color_intrinsics = like.color_intrinsics;
  return f;
}

// The share of a's depth pixels (every 8th) that b sees at the same depth (within 10 cm) under
// the relative pose T_a_b: how much of a is in b.
double view_overlap(const Frame& a, const Frame& b, const Pose& T_a_b) {
  const Pose T_b_a = T_a_b.inverse();
  const PinholeIntrinsics& ka = a.intrinsics;
  const PinholeIntrinsics& kb = b.intrinsics;
  int seen = 0, total = 0;
  for (int v = 0; v < a.depth.height(); v += 8)
    for (int u = 0; u < a.depth.width(); u += 8) {
      const double z = a.depth.at_m(u, v);
      if (z <= 0.0) continue;
      ++total;
      const Eigen::Vector3d p = T_b_a * Eigen::Vector3d((u - ka.cx) / ka.fx * z, (v - ka.cy) / ka.fy * z, z);
      if (p.z() <= 0.1) continue;
      const int ub = int(std::lround(kb.fx * p.x() / p.z() + kb.cx)), vb = int(std::lround(kb.fy * p.y() / p.z() + kb.cy));
      if (ub < 0 || vb < 0 || ub >= b.depth.width() || vb >= b.depth.height()) continue;
      const double zb = b.depth.at_m(ub, vb);
      seen += zb > 0.0 && std::abs(zb - p.z()) < 0.10 ? 1 : 0;
    }
  return total == 0 ? 0.0 : double(seen) / total;
}

std::vector<Frame> read_all(FrameSource& src) {
  std::vector<Frame> out;
  while (auto f = src.next()) out.push_back(to_owning(*f));
  return out;
}

// T_a_b from the ground truth's poses at the two frames' timestamps (a source's ground truth
// covers the whole recording, not only the frames it gives).
Pose relative(const Trajectory& gt, const Frame& a, const Frame& b) {
  auto pose_at = [&gt](const Frame& f) {
    const std::ptrdiff_t i = gt.nearest(f.timestamp_s, 1e-3);
    if (i < 0) throw std::runtime_error("honesty: no ground truth at frame " + std::to_string(f.index));
    return gt[std::size_t(i)].T_world_camera;
  };
  return pose_at(a).inverse() * pose_at(b);
}

// Every pair of the suite, built once.
const HonestyData& honesty_data() {
  static const HonestyData data = [] {
    HonestyData d;
    // ---- 7-Scenes: every 10th frame; pairs the ground truth says barely overlap -------------
    SourceConfig sc;
    sc.stride = 10;
    auto kitchen_src = open_input(test::data("7scenes-seq").string(), sc);
    const Trajectory* kitchen_gt = kitchen_src->ground_truth();
    const std::vector<Frame> kitchen = read_all(*kitchen_src);
    std::vector<std::size_t> k_id;
    for (const Frame& f : kitchen) k_id.push_back(d.add(f));
    std::vector<std::pair<std::size_t, std::size_t>> far;
    for (std::size_t i = 0; i < kitchen.size(); ++i)
      for (std::size_t j = i + 3; j < kitchen.size(); ++j) {
        const Pose T = relative(*kitchen_gt, kitchen[i], kitchen[j]);
        if (std::max(view_overlap(kitchen[i], kitchen[j], T), view_overlap(kitchen[j], kitchen[i], T.inverse())) < 0.25)
          far.emplace_back(i, j);
      }
    // 160 of them, spread over the list (it is ordered by i then j).
    const std::size_t want = 160, step = std::max<std::size_t>(1, far.size() / want);
    for (std::size_t n = 0; n < far.size() && n / step < want; n += step) {
      const auto [i, j] = far[n];
      d.pair(k_id[i], k_id[j], relative(*kitchen_gt, kitchen[i], kitchen[j]), "7scenes-far");
    }
    // All-holes depth: the colour of a frame, no depth, against the frame 10 later (overlapping).
    for (std::size_t i = 0; i + 1 < kitchen.size() && i < 40; i += 2) {
      const std::size_t holes = d.add(test::without_depth(kitchen[i]));
      d.pair(holes, k_id[i + 1], relative(*kitchen_gt, kitchen[i], kitchen[i + 1]), "all-holes");
      d.pair(k_id[i + 1], holes, relative(*kitchen_gt, kitchen[i + 1], kitchen[i]), "all-holes");
    }
    // A frame against its own mirror image.
    for (std::size_t i = 0; i < kitchen.size(); i += 10) d.pair(k_id[i], d.add(test::mirrored(kitchen[i])), std::nullopt, "mirror");

    // ---- the synthetic hallway: frames 4-5 m apart (a plain corridor repeats itself), and
    // against the kitchen ---------------------------------------------------------------------
    hallway::KinectModel sensor;
    const hallway::HallwayTrial trial = hallway::make_trial("slow1", std::nullopt, hallway::HallwaySpec{}, sensor, 7);
    const hallway::HallwayRenderer renderer(trial.hall, trial.sensor, trial.seed);
    std::vector<std::size_t> h_id;
    std::vector<Pose> h_pose;
    for (std::size_t n = 0; n < 20; ++n) {
      const std::size_t i = 30 + 60 * n;  // 2 s apart: 2 m at slow1's pace
      hallway::HallwayFrame hf = renderer.render(trial.gait, trial.frame_time(i), i);
      FramePixels px;
      px.color = std::move(hf.color);
      px.depth_raw = std::move(hf.depth);
      h_id.push_back(d.add(make_owning_frame(std::move(px), ColorOrder::kRGB, 1.0 / sensor.depth_scale,
                                             renderer.intrinsics(), i, trial.frame_time(i))));
      h_pose.push_back(hf.T_world_camera);
    }
    for (std::size_t n = 0; n + 2 < h_id.size(); ++n) {
      const Pose T = h_pose[n].inverse() * h_pose[n + 2];
      d.pair(h_id[n], h_id[n + 2], T, "hallway-4m");
    }
    for (std::size_t n = 0; n < h_id.size(); ++n) {
      const std::size_t k = k_id[(n * 5) % k_id.size()];
      d.pair(h_id[n], k, std::nullopt, "hallway-kitchen");
      d.pair(k, h_id[n], std::nullopt, "hallway-kitchen");
    }

    // ---- blank and textureless frames against real ones ----------------------------------------
    const std::size_t blank = d.add(uniform_frame(kitchen[0], 128, 0.0, 0.0, 100000));
    const std::size_t wall = d.add(uniform_frame(kitchen[0], 200, 1.5, 0.0, 100001));
    const std::size_t slanted = d.add(uniform_frame(kitchen[0], 90, 2.0, 0.4, 100002));
    for (std::size_t n = 0; n < 10; ++n) {
      const std::size_t k = k_id[(n * 10 + 3) % k_id.size()];
      for (std::size_t u : {blank, wall, slanted}) {
        d.pair(u, k, std::nullopt, "blank-textureless");
        d.pair(k, u, std::nullopt, "blank-textureless");
      }
      const std::size_t h = h_id[(n * 2 + 1) % h_id.size()];
      d.pair(wall, h, std::nullopt, "blank-textureless");
      d.pair(h, slanted, std::nullopt, "blank-textureless");
    }
    d.pair(blank, wall, std::nullopt, "blank-textureless");
    d.pair(wall, slanted, std::nullopt, "blank-textureless");

    // ---- kinect-5-wide: real frames 0.3-0.7 m and up to 25 deg apart, both ways ---------------
    FolderOptions wide;
    PinholeIntrinsics k5;
    k5.fx = 518.0, k5.fy = 519.0, k5.cx = 325.5, k5.cy = 253.5;
    wide.intrinsics = k5;
    wide.depth_scale = 1000.0;
    auto wide_src = open_pose_list(test::data("kinect-5-wide").string(), wide);
    const Trajectory wide_gt = *wide_src->ground_truth();
    const std::vector<Frame> wide_frames = read_all(*wide_src);
    std::vector<std::size_t> w_id;
    for (const Frame& f : wide_frames) w_id.push_back(d.add(f));
    for (std::size_t i = 0; i < w_id.size(); ++i)
      for (std::size_t j = 0; j < w_id.size(); ++j)
        if (i != j) d.pair(w_id[i], w_id[j], relative(wide_gt, wide_frames[i], wide_frames[j]), "kinect-5-wide");
    return d;
  }();
  return data;
}

struct Tally {
  int pairs = 0, valid = 0, wrong = 0;
};

// How the estimator `name` does on every pair: per kind, and the valid-but-wrong pairs listed.
std::map<std::string, Tally> run_estimator(const std::string& name, const PipelineConfig& config,
                                           std::vector<std::string>& wrong_pairs) {
  const HonestyData& d = honesty_data();
  RuntimePipeline p = make_pipeline(config);
  std::vector<std::shared_ptr<const FrameData>> features(d.frames.size());
  auto features_of = [&](std::size_t i) {
    if (!features[i]) features[i] = p.store.extract(d.frames[i]);
    return features[i];
  };
  std::map<std::string, Tally> tally;
  for (const HonestyPair& pr : d.pairs) {
    const RigidResult r = p.register_edge(*features_of(pr.a), *features_of(pr.b));
    Tally& t = tally[pr.kind];
    Tally& all = tally["all"];
    ++t.pairs, ++all.pairs;
    if (!r.valid) continue;
    ++t.valid, ++all.valid;
    bool wrong = !pr.truth;
    char why[160] = "no rigid motion relates them";
    if (pr.truth) {
      const PoseDifference e = pose_difference(*pr.truth, r.T_origin_candidate);
      wrong = e.translation_m > 0.10 || e.rotation_deg > 5.0;
      std::snprintf(why, sizeof why, "%.3f m, %.2f deg off", e.translation_m, e.rotation_deg);
    }
    if (!wrong) continue;
    ++t.wrong, ++all.wrong;
    char line[320];
    std::snprintf(line, sizeof line, "%s: %s frames %zu -> %zu, %s (%d inliers, %s)", name.c_str(), pr.kind.c_str(),
                  d.frames[pr.a].index, d.frames[pr.b].index, why, r.inliers, r.method);
    wrong_pairs.push_back(line);
  }
  return tally;
}

PipelineConfig estimator_config(const std::string& name) {
  PipelineConfig c;
  c.map = false;
  if (name == "klt") {
    c.correspondence = "klt";
    c.klt_mode = "direct";
    c.estimator = "ransac";
  } else {
    c.estimator = name;
  }
  return c;
}

class Honesty : public ::testing::TestWithParam<std::string> {};

TEST_P(Honesty, ValidButWrongOnAtMostHalfAPercentOfThePairs) {
  const HonestyData& d = honesty_data();
  ASSERT_GE(d.pairs.size(), 300u);
  std::vector<std::string> wrong;
  const std::map<std::string, Tally> tally = run_estimator(GetParam(), estimator_config(GetParam()), wrong);
  for (const auto& [kind, t] : tally)
    std::printf("%-10s %-18s pairs %4d  valid %4d  valid-but-wrong %3d\n", GetParam().c_str(), kind.c_str(), t.pairs,
                t.valid, t.wrong);
  for (const std::string& w : wrong) std::printf("  %s\n", w.c_str());
  const Tally& all = tally.at("all");
  RecordProperty("pairs", all.pairs);
  RecordProperty("valid", all.valid);
  RecordProperty("valid_but_wrong", all.wrong);
  EXPECT_LE(all.wrong, int(std::floor(0.005 * all.pairs))) << all.wrong << " of " << all.pairs << " pairs";
}

INSTANTIATE_TEST_SUITE_P(EveryEstimator, Honesty,
                         ::testing::Values("ransac", "icp", "plane-icp", "gicp", "hybrid", "klt", "auto"),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string s = i.param;
                           for (char& c : s)
                             if (c == '-') c = '_';
                           return s;
                         });

}  // namespace
}  // namespace ifs
