// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Reader for Redwood / Open3D `.log` trajectories: per pose one metadata line of three integers
// ("i j n"; for a trajectory i = j = the frame id) followed by four lines of the 4x4
// T_world_camera, row-major. Also a reader for one 4x4 pose matrix file (7-Scenes
// frame-N.pose.txt).
#pragma once

#include <cmath>
#include <cstddef>
#include <fstream>
#include <istream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <ifs/core/error.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/core/trajectory.hpp>
#include <ifs/io/line_reader.hpp>
#include <ifs/io/tum_io.hpp>

namespace ifs {

namespace detail {

/// Reads the four rows of a 4x4 pose from `lines` (blank lines skipped; '#' starts no comment
/// in these files); the last row must be 0 0 0 1 (within 1e-6) and the 3x3 part a rotation
/// (R^T R within 0.05 of the identity, det > 0: files print 6-7 digits), which is
/// re-orthonormalised.
inline Pose read_matrix_rows(LineReader& lines, const std::string& name) {
  Eigen::Matrix4d M;
  std::string line;
  for (int r = 0; r < 4; ++r) {
    const bool got = lines.next(line);
    const std::size_t lineno = lines.line_number();
    if (!got)
      throw InputError(name, "file ends inside a 4x4 pose matrix (row " + std::to_string(r + 1) + " missing)",
                       lineno);
    const auto f = split_fields(line);
    if (f.size() != 4)
      throw InputError(name, "expected 4 numbers in a pose matrix row, found " + std::to_string(f.size()), lineno);
    for (int c = 0; c < 4; ++c)
      if (!parse_double(f[std::size_t(c)], M(r, c)))
        throw InputError(name, "not a number: '" + excerpt(f[std::size_t(c)]) + "'", lineno);
  }
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6)
    throw InputError(name, "last row of a pose matrix is not 0 0 0 1", lines.line_number());
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if (!((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 0.05) || !(R.determinant() > 0.0))
    throw InputError(name, "the 3x3 part of a pose matrix is not a rotation", lines.line_number());
  Pose T = Pose::Identity();
  T.linear() = orthonormalize(R);
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

}  // namespace detail

/// Reads a Redwood `.log` trajectory. Pose k (0-based, in file order) gets timestamp k / fps.
/// Throws InputError (file:line) for a malformed metadata line or matrix, InvalidArgument for
/// fps <= 0.
inline Trajectory read_redwood_log(std::istream& in, const std::string& name, double fps = 30.0) {
  if (!(fps > 0.0) || !std::isfinite(fps)) throw InvalidArgument("fps must be > 0");
  Trajectory traj;
  LineReader lines(in, LineReader::Comments::kKeep);
  for (std::string line; lines.next(line);) {
    const auto f = detail::split_fields(line);
    double v = 0.0;
    bool ok = f.size() == 3;
    for (std::size_t k = 0; ok && k < 3; ++k) ok = detail::parse_double(f[k], v) && v == std::floor(v);
    if (!ok) throw InputError(name, "expected a metadata line of 3 integers 'i j n'", lines.line_number());
    const Pose T = detail::read_matrix_rows(lines, name);
    traj.push_back(double(traj.size()) / fps, T);
  }
  return traj;
}

/// Reads a Redwood `.log` file. Throws InputError when it cannot be opened or is malformed.
inline Trajectory read_redwood_log(const std::string& path, double fps = 30.0) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open trajectory file");
  return read_redwood_log(in, path, fps);
}

/// Reads one 4x4 T_world_camera matrix file (7-Scenes frame-N.pose.txt). Throws InputError.
inline Pose read_pose_matrix(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open pose file");
  LineReader lines(in, LineReader::Comments::kKeep);
  const Pose T = detail::read_matrix_rows(lines, path);
  std::string line;
  if (lines.next(line)) throw InputError(path, "extra content after the 4x4 matrix", lines.line_number());
  return T;
}

}  // namespace ifs
