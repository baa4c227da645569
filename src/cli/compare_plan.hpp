// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The plan of `ifs compare --plan FILE`: {"methods": [{"name": ..., "args": [ifs run options]}]}.
#pragma once

#include <string>
#include <vector>

namespace ifs::cli {

/// One method of a comparison: its name (the tables' label) and its `ifs run` options.
struct Method {
  std::string name;
  std::vector<std::string> args;  ///< options of `ifs run`
};

/// Reads a plan file. Throws InputError naming the file for one that cannot be opened, is not
/// valid JSON or not of the plan's shape.
std::vector<Method> read_plan(const std::string& path);

}  // namespace ifs::cli
