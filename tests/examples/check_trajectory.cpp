// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Checks a TUM trajectory written by an example:
//
//   check_trajectory TRAJECTORY.tum [--min-poses N] [--7scenes FOLDER --max-ate-m X]
//
// Passes (exit 0) when the file parses, holds at least N poses with finite values and, with
// --7scenes, every pose is matched in time to the ground truth of that 7-Scenes folder
// (frame-NNNNNN.pose.txt: 4x4 camera-to-world, row-major; timestamp = NNNNNN / 30 s) and the
// ATE RMSE (SE(3) alignment) is at most X metres. Exit 1 on a failed check, 2 on bad usage.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include <ifs/eval/alignment.hpp>
#include <ifs/io/tum_io.hpp>

namespace {

// The 7-Scenes ground truth, read here independently of the library's folder reader.
ifs::Trajectory read_7scenes_poses(const std::filesystem::path& folder) {
  ifs::Trajectory gt;
  for (int i = 0;; ++i) {
    char name[40];
    std::snprintf(name, sizeof name, "frame-%06d.pose.txt", i);
    std::ifstream in(folder / name);
    if (!in) break;
    ifs::Pose T = ifs::Pose::Identity();
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        if (!(in >> M(r, c))) throw std::runtime_error((folder / name).string() + ": expected 16 numbers");
    T.matrix() = M;
    gt.push_back(i / 30.0, T);
  }
  if (gt.empty()) throw std::runtime_error(folder.string() + ": no frame-000000.pose.txt");
  return gt;
}

int fail(const std::string& why) {
  std::fprintf(stderr, "check_trajectory: FAIL: %s\n", why.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string traj_path, gt_folder;
  long min_poses = 1;
  double max_ate_m = -1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--min-poses" && i + 1 < argc) min_poses = std::atol(argv[++i]);
    else if (a == "--7scenes" && i + 1 < argc) gt_folder = argv[++i];
    else if (a == "--max-ate-m" && i + 1 < argc) max_ate_m = std::atof(argv[++i]);
    else if (traj_path.empty() && !a.empty() && a[0] != '-') traj_path = a;
    else {
      std::fprintf(stderr, "usage: check_trajectory TRAJECTORY.tum [--min-poses N] [--7scenes FOLDER --max-ate-m X]\n");
      return 2;
    }
  }
  if (traj_path.empty() || gt_folder.empty() != (max_ate_m < 0.0)) {
    std::fprintf(stderr, "check_trajectory: give a trajectory, and --7scenes together with --max-ate-m\n");
    return 2;
  }
  try {
    const ifs::Trajectory est = ifs::read_tum(traj_path);
    std::printf("%s: %zu poses, path %.3f m\n", traj_path.c_str(), est.size(), est.path_length_m());
    if (long(est.size()) < min_poses)
      return fail(std::to_string(est.size()) + " poses, expected at least " + std::to_string(min_poses));
    for (const auto& p : est)
      if (!p.T_world_camera.matrix().allFinite()) return fail("a pose is not finite");
    if (gt_folder.empty()) return 0;

    const ifs::Trajectory gt = read_7scenes_poses(gt_folder);
    const ifs::AteResult ate = ifs::absolute_trajectory_error(gt, est, 0.02);
    if (!ate.valid) return fail("fewer than 3 poses match the ground truth in time");
    std::printf("ATE RMSE %.4f m, max %.4f m, over %zu of %zu poses (bound %.4f m)\n", ate.translation.rmse,
                ate.translation.max, ate.translation.pairs, est.size(), max_ate_m);
    if (ate.translation.pairs != est.size())
      return fail(std::to_string(est.size() - ate.translation.pairs) + " poses match no ground-truth timestamp");
    if (!(ate.translation.rmse <= max_ate_m)) return fail("ATE RMSE above the bound");
    return 0;
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}
