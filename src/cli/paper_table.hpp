// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The second paper's Table I (accuracy as cumulated deviation and ATE, time per registration with
// its standard deviation, robustness graded) and its Fig. 8 (average deviation across
// scenarios), from the runs of one `ifs compare`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <ifs/pipeline/records.hpp>

namespace ifs::cli {

/// What Table I needs of one run (an input and a method).
struct TableRun {
  std::string input_name, method;
  bool ok = false;
  std::optional<double> ate_rmse_m;
  /// Each mark's deviation [m] (estimated against true position), when the input has marks
  /// and every mark found a pose; unset otherwise.
  std::optional<std::vector<double>> mark_deviation_m;
  std::string marks_source;  ///< where the marks came from (for the report)
  std::optional<double> consistent;  ///< consistent coverage (needs ground truth)
  std::size_t pieces = 0;            ///< connected pieces (segments when no back-end ran)
  DurationStats registration, refinement;
  double frames = 0, total_s = 0;
};

/// How a run held up: kHeld (consistent coverage >= kHeldCoverage, or one piece without
/// ground truth), kPartial (>= kPartialCoverage), kLost (less, or the run failed).
enum class Hold { kHeld, kPartial, kLost };
inline constexpr double kHeldCoverage = 0.9, kPartialCoverage = 0.5;
Hold hold_of(const TableRun& r);

/// The paper's robustness grade of a method over its runs: "++" every run held, "+" every run
/// at least partial, "-" otherwise (the paper's "-": a method that failed in a scenario).
std::string robustness_grade(const std::vector<const TableRun*>& runs);

/// One method's Table I row, over all inputs.
struct TableRow {
  std::string method;
  std::size_t inputs = 0, failed = 0;
  std::optional<double> deviation_m;    ///< mean over the inputs of the cumulated deviation
  std::size_t deviation_inputs = 0;     ///< inputs with marks that all found a pose
  std::optional<double> ate_rmse_m;     ///< mean over the inputs
  DurationStats registration, refinement;  ///< pooled over the inputs' registrations
  double ms_per_frame = 0;              ///< total time / frames, over the inputs
  std::string robustness;
};

/// Table I: one row per method, in the order the methods first appear in `runs`.
std::vector<TableRow> table_one(const std::vector<TableRun>& runs);

/// Fig. 8: per method, the mean deviation per mark over the inputs where every method's run
/// gave a deviation (as the paper left out the scenario where not all methods did).
struct Figure8 {
  std::vector<std::string> methods;
  std::vector<double> mean_deviation_m;  ///< per method
  std::vector<std::string> inputs_used, inputs_left_out;
};
Figure8 figure_eight(const std::vector<TableRun>& runs);

/// Markdown of Table I and Fig. 8 (a table of its bars), for results.md and BENCHMARK.md.
std::string table_one_markdown(const std::vector<TableRow>& rows, const Figure8& fig);
/// HTML of the same, with Fig. 8 as an SVG bar chart.
std::string table_one_html(const std::vector<TableRow>& rows, const Figure8& fig);

}  // namespace ifs::cli
