// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs compare INPUT... --out DIR`: the same recorded input for every method, each run in a
// process of its own; accuracy, robustness, time, CPU load and memory in tables and a report.
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <numeric>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <ifs/core/error.hpp>
#include <ifs/eval/coverage.hpp>
#include <ifs/eval/metrics.hpp>
#include <ifs/eval/waypoints.hpp>
#include <ifs/io/atomic_write.hpp>
#include <ifs/io/marks.hpp>
#include <ifs/io/run_record.hpp>

#include "checks.hpp"
#include "commands.hpp"
#include "compare_plan.hpp"
#include "model_report.hpp"
#include "paper_table.hpp"
#include "source_options.hpp"
#include "subprocess.hpp"
#include "svg_plot.hpp"

namespace ifs::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct CompareArgs {
  std::vector<std::string> inputs;
  std::string out_dir;
  SourceOptions source;
  std::string plan;
  std::vector<std::string> selectors = {"ifs", "consecutive", "sharpness"};
  std::vector<std::string> features = {"orb"};
  std::vector<std::string> matchers = {"bf"};
  std::vector<std::string> run_options;  ///< passed to every `ifs run`
  std::string models = "ifs";  ///< which runs fuse their model: ifs | all | none
  unsigned jobs = 1;           ///< `ifs run` processes at once
  std::string sweep;           ///< OPTION=FROM:TO:STEP ("" none)
};

/// A run's numbers the tables print; NaN ("-") where the run failed or has no ATE.
struct Figures {
  double ate_rmse_m = NAN, frames = NAN, keyframes = NAN, segments = NAN, breaks = NAN, longest_segment = NAN;
  double total_s = NAN, decode_s = NAN, features_s = NAN, matching_s = NAN, ransac_s = NAN, selection_s = NAN,
         fps = NAN;
};

Figures figures_of(const RunRecord& x) {
  Figures f;
  if (x.ate) f.ate_rmse_m = x.ate->rmse_m;
  const RunCounts& n = x.summary.counts;
  f.frames = double(n.frames), f.keyframes = double(n.keyframes), f.segments = double(n.segments);
  f.breaks = double(n.tracking_breaks), f.longest_segment = x.summary.longest_segment_fraction;
  f.total_s = x.total_s, f.decode_s = x.decode_s, f.features_s = x.stages.features_s;
  f.matching_s = x.stages.matching_s, f.ransac_s = x.stages.ransac_s, f.selection_s = x.stages.selection_s;
  f.fps = x.summary.fps;
  return f;
}

struct RunRow {
  std::string input, input_name, method;
  bool ok = false;
  std::string error;
  std::optional<RunRecord> rec;  ///< the run's folder, read back (when ok)
  Figures fig;
  double wall_s = 0, cpu_s = 0, peak_rss_mb = 0;
  std::optional<double> rpe_m_per_s, rpe_deg_per_s;
  std::optional<double> coverage;  ///< ground-truth path of the longest segment / of the whole run
  std::optional<double> consistent;  ///< the same for the longest consistent stretch (kConsistentStep*)
  std::string base_method, sweep_value;  ///< a swept method's (Method::base, Method::sweep_value)
  std::optional<std::vector<double>> mark_deviation_m;  ///< per mark, when every mark found a pose
  std::string marks_source;
  fs::path dir;
};

TableRun table_run(const RunRow& r) {
  TableRun t;
  t.input_name = r.input_name, t.method = r.method, t.ok = r.ok;
  if (r.ok) {
    if (!std::isnan(r.fig.ate_rmse_m)) t.ate_rmse_m = r.fig.ate_rmse_m;
    t.mark_deviation_m = r.mark_deviation_m;
    t.marks_source = r.marks_source;
    t.consistent = r.consistent;
    t.pieces = r.rec->backend ? r.rec->backend->pieces : r.rec->summary.counts.segments;
    t.registration = r.rec->stages.registration, t.refinement = r.rec->stages.refinement;
    t.frames = r.fig.frames, t.total_s = r.fig.total_s;
  }
  return t;
}

