// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Marks files: the marks passed while recording (eval/waypoints.hpp's Mark), as `ifs synth
// hallway` (marks.txt) and `ifs record --marks` write them and `ifs eval waypoints` reads them.
#pragma once

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <ifs/core/error.hpp>
#include <ifs/eval/waypoints.hpp>
#include <ifs/io/atomic_write.hpp>
#include <ifs/io/line_reader.hpp>
#include <ifs/io/tum_io.hpp>

namespace ifs {

/// Writes marks as text: `header` (each of its lines as a '#' comment line), then one mark per
/// line, `frame_index timestamp x y z`; the timestamp is written as "-" where the mark has none,
/// the position left out where it has none (`frame_index timestamp`, a log to survey).
inline void write_marks(std::ostream& out, const std::vector<Mark>& marks, const std::string& header) {
  std::istringstream h(header);
  for (std::string line; std::getline(h, line);) out << "# " << line << '\n';
  out << std::fixed;
  for (const Mark& m : marks) {
    out << m.frame_index << ' ';
    if (m.timestamp_s)
      out << std::setprecision(6) << *m.timestamp_s;
    else
      out << '-';
    if (m.position) out << std::setprecision(6) << ' ' << m.position->x() << ' ' << m.position->y() << ' ' << m.position->z();
    out << '\n';
  }
}

/// write_marks into `file` (write_file: checked, renamed into place). Throws OutputError naming it.
inline void write_marks(const std::filesystem::path& file, const std::vector<Mark>& marks, const std::string& header) {
  write_file(file, [&](std::ostream& out) { write_marks(out, marks, header); });
}

/// Reads marks: '#' comment lines and blank lines skipped, then one mark per line, fields
/// separated by spaces, tabs or commas, the same layout on every line:
///   frame_index timestamp x y z   (`ifs synth hallway`'s marks.txt, a surveyed log)
///   frame_index timestamp         (`ifs record --marks`: positions to be surveyed)
///   frame_index x y z             (a waypoint file: no timestamp)
/// A timestamp may be "-" (none). Throws InputError naming `name` and the line for a malformed
/// line (a field count other than 2, 4 or 5 or than the earlier lines', a frame index that is
/// not a whole number >= 0, a field that is not a finite number), and for a file with no marks.
inline std::vector<Mark> read_marks(std::istream& in, const std::string& name) {
  std::vector<Mark> marks;
  LineReader lines(in);
  std::size_t layout = 0;
  for (std::string line; lines.next(line);) {
    const std::size_t lineno = lines.line_number();
    const std::vector<std::string> f = detail::split_fields(line);
    if (f.size() != 2 && f.size() != 4 && f.size() != 5)
      throw InputError(name,
                       "expected 'frame_index timestamp x y z', 'frame_index timestamp' or 'frame_index x y z', found " +
                           std::to_string(f.size()) + " fields",
                       lineno);
    if (layout && f.size() != layout)
      throw InputError(name, std::to_string(f.size()) + " fields where the lines before have " + std::to_string(layout),
                       lineno);
    layout = f.size();
    Mark m;
    double v[5] = {0, 0, 0, 0, 0};
    for (std::size_t k = 0; k < f.size(); ++k) {
      if (k == 1 && f.size() != 4 && f[k] == "-") continue;  // no timestamp
      if (!detail::parse_double(f[k], v[k]))
        throw InputError(name, "field " + std::to_string(k + 1) + " is not a number: '" + f[k] + "'", lineno);
    }
    if (v[0] < 0 || v[0] != std::floor(v[0]) || v[0] > 1e15)
      throw InputError(name, "frame index '" + f[0] + "' is not a whole number >= 0", lineno);
    m.frame_index = std::size_t(v[0]);
    if (f.size() != 4 && f[1] != "-") m.timestamp_s = v[1];
    if (f.size() == 4) m.position = Eigen::Vector3d(v[1], v[2], v[3]);
    if (f.size() == 5) m.position = Eigen::Vector3d(v[2], v[3], v[4]);
    marks.push_back(m);
  }
  if (marks.empty()) throw InputError(name, "no marks");
  return marks;
}

/// read_marks of a file. Throws InputError naming it when it cannot be opened.
inline std::vector<Mark> read_marks(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open marks file");
  return read_marks(in, path);
}

/// Reads the marks' surveyed positions: `x y z` per line ('#' comments), the k-th line the k-th
/// mark's. Throws InputError naming `path` (and the line) for a malformed line or no positions.
inline std::vector<Eigen::Vector3d> read_mark_positions(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open positions file");
  std::vector<Eigen::Vector3d> p;
  LineReader lines(in);
  for (std::string line; lines.next(line);) {
    const std::vector<std::string> f = detail::split_fields(line);
    if (f.size() != 3)
      throw InputError(path, "expected 'x y z', found " + std::to_string(f.size()) + " fields", lines.line_number());
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k)
      if (!detail::parse_double(f[std::size_t(k)], v[k]))
        throw InputError(path, "field " + std::to_string(k + 1) + " is not a number: '" + f[std::size_t(k)] + "'",
                         lines.line_number());
    p.push_back(v);
  }
  if (p.empty()) throw InputError(path, "no positions");
  return p;
}

}  // namespace ifs
