// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Reading and writing TUM RGB-D trajectories (timestamp tx ty tz qx qy qz qw).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <ifs/core/error.hpp>
#include <ifs/core/trajectory.hpp>
#include <ifs/io/line_reader.hpp>

namespace ifs {

namespace detail {

/// Splits a line on spaces, tabs and commas.
inline std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ' ' || c == '\t' || c == ',' || c == '\r') {
      if (!cur.empty()) out.push_back(std::move(cur)), cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) out.push_back(std::move(cur));
  return out;
}

/// Parses a whole field as a finite double; false when it is not one.
inline bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(out);
}

}  // namespace detail

/// Reads a TUM trajectory: one pose per line, "timestamp tx ty tz qx qy qz qw",
/// fields separated by spaces, tabs or commas; '#' starts a comment line; blank lines skipped.
/// Throws InputError naming `name` and the line for a malformed line, a non-unit-able
/// quaternion or a timestamp that goes backwards.
inline Trajectory read_tum(std::istream& in, const std::string& name) {
  Trajectory traj;
  LineReader lines(in);
  double last_t = -INFINITY;
  for (std::string line; lines.next(line);) {
    const std::size_t lineno = lines.line_number();
    const auto f = detail::split_fields(line);
    if (f.size() != 8)
      throw InputError(name, "expected 8 fields 'timestamp tx ty tz qx qy qz qw', found " + std::to_string(f.size()),
                       lineno);
    double v[8];
    for (int i = 0; i < 8; ++i)
      if (!detail::parse_double(f[i], v[i]))
        throw InputError(name, "field " + std::to_string(i + 1) + " is not a number: '" + excerpt(f[i]) + "'", lineno);
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (!(q.norm() > 1e-6)) throw InputError(name, "quaternion has zero norm", lineno);
    if (v[0] < last_t) throw InputError(name, "timestamp goes backwards", lineno);
    last_t = v[0];
    traj.push_back(v[0], make_pose({v[1], v[2], v[3]}, q));
  }
  return traj;
}

/// Reads a TUM trajectory file. Throws InputError when it cannot be opened or is malformed.
inline Trajectory read_tum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open trajectory file");
  return read_tum(in, path);
}

/// Writes "timestamp tx ty tz qx qy qz qw" lines with unit quaternions (qw >= 0).
inline void write_tum(std::ostream& out, const Trajectory& traj) {
  out << std::fixed;
  for (const auto& p : traj) {
    Eigen::Quaterniond q(p.T_world_camera.rotation());
    q.normalize();
    if (q.w() < 0) q.coeffs() *= -1.0;
    const auto& t = p.T_world_camera.translation();
    out << std::setprecision(6) << p.timestamp_s << ' ' << std::setprecision(9) << t.x() << ' ' << t.y() << ' '
        << t.z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  }
}

/// Writes a TUM trajectory file. Throws OutputError when the file cannot be written.
inline void write_tum(const std::string& path, const Trajectory& traj) {
  std::ofstream out(path);
  if (!out) throw OutputError(path, "cannot open for writing");
  write_tum(out, traj);
  out.flush();  // (a full disk shows at the flush, not at the last <<)
  if (!out) throw OutputError(path, "write failed");
}

}  // namespace ifs