// The sweep's plots: per input, ATE (and the cumulated deviation where there are marks) and
// the time per registration against the swept value, a line per base method.
std::string sweep_section(const Sweep& sweep, const std::vector<RunRow>& rows, const std::vector<std::string>& inputs) {
  std::ostringstream h;
  h << "<h2>Sweep of " << html_escape(sweep.option) << "</h2>\n<p>" << sweep.values.size() << " values from "
    << sweep.values.front() << " to " << sweep.values.back() << "; every other option as the method sets it.</p>\n";
  const auto value_of = [&](const RunRow& r) { return std::stod(r.sweep_value); };
  for (const std::string& in : inputs) {
    std::vector<std::string> bases;
    for (const RunRow& r : rows)
      if (r.input == in && std::find(bases.begin(), bases.end(), r.base_method) == bases.end()) bases.push_back(r.base_method);
    struct Measure {
      const char* title;
      const char* unit;
      std::function<std::optional<double>(const RunRow&)> get;
    };
    const std::vector<Measure> measures = {
        {"ATE RMSE", "ATE RMSE [m]",
         [](const RunRow& r) { return std::isnan(r.fig.ate_rmse_m) ? std::nullopt : std::optional<double>(r.fig.ate_rmse_m); }},
        {"cumulated deviation at the marks", "cumulated deviation [m]",
         [](const RunRow& r) -> std::optional<double> {
           if (!r.mark_deviation_m) return std::nullopt;
           return std::accumulate(r.mark_deviation_m->begin(), r.mark_deviation_m->end(), 0.0);
         }},
        {"time per registration", "registration [ms]", [](const RunRow& r) -> std::optional<double> {
           if (!r.rec || r.rec->stages.registration.count == 0) return std::nullopt;
           return 1e3 * r.rec->stages.registration.mean_s();
         }}};
    const std::string name = [&] {
      for (const RunRow& r : rows)
        if (r.input == in) return r.input_name;
      return in;
    }();
    for (const Measure& m : measures) {
      std::vector<std::vector<std::pair<double, double>>> lines(bases.size());
      std::size_t points = 0;
      for (const RunRow& r : rows) {
        if (r.input != in || !r.ok) continue;
        const auto v = m.get(r);
        if (!v) continue;
        const std::size_t b = std::size_t(std::find(bases.begin(), bases.end(), r.base_method) - bases.begin());
        lines[b].emplace_back(value_of(r), *v), ++points;
      }
      if (points == 0) continue;
      SvgPlot p(620, 300, name + ": " + m.title + " against " + sweep.option, sweep.option.substr(2), m.unit);
      p.fit(lines);
      for (std::size_t b = 0; b < bases.size(); ++b) {
        p.line(lines[b], series_color(b), 1.5, bases[b]);
        p.markers(lines[b], series_color(b), 3.0);
      }
      h << p.str();
    }
  }
  return h.str();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Why a child failed, from its stderr: its last "ifs: error: " line (the prefix dropped; the
// parser's "Run with --help" hint after it is not the reason), else its last line.
std::string failure_reason(const std::string& text) {
  std::istringstream in(text);
  std::string line, last, error;
  const std::string prefix = "ifs: error: ";
  while (std::getline(in, line)) {
    while (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    last = line;
    if (line.rfind(prefix, 0) == 0) error = line.substr(prefix.size());
  }
  return error.empty() ? last : error;
}

// The source options as `ifs run` arguments, so every method reads identical frames.
std::vector<std::string> source_args(const SourceOptions& o) {
  std::vector<std::string> a;
  auto add = [&](const std::string& k, const std::string& v) { a.push_back(k), a.push_back(v); };
  auto d = [](double x) {
    std::ostringstream s;
    s << std::setprecision(17) << x;
    return s.str();
  };
  if (o.first) add("--first", std::to_string(o.first));
  if (o.last) add("--last", std::to_string(*o.last));
  if (o.stride != 1) add("--stride", std::to_string(o.stride));
  if (o.min_depth_m) add("--min-depth", d(*o.min_depth_m));
  if (o.max_depth_m) add("--max-depth", d(*o.max_depth_m));
  if (o.fps) add("--fps", d(*o.fps));
  if (!o.intrinsics.empty()) add("--intrinsics", o.intrinsics);
  if (!o.color_intrinsics.empty()) add("--color-intrinsics", o.color_intrinsics);
  if (o.depth_scale) add("--depth-scale", d(*o.depth_scale));
  if (o.depth_filter != "none") add("--depth-filter", o.depth_filter);
  if (o.gait_blur) {
    if (o.gait_blur->empty())
      a.push_back("--gait-blur");
    else
      add("--gait-blur", *o.gait_blur);
  }
  return a;
}


std::vector<Method> matrix_methods(const CompareArgs& a) {
  if (!a.plan.empty()) return read_plan(a.plan);
  std::vector<Method> m;
  for (const auto& s : a.selectors)
    for (const auto& f : a.features)
      for (const auto& x : a.matchers) {
        std::string name = s;
        if (a.features.size() > 1) name += "/" + f;
        if (a.matchers.size() > 1) name += "/" + x;
        m.push_back({name, {"--selector", s, "--features", f, "--matcher", x}, "", ""});
      }
  return m;
}

// The plan's or the matrix's methods, each once per value of the sweep when there is one.
std::vector<Method> methods_of(const CompareArgs& a, const std::optional<Sweep>& sweep) {
  std::vector<Method> m = matrix_methods(a);
  if (!sweep) return m;
  return apply_sweep(m, *sweep, a.run_options);
}

// Whether a run with these `ifs run` options fuses its model (--models): all, none, or the IFS
// runs only (the last --selector given, ifs when none is).
bool fuses_model(const std::string& models, const std::vector<std::string>& run_args) {
  if (models != "ifs") return models == "all";
  std::string selector = "ifs";
  for (std::size_t i = 0; i + 1 < run_args.size(); ++i)
    if (run_args[i] == "--selector") selector = run_args[i + 1];
  return selector == "ifs";
}

std::string safe_name(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  return s;
}

// A finished `ifs run` child's figures: wall/cpu/rss and ok/error.
void take_child(RunRow& row, const ChildResult& c, std::chrono::steady_clock::time_point started) {
  const std::string err = (row.dir / "run.err").string();
  row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const rusage& ru = c.usage;
  row.cpu_s = double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  row.peak_rss_mb = double(ru.ru_maxrss) / 1024.0;
  row.ok = c.succeeded();
  if (!row.ok) {
    row.error = failure_reason(slurp(err));
    if (row.error.empty())
      row.error = WIFSIGNALED(c.status) ? "killed by signal " + std::to_string(WTERMSIG(c.status)) : "failed";
  }
}

// Runs every row's `ifs run` (args[i] for rows[i]), `jobs` child processes at a time; `done`
// sees each as it ends. Each child's CPU time and peak RSS are its own (wait4), its wall time
// from its start to its end.
void run_children(std::vector<RunRow>& rows, const std::vector<std::vector<std::string>>& args, unsigned jobs,
                  const std::function<void()>& done) {
  using Clock = std::chrono::steady_clock;
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;
  std::size_t next = 0;
  const InterruptGuard guard;  // SIGINT / SIGTERM: the children are stopped, not orphaned
  try {
    while (next < rows.size() || !running.empty()) {
      while (next < rows.size() && running.size() < std::max(1u, jobs)) {
        const RunRow& r = rows[next];
        const pid_t pid = spawn_self(args[next], (r.dir / "run.out").string(), (r.dir / "run.err").string());
        running.emplace(pid, std::make_pair(next++, Clock::now()));
      }
      pid_t which = -1;
      const ChildResult c = wait_child(-1, &which);
      const auto it = running.find(which);
      if (it == running.end()) continue;  // (not one of ours)
      take_child(rows[it->second.first], c, it->second.second);
      running.erase(it);
      done();
    }
  } catch (const Interrupted& i) {
    // Pass the signal on to the runs still going, wait for them, and say what was stopped.
    std::string stopped;
    for (const auto& [pid, row] : running) {
      stop_child(pid, i.signal);
      stopped += (stopped.empty() ? "" : ", ") + rows[row.first].input_name + " / " + rows[row.first].method;
    }
    throw interrupted_by(i.signal, ": " + std::to_string(running.size()) + " run(s) stopped (" + stopped + "), " +
                                       std::to_string(rows.size() - next) + " not started; the tables were not written");
  }
}

std::string fmt(double v, int digits = 3) {
  if (std::isnan(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// ---- the report ------------------------------------------------------------------------

struct Series {
  std::string label;
  Trajectory aligned;
  std::vector<double> t_s, err_m;
};

std::pair<int, int> main_axes(const Trajectory& t) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e18), hi = -lo;
  for (const auto& p : t) lo = lo.cwiseMin(p.T_world_camera.translation()), hi = hi.cwiseMax(p.T_world_camera.translation());
  const Eigen::Vector3d ext = hi - lo;
  int a = 0, b = 1;
  if (ext(2) > ext(a) && ext(2) > ext(b)) (ext(a) < ext(b) ? a : b) = 2;
  if (a > b) std::swap(a, b);
  return {a, b};
}

std::vector<std::pair<double, double>> project(const Trajectory& t, int a, int b) {
  std::vector<std::pair<double, double>> v;
  for (const auto& p : t) v.emplace_back(p.T_world_camera.translation()(a), p.T_world_camera.translation()(b));
  return v;
}

std::vector<std::pair<double, double>> oblique(const Trajectory& t) {
  std::vector<std::pair<double, double>> v;
  for (const auto& p : t) {
    const Eigen::Vector3d x = p.T_world_camera.translation();
    v.emplace_back(x.x() - 0.6 * x.z(), x.y() - 0.35 * x.z());  // a cabinet projection of the 3D path
  }
  return v;
}

// The first paper's Figure 4 (a window's inlier histogram, local maxima, the chosen frame) and
// Figure 3 (inliers over time, selected frames marked), from one IFS run's windows and frames.
std::string ifs_figures(const RunRecord& rec) {
  std::string html;
  const std::vector<WindowRecord>& windows = rec.windows;
  const auto furthest = [](const WindowRecord& w) {
    return w.selection.rule == Selection::Rule::kFurthestMaximum;
  };
  std::vector<std::size_t> picks;
  for (std::size_t i = 0; i < windows.size() && picks.size() < 3; ++i)
    if (furthest(windows[i]) && (picks.empty() || i >= picks.back() + windows.size() / 4)) picks.push_back(i);
  // Verification: candidates no witness confirmed (rejected, or registered to none of the
  // witnesses tried). Show one window where that happened too.
  auto passed_over = [](const WindowRecord& w) {
    std::vector<std::size_t> out;
    for (const auto& c : w.selection.checks)
      if (!(c.registered && c.agreed)) out.push_back(w.frame_indices[c.candidate]);
    return out;
  };
  auto shows_rejection = [&](std::size_t i) {
    return furthest(windows[i]) && !passed_over(windows[i]).empty();
  };
  if (std::none_of(picks.begin(), picks.end(), shows_rejection))
    for (std::size_t i = 0; i < windows.size(); ++i)
      if (shows_rejection(i)) {
        picks.push_back(i);
        break;
      }
  const auto contains = [](const std::vector<std::size_t>& v, std::size_t x) {
    return std::find(v.begin(), v.end(), x) != v.end();
  };
  for (std::size_t wi : picks) {
    const WindowRecord& w = windows[wi];
    std::vector<std::pair<double, double>> all, maxima, chosen, rejected;
    std::vector<std::size_t> lm;
    for (std::size_t m : w.selection.local_maxima) lm.push_back(w.frame_indices[m]);
    const std::vector<std::size_t> unconfirmed = passed_over(w);
    for (std::size_t k = 0; k < w.frame_indices.size(); ++k) {
      const std::size_t fi = w.frame_indices[k];
      const double v = std::max(0.0, double(w.inliers[k]));
      const double f = double(fi);
      if (w.chosen_frame_index == fi) chosen.emplace_back(f, v);
      else if (contains(unconfirmed, fi)) rejected.emplace_back(f, v);
      else if (contains(lm, fi)) maxima.emplace_back(f, v);
      else all.emplace_back(f, v);
    }
    const std::string origin = std::to_string(w.origin_frame_index);
    SvgPlot p(520, 260, "Window of origin " + origin + ": inlier histogram (Fig. 4)", "frame", "inliers");
    p.fit({all, maxima, chosen, rejected, {{double(w.origin_frame_index), 0.0}}});
    double step = 1.0;
    if (all.size() + maxima.size() + chosen.size() + rejected.size() > 1) {
      std::vector<double> xs;
      for (const auto* s : {&all, &maxima, &chosen, &rejected})
        for (const auto& q : *s) xs.push_back(q.first);
      std::sort(xs.begin(), xs.end());
      step = xs[1] - xs[0];
    }
    p.bars(all, 0.8 * step, "#9ab", "inliers");
    p.bars(maxima, 0.8 * step, "#d62728", "local maxima");
    if (!rejected.empty()) p.bars(rejected, 0.8 * step, "#ff7f0e", "not confirmed by a witness");
    p.bars(chosen, 0.8 * step, "#2ca02c", "chosen (furthest above threshold, confirmed)");
    p.hline(w.selection.threshold, "#555", "threshold " + fmt(w.selection.threshold, 3));
    html += p.str();
  }
  std::vector<std::pair<double, double>> inl, sel;
  for (const FrameRecord& f : rec.frames) {
    const double idx = double(f.frame_index), n = double(f.inliers);
    if (n >= 0) inl.emplace_back(idx, n);
    if (f.selected) sel.emplace_back(idx, std::max(0.0, n));
  }
  SvgPlot p(1040, 260, "Inliers to the current origin over time, selected frames marked (Fig. 3)", "frame", "inliers");
  p.fit({inl, sel});
  p.line(inl, "#9ab", 1.0, "inliers to origin");
  p.markers(sel, "#2ca02c", 2.5, "selected");
  html += p.str();
  return html;
}

// The models of one input's runs: each IFS run's and any other run's that wrote one, as
// pictures; the first kViewersPerInput of them in the interactive viewer too.
void model_sections(std::ostringstream& h, ModelReport& models, const std::vector<RunRow>& rows,
                    const std::string& input, const Trajectory* gt, const std::string& which) {
  std::vector<const RunRow*> shown;
  for (const auto& r : rows)
    if (r.input == input && r.ok &&
        (r.rec->selector == "ifs" || fs::exists(r.dir / "mesh.ply") || fs::exists(r.dir / "map.ply")))
      shown.push_back(&r);
  if (shown.empty()) return;
  h << "<h3>Models</h3>\n<p>The model of each IFS run (--models " << html_escape(which)
    << "; their wall and CPU times include fusing it) and of any other run that wrote one, from above, "
       "from the side and obliquely. The first "
    << kViewersPerInput << " also in an interactive viewer (decimated to at most " << kViewerMaxTriangles
    << " triangles or " << kViewerMaxPoints << " points).</p>\n";
  if (!models.viewer_available()) h << "<p class=\"ifs-viewer-missing\">" << ModelReport::missing_note() << "</p>\n";
  std::string html;
  std::size_t viewers = 0;
  for (const RunRow* r : shown)
    viewers += models.section(html, r->method, r->dir, r->rec->trajectory, gt, viewers < kViewersPerInput);
  h << html;
}

void write_report(const CompareArgs& a, const std::vector<RunRow>& rows,
                  const std::map<std::string, std::optional<Trajectory>>& gts, const std::string& paper_html,
                  const fs::path& path) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>ifs compare</title><style>"
       "body{font-family:sans-serif;margin:24px;color:#222}table{border-collapse:collapse;margin:12px 0}"
       "td,th{border:1px solid #ccc;padding:4px 8px;text-align:right}th{background:#f2f2f2}"
       "td.l{text-align:left}.err{color:#b00}svg.ifs-plot{margin:6px;border:1px solid #eee}</style>\n";
  ModelReport models;
  h << models.head_html() << "</head><body>\n";
  h << "<h1>ifs compare</h1>\n<p>" << rows.size() << " runs; every method reads identical frames (options: "
    << html_escape([&] {
         std::string s;
         for (const auto& x : source_args(a.source)) s += x + " ";
         return s.empty() ? std::string("none") : s;
       }())
    << ").</p>\n";
  if (a.jobs > 1)
    h << "<p>The runs ran " << a.jobs << " at a time (<code>-j " << a.jobs
      << "</code>), each in its own process: their wall times share the cores, so compare their CPU times.</p>\n";
  h << "<h2>Results</h2>\n<table id=\"results\"><tr><th>input</th><th>method</th><th>ATE RMSE [m]</th>"
       "<th>RPE [m/s]</th><th>RPE [deg/s]</th><th>coverage</th><th>consistent</th><th>frames</th><th>keyframes</th><th>segments</th><th>longest segment</th>"
       "<th>wall [s]</th><th>CPU [s]</th><th>CPU load</th><th>peak RSS [MB]</th><th>status</th></tr>\n";
  for (const auto& r : rows) {
    h << "<tr><td class=\"l\">" << html_escape(r.input_name) << "</td><td class=\"l\">" << html_escape(r.method) << "</td>";
    h << "<td>" << fmt(r.fig.ate_rmse_m, 4) << "</td><td>" << fmt(r.rpe_m_per_s.value_or(NAN), 4)
      << "</td><td>" << fmt(r.rpe_deg_per_s.value_or(NAN), 2) << "</td><td>" << fmt(100 * r.coverage.value_or(NAN), 1)
      << "%</td><td>" << fmt(100 * r.consistent.value_or(NAN), 1) << "%</td><td>" << fmt(r.fig.frames, 0)
      << "</td><td>" << fmt(r.fig.keyframes, 0) << "</td><td>"
      << fmt(r.fig.segments, 0) << "</td><td>"
      << fmt(100 * r.fig.longest_segment, 1) << "%</td><td>" << fmt(r.wall_s, 2) << "</td><td>"
      << fmt(r.cpu_s, 2) << "</td><td>" << fmt(r.wall_s > 0 ? 100 * r.cpu_s / r.wall_s : NAN, 0) << "%</td><td>"
      << fmt(r.peak_rss_mb, 0) << "</td><td class=\"l" << (r.ok ? "" : " err") << "\">"
      << (r.ok ? "ok" : html_escape(r.error)) << "</td></tr>\n";
  }
  h << "</table>\n<p>coverage: the share of the ground-truth path that the longest segment spans; consistent: that "
       "of the longest stretch of keyframes whose every step agrees with the ground truth's within "
    << kConsistentStepM << " m and " << kConsistentStepDeg << " deg (a wrong registration inside a segment ends it "
       "as a break does).</p>\n";
  h << paper_html;
  h << "<h2>Process times (Table 2)</h2>\n<table id=\"times\"><tr><th>input</th><th>method</th>"
       "<th>total [s]</th><th>decode</th><th>features</th><th>matching</th><th>RANSAC</th><th>selection</th><th>fps</th></tr>\n";
  for (const auto& r : rows) {
    if (!r.ok) continue;
    h << "<tr><td class=\"l\">" << html_escape(r.input_name) << "</td><td class=\"l\">" << html_escape(r.method) << "</td>";
    const Figures& f = r.fig;
    for (double v : {f.total_s, f.decode_s, f.features_s, f.matching_s, f.ransac_s, f.selection_s, f.fps})
      h << "<td>" << fmt(v, 2) << "</td>";
    h << "</tr>\n";
  }
  h << "</table>\n";

  for (const auto& in : a.inputs) {
    const std::string name = fs::path(in).filename().string();
    h << "<h2>" << html_escape(name) << "</h2>\n";
    const auto& gt = gts.at(in);
    std::vector<Series> series;
    for (const auto& r : rows) {
      if (r.input != in || !r.ok || !gt) continue;
      try {
        const ApeResult ape = absolute_pose_error(*gt, r.rec->trajectory);
        Series s;
        s.label = r.method;
        for (std::size_t k = 0; k < ape.data.est_aligned.size(); ++k) {
          s.aligned.push_back(ape.data.t_est_s[k], ape.data.est_aligned[k]);
          s.t_s.push_back(ape.data.t_est_s[k]);
          s.err_m.push_back(ape.errors_m[k]);
        }
        series.push_back(std::move(s));
      } catch (const std::exception&) {
        // an estimate that cannot be aligned is listed in the table, not drawn
      }
    }
    if (gt && !series.empty()) {
      // The ground truth over the time the runs cover (an input may be a --first/--last range).
      double t0 = 1e300, t1 = -1e300;
      for (const auto& s : series)
        if (!s.t_s.empty()) t0 = std::min(t0, s.t_s.front()), t1 = std::max(t1, s.t_s.back());
      Trajectory gt_span;
      for (const auto& p : *gt)
        if (p.timestamp_s >= t0 - 0.02 && p.timestamp_s <= t1 + 0.02) gt_span.push_back(p);
      if (gt_span.size() < 2) gt_span = *gt;
      const auto [ax, bx] = main_axes(gt_span);
      const char* names = "xyz";
      SvgPlot top(520, 440, "Trajectories from above (aligned to the ground truth)", std::string(1, names[ax]) + " [m]",
                  std::string(1, names[bx]) + " [m]");
      std::vector<std::vector<std::pair<double, double>>> all = {project(gt_span, ax, bx)};
      for (const auto& s : series) all.push_back(project(s.aligned, ax, bx));
      top.fit(all, true);
      top.line(all[0], "#000", 2.0, "ground truth");
      for (std::size_t i = 0; i < series.size(); ++i) top.line(all[i + 1], series_color(i), 1.3, series[i].label);
      SvgPlot iso(520, 440, "3D view (cabinet projection)", "", "");
      std::vector<std::vector<std::pair<double, double>>> all3 = {oblique(gt_span)};
      for (const auto& s : series) all3.push_back(oblique(s.aligned));
      iso.fit(all3, true);
      iso.line(all3[0], "#000", 2.0, "ground truth");
      for (std::size_t i = 0; i < series.size(); ++i) iso.line(all3[i + 1], series_color(i), 1.3, series[i].label);
      SvgPlot err(1040, 260, "Position error along the trajectory (after alignment)", "time [s]", "error [m]");
      std::vector<std::vector<std::pair<double, double>>> es;
      for (const auto& s : series) {
        std::vector<std::pair<double, double>> e;
        for (std::size_t k = 0; k < s.t_s.size(); ++k) e.emplace_back(s.t_s[k], s.err_m[k]);
        es.push_back(std::move(e));
      }
      err.fit(es);
      for (std::size_t i = 0; i < es.size(); ++i) err.line(es[i], series_color(i), 1.3, series[i].label);
      h << top.str() << iso.str() << err.str();
    } else {
      h << "<p>No ground truth, or no method produced a trajectory: no trajectory plots.</p>\n";
    }
    for (const auto& r : rows)
      if (r.input == in && r.ok && r.rec->selector == "ifs") {
        h << "<h3>IFS: " << html_escape(r.method) << "</h3>\n" << ifs_figures(*r.rec);
        break;
      }
    model_sections(h, models, rows, in, gt ? &*gt : nullptr, a.models);
  }
  h << model_images_script() << "</body></html>\n";
  write_file(path, [&](std::ostream& out) { out << h.str(); });
}

// The frames the run read (its frames.csv): frame index -> timestamp; the coverages are shares
// of the ground-truth path between the first and the last of them.
std::map<std::size_t, double> frame_times(const RunRecord& rec) {
  std::map<std::size_t, double> t_of;
  for (const auto& f : rec.frames) t_of[f.frame_index] = f.timestamp_s;
  return t_of;
}

// The fraction of the ground-truth path (over the frames the run read) that its longest
// segment spans: how much of the route one consistent model covers.
std::optional<double> coverage_of(const RunRecord& rec, const std::map<std::size_t, double>& t_of,
                                  const Trajectory& gt) {
  if (t_of.size() < 2) return std::nullopt;
  std::vector<TimeSpan> segments;
  for (const auto& seg : rec.summary.segments) {
    const auto a = t_of.find(seg.first_frame), b = t_of.find(seg.last_frame);
    if (a != t_of.end() && b != t_of.end()) segments.push_back({a->second, b->second});
  }
  return coverage(gt, {t_of.begin()->second, t_of.rbegin()->second}, segments);
}

// The fraction of the ground-truth path (over the frames the run read) that its longest
// consistent stretch spans (longest_consistent_stretch over the keyframes), over the back-end's
// pieces where it ran (segments it re-joined count as one), else over the segments.
std::optional<double> consistent_coverage_of(const RunRecord& rec, const std::map<std::size_t, double>& t_of,
                                             const Trajectory& gt) {
  if (t_of.size() < 2) return std::nullopt;
  std::map<long long, int> segment_at;  // keyframe timestamp [us] -> segment
  for (const auto& k : rec.keyframes) segment_at[std::llround(k.timestamp_s * 1e6)] = k.piece.value_or(k.segment);
  std::vector<int> segment_of;
  for (const auto& p : rec.trajectory) {
    const auto it = segment_at.find(std::llround(p.timestamp_s * 1e6));
    if (it == segment_at.end()) return std::nullopt;  // keyframes.txt and trajectory.tum disagree
    segment_of.push_back(it->second);
  }
  return consistent_coverage(gt, {t_of.begin()->second, t_of.rbegin()->second}, rec.trajectory, segment_of);
}

// Where an input's marks are when it has them: a folder's marks.txt (`ifs synth hallway` writes
// one), a recording's FILE.marks.txt beside it (`ifs record --marks`, with positions surveyed).
std::optional<fs::path> marks_file_of(const std::string& input) {
  const fs::path in(input);
  for (const fs::path& p : {in / "marks.txt", fs::path(input + ".marks.txt")})
    if (fs::is_regular_file(p)) return p;
  return std::nullopt;
}

// Inputs without marks but with ground truth are measured at the ground truth's position at
// every kGroundTruthMarkEvery-th frame (by frame index) the run read.
constexpr std::size_t kGroundTruthMarkEvery = 100;
// The marks are aligned onto in SE(3): with fewer than this many the alignment would absorb
// most of the deviation it is to measure (three marks fix six degrees of freedom from nine
// coordinates), and the table has no figure.
constexpr std::size_t kMinMarks = 5;

// A run's deviation at each mark (frames.tum, or its keyframes where an older run has no
// frames.tum; aligned onto the marks in SE(3)), when every mark found a pose; the row's
// marks_source says where the marks came from, or why there is no figure.
void measure_marks(RunRow& r, const std::map<std::size_t, double>& t_of,
                   const std::optional<std::vector<Mark>>& file_marks, const Trajectory* gt) {
  std::vector<Mark> marks;
  if (file_marks) {
    marks = *file_marks;
  } else if (gt) {
    for (const auto& [index, t] : t_of) {
      if (index % kGroundTruthMarkEvery != 0) continue;
      const std::ptrdiff_t i = gt->nearest(t, 0.02);
      if (i >= 0) marks.push_back({index, t, (*gt)[std::size_t(i)].T_world_camera.translation()});
    }
    r.marks_source = "ground truth at every " + std::to_string(kGroundTruthMarkEvery) + "th frame";
  }
  if (marks.size() < kMinMarks) {
    if (!file_marks && gt) r.marks_source += ": fewer than " + std::to_string(kMinMarks) + " marks";
    return;
  }
  WaypointOptions o;
  o.est_name = (r.dir / "frames.tum").string();
  try {
    const WaypointDeviation d = waypoint_deviation(marks, r.rec->frame_trajectory ? *r.rec->frame_trajectory : r.rec->trajectory, t_of, o);
    if (!d.unmatched.empty()) {
      r.marks_source += ": " + std::to_string(d.unmatched.size()) + " of " + std::to_string(marks.size()) + " marks without a pose";
      return;
    }
    std::vector<double> e;
    for (const MarkDeviation& m : d.marks) e.push_back(m.error_m);
    r.mark_deviation_m = std::move(e);
  } catch (const std::exception& e) {
    r.marks_source += std::string(": ") + e.what();
  }
}

// A label per input, unique among them: the folder's name, with as many parent folders as it
// takes to tell inputs of the same name apart (7-Scenes' chess/seq-01 and fire/seq-01), and
// " (2)", " (3)" for an input given twice.
std::vector<std::string> input_labels(const std::vector<std::string>& inputs) {
  std::vector<std::vector<std::string>> parts;  // path components, last first
  for (const auto& in : inputs) {
    std::vector<std::string> p;
    for (const auto& c : fs::path(in).lexically_normal()) {
      const std::string s = c.string();
      if (!s.empty() && s != "/" && s != ".") p.push_back(s);
    }
    std::reverse(p.begin(), p.end());
    if (p.empty()) p.push_back(in);
    parts.push_back(std::move(p));
  }
  std::vector<std::size_t> depth(inputs.size(), 1);
  auto label = [&](std::size_t i) {
    std::string s;
    for (std::size_t k = std::min(depth[i], parts[i].size()); k-- > 0;) s += (s.empty() ? "" : "/") + parts[i][k];
    return s;
  };
  for (bool grew = true; grew;) {
    grew = false;
    for (std::size_t i = 0; i < inputs.size(); ++i)
      for (std::size_t j = i + 1; j < inputs.size(); ++j)
        if (label(i) == label(j))
          for (std::size_t k : {i, j})
            if (depth[k] < parts[k].size()) ++depth[k], grew = true;
  }
  std::vector<std::string> out;
  std::map<std::string, int> seen;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const std::string l = label(i);
    const int n = ++seen[l];
    out.push_back(n == 1 ? l : l + " (" + std::to_string(n) + ")");
  }
  return out;
}

void run_compare(const CompareArgs& a) {
  if (a.inputs.empty()) throw InvalidArgument("ifs compare needs at least one INPUT");
  const std::optional<Sweep> sweep =
      a.sweep.empty() ? std::nullopt : std::optional<Sweep>(parse_sweep(a.sweep, run_option_type));
  const std::vector<Method> methods = methods_of(a, sweep);
  // `base` then the `ifs run` options of method `m`: the source's, --run-option's, its own.
  const std::vector<std::string> source = source_args(a.source);
  // ({input_name} in them: that of the input they run on.)
  auto with_options = [&](std::vector<std::string> base, const Method& m, const std::string& input) {
    for (const auto* list : {&source, &a.run_options, &m.args}) base.insert(base.end(), list->begin(), list->end());
    return with_input_name(std::move(base), input);
  };
  // Every method's `ifs run` arguments checked before anything runs: a typo in --selectors,
  // --features, --run-option or the plan is a usage error, not a table of failed runs.
  {
    std::set<std::string> names;
    for (const auto& m : methods) {
      if (!names.insert(m.name).second) throw InvalidArgument("method '" + m.name + "' is named twice");
      const std::vector<std::string> args = with_options({a.inputs.front(), "--out", a.out_dir}, m, a.inputs.front());
      try {
        check_run_arguments(args);
      } catch (const InvalidArgument& e) {
        throw InvalidArgument("method '" + m.name + "': " + e.what());
      }
    }
  }
  const fs::path dir(a.out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw OutputError(a.out_dir, "cannot create output folder");

  std::map<std::string, std::optional<Trajectory>> gts;
  std::map<std::string, std::optional<std::vector<Mark>>> marks;
  std::map<std::string, std::string> marks_names;
  for (const auto& in : a.inputs) {
    const auto src = open_input(in, a.source);  // fails here, once, for an unreadable input
    gts[in] = src->ground_truth() ? std::optional<Trajectory>(*src->ground_truth()) : std::nullopt;
    if (const auto file = marks_file_of(in)) {  // a bad marks file: an error here, before any run
      marks[in] = read_marks(file->string());
      marks_names[in] = file->string();
    }
  }

  std::vector<RunRow> rows;
  std::vector<std::vector<std::string>> child_args;
  const std::vector<std::string> labels = input_labels(a.inputs);
  for (std::size_t i = 0; i < a.inputs.size(); ++i) {
    const std::string& in = a.inputs[i];
    const std::string& in_name = labels[i];
    for (const auto& m : methods) {
      RunRow r;
      r.input = in;
      r.input_name = in_name;
      r.method = m.name;
      r.base_method = m.base, r.sweep_value = m.sweep_value;
      r.dir = dir / "runs" / safe_name(in_name) / safe_name(m.name);
      fs::create_directories(r.dir);
      std::vector<std::string> args = with_options({"run", in, "--out", r.dir.string(), "--quiet"}, m, in);
      if (!fuses_model(a.models, args)) args.push_back("--no-map");
      rows.push_back(std::move(r));
      child_args.push_back(std::move(args));
    }
  }
  Progress progress("compare", rows.size());
  std::size_t done = 0;
  run_children(rows, child_args, a.jobs, [&] { progress.update(++done); });
  for (RunRow& r : rows) {
    if (r.ok) {
      try {
        r.rec = read_run_record(r.dir.string());
        r.fig = figures_of(*r.rec);
      } catch (const InputError& e) {
        r.ok = false;
        r.error = e.what();
      }
    }
    if (!r.ok) continue;
    const auto t_of = frame_times(*r.rec);
    if (gts[r.input]) {
      const Trajectory& gt = *gts[r.input];
      r.coverage = coverage_of(*r.rec, t_of, gt);
      try {
        RpeOptions o;
        o.delta = 1.0;
        o.unit = DeltaUnit::kSeconds;
        const RpeResult rpe = relative_pose_error(gt, r.rec->trajectory, o);
        r.rpe_m_per_s = rpe.translation.rmse;
        r.rpe_deg_per_s = rpe.rotation_deg.rmse;
      } catch (const std::exception&) {
        // too few keyframes a second apart: no RPE
      }
      r.consistent = consistent_coverage_of(*r.rec, t_of, gt);
    }
    r.marks_source = marks_names.count(r.input) ? marks_names[r.input] : "";
    measure_marks(r, t_of, marks[r.input], gts[r.input] ? &*gts[r.input] : nullptr);
  }
  progress.finish();

  // Table I and Fig. 8 of the evaluation paper.
  std::vector<TableRun> table_runs;
  for (const RunRow& r : rows) table_runs.push_back(table_run(r));
  const std::vector<TableRow> table_rows = table_one(table_runs);
  const Figure8 fig8 = figure_eight(table_runs);

  // Tables: CSV, JSON, Markdown.
  json all = json::array();
  std::ostringstream csv, md;
  csv << "input,method,status,ate_rmse_m,rpe_m_per_s,rpe_deg_per_s,coverage,consistent_coverage,frames,keyframes,segments,breaks,"
         "longest_segment_fraction,wall_s,cpu_s,cpu_load_pct,peak_rss_mb,decode_s,features_s,matching_s,ransac_s,"
         "selection_s,odometry_ate_rmse_m,loop_candidates,loops_accepted,loops_removed,joins,pieces,error\n";
  md << "| input | method | ATE RMSE [m] | odometry ATE [m] | RPE [m/s] | coverage | consistent | frames | keyframes | "
        "segments | pieces | loops kept / candidates | joins | longest segment | wall [s] | CPU [s] | CPU load | "
        "peak RSS [MB] | status |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RunRow& r = rows[i];
    const double load = r.wall_s > 0 ? 100 * r.cpu_s / r.wall_s : NAN;
    json j = {{"input", r.input},   {"input_name", r.input_name},   {"method", r.method},           {"ok", r.ok},
              {"error", r.error},   {"wall_s", r.wall_s},           {"cpu_s", r.cpu_s},
              {"cpu_load_pct", load}, {"peak_rss_mb", r.peak_rss_mb}, {"run_dir", r.dir.string()}};
    j["ate_rmse_m"] = r.rec && r.rec->ate ? json(r.rec->ate->rmse_m) : json(nullptr);
    j["rpe_m_per_s"] = r.rpe_m_per_s ? json(*r.rpe_m_per_s) : json(nullptr);
    j["rpe_deg_per_s"] = r.rpe_deg_per_s ? json(*r.rpe_deg_per_s) : json(nullptr);
    j["coverage"] = r.coverage ? json(*r.coverage) : json(nullptr);
    j["consistent_coverage"] = r.consistent ? json(*r.consistent) : json(nullptr);
    if (!r.sweep_value.empty()) j["sweep"] = {{"option", sweep->option}, {"value", r.sweep_value}, {"base", r.base_method}};
    j["robustness"] = [&] {
      switch (hold_of(table_runs[i])) {
        case Hold::kHeld: return "held";
        case Hold::kPartial: return "partial";
        default: return "lost";
      }
    }();
    if (r.mark_deviation_m) {
      j["marks"] = {{"source", r.marks_source},
                    {"deviation_m", *r.mark_deviation_m},
                    {"cumulated_m", std::accumulate(r.mark_deviation_m->begin(), r.mark_deviation_m->end(), 0.0)}};
    }
    if (r.ok) {  // as the run's run.json has them
      const json run = json::parse(run_json_text(*r.rec));
      for (const char* k : {"counts", "times", "longest_segment_fraction", "parameters"}) j[k] = run[k];
      if (run.contains("backend")) j["backend"] = run["backend"];
    }
    all.push_back(j);
    std::string err = r.error;
    std::replace(err.begin(), err.end(), ',', ';');
    csv << r.input_name << ',' << r.method << ',' << (r.ok ? "ok" : "failed") << ','
        << fmt(r.fig.ate_rmse_m, 6) << ',' << fmt(r.rpe_m_per_s.value_or(NAN), 6) << ','
        << fmt(r.rpe_deg_per_s.value_or(NAN), 4) << ',' << fmt(r.coverage.value_or(NAN), 4) << ','
        << fmt(r.consistent.value_or(NAN), 4) << ','
        << fmt(r.fig.frames, 0) << ','
        << fmt(r.fig.keyframes, 0) << ',' << fmt(r.fig.segments, 0) << ','
        << fmt(r.fig.breaks, 0) << ',' << fmt(r.fig.longest_segment, 4)
        << ',' << fmt(r.wall_s, 3) << ',' << fmt(r.cpu_s, 3) << ',' << fmt(load, 1) << ',' << fmt(r.peak_rss_mb, 1);
    for (double v : {r.fig.decode_s, r.fig.features_s, r.fig.matching_s, r.fig.ransac_s, r.fig.selection_s})
      csv << ',' << fmt(v, 3);
    const BackendSummary* be = r.rec && r.rec->backend ? &*r.rec->backend : nullptr;
    const double odo = be && be->odometry_ate ? be->odometry_ate->rmse_m : NAN;
    csv << ',' << fmt(odo, 6);
    for (double v : {be ? double(be->loop_candidates) : NAN, be ? double(be->loops_accepted) : NAN,
                     be ? double(be->loops_removed) : NAN, be ? double(be->joins) : NAN, be ? double(be->pieces) : NAN})
      csv << ',' << fmt(v, 0);
    csv << ',' << err << '\n';
    md << "| " << r.input_name << " | " << r.method << " | " << fmt(r.fig.ate_rmse_m, 4) << " | " << fmt(odo, 4) << " | "
       << fmt(r.rpe_m_per_s.value_or(NAN), 4) << " | " << fmt(100 * r.coverage.value_or(NAN), 1) << "% | "
       << fmt(100 * r.consistent.value_or(NAN), 1) << "% | "
       << fmt(r.fig.frames, 0) << " | "
       << fmt(r.fig.keyframes, 0) << " | " << fmt(r.fig.segments, 0) << " | "
       << (be ? std::to_string(be->pieces) : std::string("-")) << " | "
       << (be ? std::to_string(be->loops_accepted) + " / " + std::to_string(be->loop_candidates) : std::string("-"))
       << " | " << (be ? std::to_string(be->joins) : std::string("-")) << " | "
       << fmt(100 * r.fig.longest_segment, 1) << "% | " << fmt(r.wall_s, 2) << " | "
       << fmt(r.cpu_s, 2) << " | " << fmt(load, 0) << "% | " << fmt(r.peak_rss_mb, 0) << " | "
       << (r.ok ? std::string("ok") : "failed: " + r.error) << " |\n";
  }
  md << "\n## Table I (the evaluation paper's columns)\n\n" << table_one_markdown(table_rows, fig8);
  if (a.jobs > 1)
    md << "\nThe runs ran " << a.jobs << " at a time (-j " << a.jobs
       << "), each in its own process: their wall times share the cores, so compare their CPU times.\n";
  write_file(dir / "results.json", [&](std::ostream& out) { out << all.dump(2) << '\n'; });
  write_file(dir / "results.csv", [&](std::ostream& out) { out << csv.str(); });
  write_file(dir / "results.md", [&](std::ostream& out) { out << md.str(); });
  std::string paper_html = table_one_html(table_rows, fig8);
  if (sweep) paper_html += sweep_section(*sweep, rows, a.inputs);
  write_report(a, rows, gts, paper_html, dir / "report.html");
  std::size_t failed = 0;
  for (const auto& r : rows) failed += !r.ok;
  std::printf("%zu runs (%zu failed); wrote %s\n", rows.size(), failed, (dir / "report.html").string().c_str());
  if (failed > 0)
    throw CommandFailed(3, std::to_string(failed) + " of " + std::to_string(rows.size()) +
                               " runs failed (the tables say why: " + (dir / "results.md").string() + ")");
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Run a matrix of methods on identical frames; tables (md, csv, json) and an HTML report. Every method's "
      "arguments are checked first (exit 2); exit 3 when a run failed (the tables say why)");
  cmd->add_option("INPUT", a->inputs, "Data-set folders or .oni files")->required();
  cmd->add_option("--out", a->out_dir, "Output folder (results.md/.csv/.json, report.html, runs/)")->required();
  cmd->add_option("-j,--jobs", a->jobs,
                  "Runs at once, each in its own process (wall times then share the cores: compare CPU times)")
      ->capture_default_str()
      ->check(whole(1, 64));
  cmd->add_option("--sweep", a->sweep,
                  "OPTION=FROM:TO:STEP: every method once per value of a numeric `ifs run` option (e.g. "
                  "ransac-threshold=0.03:0.065:0.005, dense-points=1000:5000:1000, loop-every=20:40:20), with plots "
                  "against the value in the report");
  cmd->add_option("--plan", a->plan, "JSON plan: {\"methods\": [{\"name\": ..., \"args\": [ifs run options]}]}");
  cmd->add_option("--selectors", a->selectors, "Selectors to run (without --plan)")->delimiter(',')->capture_default_str();
  cmd->add_option("--features", a->features, "Feature types to run (without --plan)")->delimiter(',')->capture_default_str();
  cmd->add_option("--matchers", a->matchers, "Matchers to run (without --plan)")->delimiter(',')->capture_default_str();
  cmd->add_option("--run-option", a->run_options, "An extra `ifs run` option for every method (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--models", a->models,
                  "Runs that fuse their model (mesh.ply, or map.ply with --run-option --model --run-option cloud), "
                  "which the report shows: ifs (the IFS runs) | all | none")
      ->check(CLI::IsMember({"ifs", "all", "none"}))
      ->capture_default_str();
  cmd->add_flag_callback("--map", [a] { a->models = "all"; }, "Every run fuses its model (--models all; slower)");
  add_source_options(*cmd, a->source);
  cmd->callback([a] { run_compare(*a); });
}

}  // namespace ifs::cli
