// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Small helpers more than one test file needs. A test folder is compiled in unity batches
// (tests/CMakeLists.txt), so a helper two files of a folder both define would clash: it lives
// here once instead.
#pragma once

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <ifs/core/pose.hpp>

namespace ifs::test {

inline constexpr double kPi = 3.14159265358979323846;

/// The bytes of file `p` ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Writes `text` to `p` as it is (replacing the file).
inline void put(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

/// Whether `s` contains `what`.
inline bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

/// The upper median (element n / 2 of the sorted values); 0 for none.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// The angle of the rotation between the orientations of `a` and `b` [deg].
inline double rotation_error_deg(const Pose& a, const Pose& b) {
  return rotation_angle_rad((a.linear().transpose() * b.linear()).eval()) * 180.0 / kPi;
}
/// The distance between the positions of `a` and `b` [m].
inline double translation_error_m(const Pose& a, const Pose& b) { return (a.translation() - b.translation()).norm(); }

}  // namespace ifs::test
