// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The plan of `ifs compare --plan FILE`: {"methods": [{"name": ..., "args": [ifs run options]}]}.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace ifs::cli {

/// One method of a comparison: its name (the tables' label) and its `ifs run` options.
struct Method {
  std::string name;
  std::vector<std::string> args;  ///< options of `ifs run`
  std::string base;               ///< a swept method's: the method it varies ("" otherwise)
  std::string sweep_value;        ///< a swept method's: the value of the swept option
};

/// `ifs compare --sweep OPTION=FROM:TO:STEP`: a numeric `ifs run` option and its values.
struct Sweep {
  std::string option;                ///< "--ransac-threshold"
  std::vector<std::string> values;   ///< FROM, FROM + STEP, ... up to TO (within 1e-9 of a step)
  std::vector<double> numbers;       ///< the same values as numbers
};

/// Parses OPTION=FROM:TO:STEP (OPTION with or without its leading "--"). `type` is the value
/// type `ifs run` gives the option (run_option_type: FLOAT, INT, UINT; "" for a flag). Throws
/// InvalidArgument naming what is wrong: no '=', not three numbers, STEP <= 0, TO < FROM, more
/// than kMaxSweepValues values, a flag or a text option, a fraction for a whole-number option.
inline constexpr std::size_t kMaxSweepValues = 100;
Sweep parse_sweep(const std::string& spec, const std::function<std::string(const std::string&)>& type);

/// Every method of `base` once per value of `s`: named "NAME OPTION=VALUE" (just "OPTION=VALUE"
/// when there is one base method), its arguments followed by OPTION VALUE. Throws
/// InvalidArgument when a base method or `common` (--run-option) already sets the option.
std::vector<Method> apply_sweep(const std::vector<Method>& base, const Sweep& s, const std::vector<std::string>& common);

/// `args` with every "{input_name}" replaced by input_name(input) (commands.hpp): one plan
/// names a file per input (`ifs demo`'s human-assisted lists, DIR/{input_name}/picked.txt).
std::vector<std::string> with_input_name(std::vector<std::string> args, const std::string& input);

/// Reads a plan file. Throws InputError naming the file for one that cannot be opened, is not
/// valid JSON or not of the plan's shape.
std::vector<Method> read_plan(const std::string& path);

}  // namespace ifs::cli
