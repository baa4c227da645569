// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "paper_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "svg_plot.hpp"

namespace ifs::cli {

namespace {

std::string num(std::optional<double> v, int digits) {
  if (!v || !std::isfinite(*v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, *v);
  return buf;
}

double sum_of(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

void pool(DurationStats& into, const DurationStats& d) {
  into.count += d.count, into.sum_s += d.sum_s, into.sum_sq_s2 += d.sum_sq_s2;
}

std::string time_cell(const DurationStats& d) {
  if (d.count == 0) return "-";
  return num(1e3 * d.mean_s(), 1) + " ± " + num(1e3 * d.stddev_s(), 1);
}

// The mean cumulated deviation and over how many of the method's inputs: "2.850 (3 of 4)".
std::string deviation_cell(const TableRow& r) {
  if (!r.deviation_m) return "- (0 of " + std::to_string(r.inputs) + ")";
  return num(r.deviation_m, 3) + " (" + std::to_string(r.deviation_inputs) + " of " + std::to_string(r.inputs) + ")";
}

}  // namespace

Hold hold_of(const TableRun& r) {
  if (!r.ok) return Hold::kLost;
  if (!r.consistent) return r.pieces == 1 ? Hold::kHeld : Hold::kPartial;
  if (*r.consistent >= kHeldCoverage) return Hold::kHeld;
  return *r.consistent >= kPartialCoverage ? Hold::kPartial : Hold::kLost;
}

std::string robustness_grade(const std::vector<const TableRun*>& runs) {
  bool all_held = !runs.empty(), all_partial = !runs.empty();
  for (const TableRun* r : runs) {
    const Hold h = hold_of(*r);
    all_held = all_held && h == Hold::kHeld;
    all_partial = all_partial && h != Hold::kLost;
  }
  return all_held ? "++" : all_partial ? "+" : "-";
}

std::vector<TableRow> table_one(const std::vector<TableRun>& runs) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const TableRun*>> of;
  for (const TableRun& r : runs) {
    if (!of.count(r.method)) order.push_back(r.method);
    of[r.method].push_back(&r);
  }
  std::vector<TableRow> rows;
  for (const std::string& m : order) {
    TableRow t;
    t.method = m;
    double deviation = 0, ate = 0, frames = 0, seconds = 0;
    std::size_t ates = 0;
    for (const TableRun* r : of[m]) {
      ++t.inputs;
      if (!r->ok) {
        ++t.failed;
        continue;
      }
      if (r->mark_deviation_m) deviation += sum_of(*r->mark_deviation_m), ++t.deviation_inputs;
      if (r->ate_rmse_m) ate += *r->ate_rmse_m, ++ates;
      pool(t.registration, r->registration);
      pool(t.refinement, r->refinement);
      frames += r->frames, seconds += r->total_s;
    }
    if (t.deviation_inputs) t.deviation_m = deviation / double(t.deviation_inputs);
    if (ates) t.ate_rmse_m = ate / double(ates);
    t.ms_per_frame = frames > 0 ? 1e3 * seconds / frames : 0.0;
    t.robustness = robustness_grade(of[m]);
    rows.push_back(std::move(t));
  }
  return rows;
}

Figure8 figure_eight(const std::vector<TableRun>& runs) {
  Figure8 f;
  std::vector<std::string> inputs;
  std::set<std::string> methods;
  for (const TableRun& r : runs) {
    if (std::find(inputs.begin(), inputs.end(), r.input_name) == inputs.end()) inputs.push_back(r.input_name);
    if (methods.insert(r.method).second) f.methods.push_back(r.method);
  }
  for (const std::string& in : inputs) {
    std::size_t have = 0;
    for (const TableRun& r : runs)
      if (r.input_name == in && r.ok && r.mark_deviation_m && !r.mark_deviation_m->empty()) ++have;
    (have == f.methods.size() ? f.inputs_used : f.inputs_left_out).push_back(in);
  }
  for (const std::string& m : f.methods) {
    double sum = 0;
    std::size_t marks = 0;
    for (const TableRun& r : runs)
      if (r.method == m && std::find(f.inputs_used.begin(), f.inputs_used.end(), r.input_name) != f.inputs_used.end())
        sum += sum_of(*r.mark_deviation_m), marks += r.mark_deviation_m->size();
    f.mean_deviation_m.push_back(marks ? sum / double(marks) : NAN);
  }
  return f;
}

namespace {

const char* kTableNote =
    "Cumulated deviation: the sum over an input's marks of the distance between the estimated and the true "
    "position at the mark's frame (frames.tum aligned onto the marks in SE(3); the marks: the input's marks.txt, "
    "else the ground truth at every 100th frame; at least 5 marks), averaged over the inputs whose marks all found a pose (in brackets: how many of the method's inputs that is; compare rows over the same inputs, or Fig. 8). Registration: one registration the selector asked "
    "for (matching and estimation), mean ± standard deviation over all of them; refinement: the dense alignment "
    "of a kept step (the hybrids), the same. Per frame: the run's whole time over the frames it read. "
    "Robustness: ++ every input's run kept a consistent stretch over at least 90% of the path (one piece where "
    "there is no ground truth), + every run at least 50%, - a run lost track for more than half its path or failed.";

}  // namespace

std::string table_one_markdown(const std::vector<TableRow>& rows, const Figure8& fig) {
  std::ostringstream md;
  md << "| method | cumulated deviation [m] | ATE RMSE [m] | registration [ms] | refinement [ms] | per frame [ms] | "
        "robustness | inputs (failed) |\n|---|---|---|---|---|---|---|---|\n";
  for (const TableRow& r : rows)
    md << "| " << r.method << " | " << deviation_cell(r) << " | " << num(r.ate_rmse_m, 4) << " | "
       << time_cell(r.registration) << " | " << time_cell(r.refinement) << " | " << num(r.ms_per_frame, 1) << " | "
       << r.robustness << " | " << r.inputs << " (" << r.failed << ") |\n";
  md << "\n" << kTableNote << "\n\nFig. 8, average deviation per mark [m] over "
     << (fig.inputs_used.empty() ? std::string("no input (none where every method gave a deviation)") : [&] {
          std::string s;
          for (const auto& i : fig.inputs_used) s += (s.empty() ? "" : ", ") + i;
          return s;
        }());
  if (!fig.inputs_left_out.empty()) {
    md << " (left out, not every method gave one: ";
    for (std::size_t i = 0; i < fig.inputs_left_out.size(); ++i) md << (i ? ", " : "") << fig.inputs_left_out[i];
    md << ")";
  }
  md << ":\n\n| method | mean deviation [m] |\n|---|---|\n";
  for (std::size_t i = 0; i < fig.methods.size(); ++i)
    md << "| " << fig.methods[i] << " | " << num(fig.mean_deviation_m[i], 3) << " |\n";
  return md.str();
}

std::string table_one_html(const std::vector<TableRow>& rows, const Figure8& fig) {
  std::ostringstream h;
  h << "<h2>The evaluation paper's Table I</h2>\n<table id=\"table1\"><tr><th>method</th><th>cumulated deviation [m]</th>"
       "<th>ATE RMSE [m]</th><th>registration [ms]</th><th>refinement [ms]</th><th>per frame [ms]</th>"
       "<th>robustness</th><th>inputs (failed)</th></tr>\n";
  for (const TableRow& r : rows)
    h << "<tr><td class=\"l\">" << html_escape(r.method) << "</td><td>" << deviation_cell(r) << "</td><td>"
      << num(r.ate_rmse_m, 4) << "</td><td>" << time_cell(r.registration) << "</td><td>" << time_cell(r.refinement)
      << "</td><td>" << num(r.ms_per_frame, 1) << "</td><td>" << r.robustness << "</td><td>" << r.inputs << " ("
      << r.failed << ")</td></tr>\n";
  h << "</table>\n<p>" << html_escape(kTableNote) << "</p>\n";
  // Fig. 8: a horizontal bar per method.
  const int bar = 18, left = 260, width = 420;
  const int height = 40 + bar * int(fig.methods.size()) + 30;
  double top = 0;
  for (double v : fig.mean_deviation_m)
    if (std::isfinite(v)) top = std::max(top, v);
  if (fig.inputs_used.empty()) {
    h << "<p id=\"fig8\">Fig. 8 (average deviation per mark): no input where every method gave a deviation";
    if (!fig.inputs_left_out.empty()) h << " (at least 5 marks, each with a pose)";
    h << ".</p>\n";
    return h.str();
  }
  h << "<svg class=\"ifs-plot\" id=\"fig8\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << left + width + 80
    << "\" height=\"" << height << "\"><text x=\"8\" y=\"18\" font-size=\"14\">Average deviation per mark (Fig. 8)</text>\n";
  for (std::size_t i = 0; i < fig.methods.size(); ++i) {
    const int y = 32 + bar * int(i);
    const double v = fig.mean_deviation_m[i];
    const double w = std::isfinite(v) && top > 0 ? width * v / top : 0.0;
    h << "<text x=\"" << left - 6 << "\" y=\"" << y + 13 << "\" font-size=\"12\" text-anchor=\"end\">"
      << html_escape(fig.methods[i]) << "</text><rect x=\"" << left << "\" y=\"" << y + 2 << "\" width=\"" << w
      << "\" height=\"" << bar - 4 << "\" fill=\"" << series_color(i) << "\"/><text x=\"" << left + w + 4 << "\" y=\""
      << y + 13 << "\" font-size=\"11\">" << num(v, 3) << " m</text>\n";
  }
  h << "</svg>\n<p>Fig. 8 averages over ";
  for (std::size_t i = 0; i < fig.inputs_used.size(); ++i) h << (i ? ", " : "") << html_escape(fig.inputs_used[i]);
  if (!fig.inputs_left_out.empty()) {
    h << "; left out (not every method gave a deviation there): ";
    for (std::size_t i = 0; i < fig.inputs_left_out.size(); ++i) h << (i ? ", " : "") << html_escape(fig.inputs_left_out[i]);
  }
  h << ".</p>\n";
  return h.str();
}

}  // namespace ifs::cli
