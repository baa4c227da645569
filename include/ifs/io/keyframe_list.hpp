// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The keyframe list of `ifs run --selector manual --keyframes FILE`: one frame index per line.
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <ifs/core/error.hpp>
#include <ifs/io/line_reader.hpp>

namespace ifs {

/// Reads a keyframe list: one non-negative frame index per line; blank and '#' comment lines
/// are skipped. Throws InvalidArgument for an empty path, InputError (file:line) for a file that
/// cannot be opened, a line that is not one index, or a list without any index.
inline std::set<std::size_t> read_keyframe_list(const std::string& path) {
  if (path.empty()) throw InvalidArgument("--selector manual needs --keyframes FILE (frame indices)");
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    throw InputError(path, "not a regular file (a keyframe list is a text file)");  // /dev/zero would never end
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open keyframe list");
  std::set<std::size_t> out;
  LineReader lines(in);
  for (std::string line; lines.next(line);) {
    std::istringstream ls(line);
    long long v;
    if (!(ls >> v) || v < 0 || !(ls >> std::ws).eof())
      throw InputError(path, "expected one non-negative frame index per line, found '" + excerpt(line) + "'",
                       lines.line_number());
    out.insert(std::size_t(v));
  }
  if (out.empty()) throw InputError(path, "keyframe list is empty");
  return out;
}

}  // namespace ifs
