// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "trajectory_input.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <system_error>

#include <ifs/core/error.hpp>
#include <ifs/io/redwood_log.hpp>
#include <ifs/io/tum_io.hpp>

namespace ifs::cli {

namespace {

namespace fs = std::filesystem;

/// A 7-Scenes pose folder: frame-N.pose.txt, timestamp N / fps. Images are not opened.
Trajectory read_7scenes_poses(const std::string& folder, double fps) {
  static const std::regex re(R"(frame-(\d+)\.pose\.txt)");
  std::map<long, std::string> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && std::regex_match(name, m, re)) files[std::stol(m[1].str())] = entry.path().string();
  }
  if (files.empty()) throw InputError(folder, "no frame-NNNNNN.pose.txt pose files in the folder");
  Trajectory t;
  for (const auto& [index, path] : files) t.push_back(double(index) / fps, read_pose_matrix(path));
  return t;
}

// A trajectory whose poses repeat a timestamp is refused: the evaluation would pair both poses
// (doubling the pairs and lowering the RPE) or silently keep one of two conflicting ones.
Trajectory unique_stamps(Trajectory t, const std::string& path) {
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i].timestamp_s == t[i - 1].timestamp_s) {
      char b[64];
      std::snprintf(b, sizeof b, "%.6f", t[i].timestamp_s);
      throw InputError(path, std::string("timestamp ") + b + " appears twice (poses " + std::to_string(i) + " and " +
                                 std::to_string(i + 1) + "): each pose needs its own");
    }
  return t;
}

}  // namespace

Trajectory read_ground_truth(const std::string& path, double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps)) throw InvalidArgument("--fps must be > 0");
  std::error_code ec;
  if (fs::is_directory(path, ec)) return read_7scenes_poses(path, fps);
  if (!fs::exists(path, ec)) throw InputError(path, "no such file or folder");
  if (fs::path(path).extension() == ".log") return read_redwood_log(path, fps);
  return unique_stamps(read_tum(path), path);
}

Trajectory read_estimate(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "no such file");
  return unique_stamps(read_tum(path), path);
}

}  // namespace ifs::cli
