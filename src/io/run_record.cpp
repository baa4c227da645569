// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The run folder's files: writers (the byte format `ifs run` has always written) and readers.
#include <ifs/io/g2o.hpp>
#include <ifs/io/run_record.hpp>

#include <algorithm>
#include <limits>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include <ifs/core/error.hpp>
#include <ifs/eval/alignment.hpp>
#include <ifs/io/atomic_write.hpp>
#include <ifs/io/line_reader.hpp>
#include <ifs/io/tum_io.hpp>

namespace ifs {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kTrajectoryHeader = "# ifs run: keyframe poses T_world_camera, selector ";
constexpr const char* kKeyframesHeader =
    "# frame_index timestamp_s segment inliers_to_reference rmse_m path reference_frame sigma_m piece";
constexpr const char* kFramesHeader = "index,timestamp,inliers,valid,selected,sharpness,features,segment,pose";
constexpr const char* kFramesHeaderV2 = "index,timestamp,inliers,valid,selected,sharpness,features,segment";  // schema <= 2
constexpr const char* kFrameTrajectoryHeader =
    "# ifs run: a pose T_world_camera for every frame placed; frames.csv's column pose says how:\n"
    "#   keyframe: its final pose (trajectory.tum's line); registered: its own registration to its reference\n"
    "#   keyframe composed with that keyframe's final pose; interpolated: no valid registration, SE(3)-interpolated\n"
    "#   (translation linear, rotation slerp, by time) between the nearest placed frames of its segment;\n"
    "#   none (no line): in no segment, or past the last placed frame of its segment\n"
    "# timestamp tx ty tz qx qy qz qw\n";
constexpr const char* kWindowsHeader = "origin,threshold,chosen,rule,local_maxima,histogram,checks,backtrack";
constexpr const char* kMatrixHeader = "from,to,inliers";
constexpr const char* kLoopsHeader = "from,to,source,score,inliers,overlap,accepted,join,removed,reason";

// ---- writing ---------------------------------------------------------------------------

void write_keyframes(std::ostream& out, const std::vector<KeyframeRow>& rows) {
  out << kKeyframesHeader << '\n';
  for (const auto& k : rows) {
    out << k.frame_index << ' ' << std::fixed << std::setprecision(6) << k.timestamp_s << ' ' << k.segment
        << ' ' << k.inliers << ' ' << k.rmse_m << ' ' << k.path << ' '
        << (k.reference_frame_index ? std::to_string(*k.reference_frame_index) : "-") << ' ';
    if (k.sigma_m)
      out << std::setprecision(4) << *k.sigma_m;
    else
      out << '-';
    out << ' ' << (k.piece ? std::to_string(*k.piece) : "-") << '\n';
  }
}

void write_frames(std::ostream& out, std::vector<FrameRecord> frames) {
  std::sort(frames.begin(), frames.end(),
            [](const FrameRecord& x, const FrameRecord& y) { return x.frame_index < y.frame_index; });
  out << kFramesHeader << '\n';
  for (const auto& f : frames)
    out << f.frame_index << ',' << std::fixed << std::setprecision(6) << f.timestamp_s << ',' << f.inliers
        << ',' << int(f.valid) << ',' << int(f.selected) << ',' << std::setprecision(3) << f.sharpness << ','
        << f.features << ',' << f.segment << ',' << placement_name(f.placement) << '\n';
}

void write_windows(std::ostream& out, const std::vector<WindowRecord>& windows) {
  out << kWindowsHeader << '\n';
  for (const auto& w : windows) {
    out << w.origin_frame_index << ',' << std::fixed << std::setprecision(3) << w.selection.threshold << ','
        << (w.chosen_frame_index ? std::to_string(*w.chosen_frame_index) : "") << ','
        << rule_name(w.selection.rule) << ',';
    for (std::size_t i = 0; i < w.selection.local_maxima.size(); ++i)
      out << (i ? ";" : "") << w.frame_indices[w.selection.local_maxima[i]];
    out << ',';
    for (std::size_t i = 0; i < w.frame_indices.size(); ++i)
      out << (i ? ";" : "") << w.frame_indices[i] << ':' << w.inliers[i];
    // IFS verification, per candidate checked: frame@witness:metres:degrees:agreed|rejected
    // (the routes' disagreement), or frame:unregistered (to none of the witnesses tried).
    out << ',';
    for (std::size_t i = 0; i < w.selection.checks.size(); ++i) {
      const auto& c = w.selection.checks[i];
      out << (i ? ";" : "") << w.frame_indices[c.candidate];
      if (c.registered)
        out << '@' << w.frame_indices[c.witness] << ':' << std::setprecision(3) << c.translation_m << ':'
            << std::setprecision(2) << c.rotation_deg << ':' << (c.agreed ? "agreed" : "rejected");
      else
        out << ":unregistered";
    }
    out << ',' << int(w.backtrack) << '\n';
  }
}

json parameters_object(const std::string& text) {
  json p = json::parse(text, nullptr, false);
  if (p.is_discarded() || !p.is_object())
    throw InvalidArgument("RunRecord::parameters_json is not a JSON object: '" + text + "'");
  return p;
}

// ---- reading ---------------------------------------------------------------------------

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out(1);
  for (char c : s) {
    if (c == sep)
      out.emplace_back();
    else
      out.back().push_back(c);
  }
  return out;
}

/// A ';'-separated list field: no entries when the field is empty.
std::vector<std::string> split_list(const std::string& s) {
  return s.empty() ? std::vector<std::string>{} : split(s, ';');
}

bool parse_long(const std::string& s, long long& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtoll(s.c_str(), &end, 10);
  return errno == 0 && end == s.c_str() + s.size() && !std::isspace(static_cast<unsigned char>(s[0]));
}

/// The fields of one line of a run file, parsed by column; errors name the file, the line and
/// the column (its name from the file's header).
class Row {
 public:
  Row(std::string file, std::size_t line, std::vector<std::string> names, std::vector<std::string> fields)
      : file_(std::move(file)), line_(line), names_(std::move(names)), fields_(std::move(fields)) {
    if (fields_.size() != names_.size())
      fail("expected " + std::to_string(names_.size()) + " fields, found " + std::to_string(fields_.size()));
  }

  [[noreturn]] void fail(const std::string& message) const { throw InputError(file_, message, line_); }
  [[noreturn]] void bad(std::size_t k, const std::string& expected, const std::string& value) const {
    fail("column '" + names_[k] + "': expected " + expected + ", found '" + excerpt(value) + "'");
  }

  const std::string& text(std::size_t k) const { return fields_[k]; }
  std::size_t size() const noexcept { return fields_.size(); }
  long long integer(std::size_t k, const std::string& value, long long min) const {
    long long v = 0;
    if (!parse_long(value, v) || v < min) bad(k, min >= 0 ? "a whole number >= 0" : "a whole number", value);
    return v;
  }
  long long integer(std::size_t k, long long min = 0) const { return integer(k, fields_[k], min); }
  std::size_t index(std::size_t k, const std::string& value) const {
    return std::size_t(integer(k, value, 0));
  }
  std::size_t index(std::size_t k) const { return index(k, fields_[k]); }
  int signed_int(std::size_t k) const { return int(integer(k, -1000000000LL)); }
  double real(std::size_t k, const std::string& value) const {
    // Any number the writer prints, "nan" and "inf" too.
    char* end = nullptr;
    const double v = value.empty() ? 0.0 : std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size() ||
        std::isspace(static_cast<unsigned char>(value[0])))
      bad(k, "a number", value);
    return v;
  }
  double real(std::size_t k) const { return real(k, fields_[k]); }
  bool flag(std::size_t k) const {
    if (fields_[k] != "0" && fields_[k] != "1") bad(k, "0 or 1", fields_[k]);
    return fields_[k] == "1";
  }

 private:
  std::string file_;
  std::size_t line_;
  std::vector<std::string> names_;
  std::vector<std::string> fields_;
};

std::ifstream open_for_reading(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "cannot open run file");
  return in;
}

/// A CSV run file: the header line (`header`, or one of `older` of earlier schemas, whose rows
/// then have its columns), then one row per line.
void read_csv(const fs::path& file, const std::string& header, const std::function<void(const Row&)>& each,
              const std::vector<std::string>& older = {}) {
  std::ifstream in = open_for_reading(file);
  LineReader lines(in, LineReader::Comments::kKeep);
  const auto next = [&](std::string& line) {
    if (!lines.next(line)) return false;
    if (line.back() == '\r') line.pop_back();
    return true;
  };
  std::string line;
  const bool read = next(line);
  if (!read || (line != header && std::find(older.begin(), older.end(), line) == older.end()))
    throw InputError(file.string(), "expected the header '" + header + "'",
                     std::max<std::size_t>(lines.line_number(), 1));
  const std::vector<std::string> names = split(line, ',');
  while (next(line)) each(Row(file.string(), lines.line_number(), names, split(line, ',')));
}

std::vector<KeyframeRow> read_keyframes(const fs::path& file) {
  std::ifstream in = open_for_reading(file);
  const std::vector<std::string> names = split(std::string(kKeyframesHeader).substr(2), ' ');
  std::vector<KeyframeRow> rows;
  LineReader lines(in);
  for (std::string line; lines.next(line);) {
    if (line.back() == '\r') line.pop_back();
    std::vector<std::string> fields = split(line, ' ');
    // Schema 0 and 1 files have no piece column.
    std::vector<std::string> expected = names;
    if (fields.size() + 1 == names.size()) expected.pop_back();
    const Row r(file.string(), lines.line_number(), std::move(expected), std::move(fields));
    KeyframeRow k;
    k.frame_index = r.index(0);
    k.timestamp_s = r.real(1);
    k.segment = r.signed_int(2);
    k.inliers = r.signed_int(3);
    k.rmse_m = r.real(4);
    k.path = r.text(5);
    if (r.text(6) != "-") k.reference_frame_index = r.index(6);
    if (r.text(7) != "-") k.sigma_m = r.real(7);
    if (r.size() > 8 && r.text(8) != "-") k.piece = r.signed_int(8);
    rows.push_back(std::move(k));
  }
  return rows;
}

FrameRecord frame_of(const Row& r) {
  FrameRecord f;
  f.frame_index = r.index(0);
  f.timestamp_s = r.real(1);
  f.inliers = r.signed_int(2);
  f.valid = r.flag(3);
  f.selected = r.flag(4);
  f.sharpness = r.real(5);
  f.features = r.index(6);
  f.segment = r.signed_int(7);
  if (r.size() > 8) {
    for (auto p : {FramePlacement::kKeyframe, FramePlacement::kRegistered, FramePlacement::kInterpolated,
                   FramePlacement::kNone})
      if (r.text(8) == placement_name(p)) f.placement = p;
    if (r.text(8) != placement_name(f.placement)) r.bad(8, "keyframe, registered, interpolated or none", r.text(8));
  }
  return f;
}

Selection::Rule rule_of(const Row& r, std::size_t k) {
  for (auto rule :
       {Selection::Rule::kFurthestMaximum, Selection::Rule::kFallbackBest, Selection::Rule::kNext,
        Selection::Rule::kStride, Selection::Rule::kManual, Selection::Rule::kDense, Selection::Rule::kNone, Selection::Rule::kEnd})
    if (r.text(k) == rule_name(rule)) return rule;
  r.bad(k, "a selection rule", r.text(k));
}

WindowRecord window_of(const Row& r) {
  WindowRecord w;
  w.origin_frame_index = r.index(0);
  w.selection.threshold = r.real(1);
  for (const std::string& x : split_list(r.text(5))) {
    const auto at = split(x, ':');
    if (at.size() != 2) r.bad(5, "frame:inliers", x);
    w.frame_indices.push_back(r.index(5, at[0]));
    w.inliers.push_back(int(r.integer(5, at[1], -1000000000LL)));
  }
  // Window positions of frames named in the other columns.
  const auto position = [&](std::size_t k, const std::string& frame) {
    const std::size_t f = r.index(k, frame);
    const auto it = std::find(w.frame_indices.begin(), w.frame_indices.end(), f);
    if (it == w.frame_indices.end()) r.bad(k, "a frame of the histogram", frame);
    return std::size_t(it - w.frame_indices.begin());
  };
  if (!r.text(2).empty()) {
    w.chosen_frame_index = r.index(2);
    const auto it = std::find(w.frame_indices.begin(), w.frame_indices.end(), *w.chosen_frame_index);
    if (it != w.frame_indices.end()) w.selection.chosen = std::size_t(it - w.frame_indices.begin());
  }
  w.selection.rule = rule_of(r, 3);
  for (const std::string& x : split_list(r.text(4))) w.selection.local_maxima.push_back(position(4, x));
  for (const std::string& x : split_list(r.text(6))) {
    const auto at = split(x, '@');
    Selection::Check c;
    if (at.size() == 1) {
      const auto u = split(x, ':');
      if (u.size() != 2 || u[1] != "unregistered")
        r.bad(6, "frame:unregistered or frame@witness:m:deg:verdict", x);
      c.candidate = position(6, u[0]);
    } else {
      const auto v = split(at.size() == 2 ? at[1] : std::string(), ':');
      if (at.size() != 2 || v.size() != 4 || (v[3] != "agreed" && v[3] != "rejected"))
        r.bad(6, "frame@witness:m:deg:agreed|rejected", x);
      c.candidate = position(6, at[0]);
      c.witness = position(6, v[0]);
      c.registered = true;
      c.translation_m = r.real(6, v[1]);
      c.rotation_deg = r.real(6, v[2]);
      c.agreed = v[3] == "agreed";
    }
    w.selection.checks.push_back(c);
  }
  w.backtrack = r.flag(7);
  return w;
}

MatrixRow matrix_row_of(const Row& r) { return {r.signed_int(0), r.signed_int(1), r.signed_int(2)}; }

/// trajectory.tum: its header names the selector; the poses as read_tum reads them.
Trajectory read_trajectory(const fs::path& file, std::string& selector) {
  std::ifstream in = open_for_reading(file);
  std::stringstream text;
  text << in.rdbuf();
  std::string first;
  std::getline(text, first);
  const std::string prefix = kTrajectoryHeader;
  const auto end = first.find(", ", prefix.size());
  if (first.compare(0, prefix.size(), prefix) != 0 || end == std::string::npos)
    throw InputError(file.string(), "expected the header '" + prefix + "NAME, ...'", 1);
  selector = first.substr(prefix.size(), end - prefix.size());
  text.seekg(0);
  return read_tum(text, file.string());
}

/// run.json's members, each checked; errors name the file and the member.
class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}

  const json& member(const json& obj, const std::string& key, const std::string& where = "") const {
    if (!obj.is_object() || !obj.contains(key)) fail(where + key, "missing");
    return obj[key];
  }
  /// A member of type T: double (any number), std::size_t (a whole number >= 0), int (a whole
  /// number) or std::string.
  template <class T>
  T get(const json& obj, const std::string& key, const std::string& where = "") const {
    const json& v = member(obj, key, where);
    if constexpr (std::is_same_v<T, double>) {
      if (!v.is_number()) fail(where + key, "not a number");
    } else if constexpr (std::is_same_v<T, std::size_t>) {
      if (!v.is_number_unsigned()) fail(where + key, "not a whole number >= 0");
    } else if constexpr (std::is_same_v<T, int>) {
      if (!v.is_number_integer()) fail(where + key, "not a whole number");
    } else {
      static_assert(std::is_same_v<T, std::string>);
      if (!v.is_string()) fail(where + key, "not a string");
    }
    return v.get<T>();
  }
  const json& array(const json& obj, const std::string& key) const {
    const json& v = member(obj, key);
    if (!v.is_array()) fail(key, "not a list");
    return v;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(file_, "\"" + key + "\": " + what);
  }

 private:
  std::string file_;
};

json parse_json_file(const fs::path& file) {
  std::ifstream in = open_for_reading(file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    const std::size_t at = std::min<std::size_t>(e.byte, text.size());
    const std::size_t line =
        1 + std::size_t(std::count(text.begin(), text.begin() + std::ptrdiff_t(at ? at - 1 : 0), '\n'));
    throw InputError(file.string(), std::string("not valid JSON: ") + e.what(), line);
  }
}

/// An "ate" object of run.json (members named with `where` in errors).
AteSummary ate_of(const JsonReader& r, const json& a, const std::string& where) {
  return AteSummary{r.get<double>(a, "rmse_m", where),     r.get<double>(a, "mean_m", where),
                    r.get<double>(a, "median_m", where),   r.get<double>(a, "max_m", where),
                    r.get<std::size_t>(a, "pairs", where), r.get<std::string>(a, "alignment", where)};
}

/// A "times.registration" / "times.refinement" object: the sums it is kept as (the mean and
/// standard deviation beside them are derived).
DurationStats duration_stats_of(const JsonReader& r, const json& a, const std::string& where) {
  DurationStats d;
  d.count = r.get<std::size_t>(a, "count", where);
  d.sum_s = r.get<double>(a, "sum_s", where);
  d.sum_sq_s2 = r.get<double>(a, "sum_sq_s2", where);
  return d;
}

/// run.json into the record: everything but the files' rows.
void read_run_json(const fs::path& file, RunRecord& rec) {
  const json j = parse_json_file(file);
  const JsonReader r(file.string());
  if (!j.is_object()) r.fail("", "run.json is not a JSON object");
  rec.schema_version = j.contains("schema_version") ? r.get<int>(j, "schema_version") : 0;
  if (rec.schema_version < 0) r.fail("schema_version", "negative");
  if (rec.schema_version > kRunSchemaVersion)
    throw InputError(file.string(), "schema_version " + std::to_string(rec.schema_version) +
                                        " is newer than this reader's (" + std::to_string(kRunSchemaVersion) +
                                        "): the run was written by a newer ifs");
  rec.input = r.get<std::string>(j, "input");
  rec.kind = r.get<std::string>(j, "kind");
  const json& p = r.member(j, "parameters");
  if (!p.is_object()) r.fail("parameters", "not an object");
  rec.parameters_json = p.dump();

  const json& c = r.member(j, "counts");
  RunCounts& n = rec.summary.counts;
  n.frames = r.get<std::size_t>(c, "frames", "counts.");
  n.keyframes = r.get<std::size_t>(c, "keyframes", "counts.");
  n.segments = r.get<std::size_t>(c, "segments", "counts.");
  n.tracking_breaks = r.get<std::size_t>(c, "tracking_breaks", "counts.");
  n.registrations = r.get<std::size_t>(c, "registrations", "counts.");
  n.backtracks = r.get<std::size_t>(c, "backtracks", "counts.");
  n.windows = r.get<std::size_t>(c, "windows", "counts.");
  n.map_points = r.get<std::size_t>(c, "map_points", "counts.");
  rec.frames_read = n.frames;
  rec.map_points = n.map_points;
  rec.stages.registrations = n.registrations;
  rec.stages.backtracks = n.backtracks;

  for (const json& s : r.array(j, "segments"))
    rec.summary.segments.push_back({r.get<int>(s, "segment", "segments[]."),
                                    r.get<std::size_t>(s, "first_frame", "segments[]."),
                                    r.get<std::size_t>(s, "last_frame", "segments[]."),
                                    r.get<std::size_t>(s, "keyframes", "segments[]."),
                                    r.get<std::size_t>(s, "frames_spanned", "segments[].")});
  rec.summary.longest_segment_fraction = r.get<double>(j, "longest_segment_fraction");
  for (const json& b : r.array(j, "breaks"))
    rec.breaks.push_back(
        {r.get<std::size_t>(b, "after_frame", "breaks[]."), r.get<int>(b, "new_segment", "breaks[].")});

  const json& t = r.member(j, "times");
  rec.total_s = r.get<double>(t, "total_s", "times.");
  rec.decode_s = r.get<double>(t, "decode_s", "times.");
  rec.stages.features_s = r.get<double>(t, "features_s", "times.");
  rec.stages.matching_s = r.get<double>(t, "matching_s", "times.");
  rec.stages.ransac_s = r.get<double>(t, "ransac_s", "times.");
  rec.stages.selection_s = r.get<double>(t, "selection_s", "times.");
  // (absent from the run.json of older builds: no per-registration figures)
  if (t.contains("registration")) rec.stages.registration = duration_stats_of(r, t["registration"], "times.registration.");
  if (t.contains("refinement")) rec.stages.refinement = duration_stats_of(r, t["refinement"], "times.refinement.");
  rec.summary.fps = r.get<double>(t, "fps", "times.");
  rec.peak_rss_mb = r.get<double>(t, "peak_rss_mb", "times.");

  if (j.contains("ate")) rec.ate = ate_of(r, j["ate"], "ate.");
  if (j.contains("ground_truth_path_m")) rec.ground_truth_path_m = r.get<double>(j, "ground_truth_path_m");
  if (j.contains("backend")) {
    const json& b = j["backend"];
    BackendSummary s;
    s.loop_candidates = r.get<std::size_t>(b, "loop_candidates", "backend.");
    s.loops_accepted = r.get<std::size_t>(b, "loops_accepted", "backend.");
    s.loops_removed = r.get<std::size_t>(b, "loops_removed", "backend.");
    s.joins = r.get<std::size_t>(b, "joins", "backend.");
    s.pieces = r.get<std::size_t>(b, "pieces", "backend.");
    s.local_edges = r.get<std::size_t>(b, "local_edges", "backend.");
    s.optimizations = r.get<std::size_t>(b, "optimizations", "backend.");
    s.optimizer = r.member(b, "optimizer", "backend.").is_boolean() && b["optimizer"].get<bool>();
    s.seconds = r.get<double>(b, "seconds", "backend.");
    s.bytes_per_keyframe = r.get<std::size_t>(b, "bytes_per_keyframe", "backend.");
    s.graph_bytes = r.get<std::size_t>(b, "graph_bytes", "backend.");
    if (b.contains("odometry_ate")) s.odometry_ate = ate_of(r, b["odometry_ate"], "backend.odometry_ate.");
    rec.backend = s;
  }
  if (j.contains("files")) {
    if (!j["files"].is_array()) r.fail("files", "expected a list of file names");
    for (const auto& f : j["files"]) {
      if (!f.is_string()) r.fail("files", "expected a list of file names");
      rec.files.push_back(f.get<std::string>());
    }
  }
  if (j.contains("model")) {
    const json& m = j["model"];
    ModelSummary s;
    s.kind = r.get<std::string>(m, "kind", "model.");
    s.voxel_m = r.get<double>(m, "voxel_m", "model.");
    s.truncation_m = r.get<double>(m, "truncation_m", "model.");
    s.keyframes = r.get<std::size_t>(m, "keyframes", "model.");
    s.vertices = r.get<std::size_t>(m, "vertices", "model.");
    s.triangles = r.get<std::size_t>(m, "triangles", "model.");
    s.blocks = r.get<std::size_t>(m, "blocks", "model.");
    s.memory_bytes = r.get<std::size_t>(m, "memory_bytes", "model.");
    s.integrate_s = r.get<double>(m, "integrate_s", "model.");
    s.extract_s = r.get<double>(m, "extract_s", "model.");
    rec.model = s;
  }
}

}  // namespace

RunSummary summarize_run(const RunRecord& rec) {
  // Segments: the frames each one spans (first to last keyframe).
  std::map<int, std::pair<std::size_t, std::size_t>> seg_span;
  std::map<int, std::size_t> seg_keyframes;
  for (const auto& k : rec.keyframes) {
    auto [it, fresh] = seg_span.try_emplace(k.segment, k.frame_index, k.frame_index);
    if (!fresh) it->second.second = k.frame_index;
    ++seg_keyframes[k.segment];
  }
  std::vector<std::size_t> order;  // frame indices as read, to count frames inside a span
  for (const auto& f : rec.frames) order.push_back(f.frame_index);
  std::sort(order.begin(), order.end());
  auto frames_in = [&](std::size_t lo, std::size_t hi) {
    return std::size_t(std::upper_bound(order.begin(), order.end(), hi) -
                       std::lower_bound(order.begin(), order.end(), lo));
  };
  RunSummary s;
  std::size_t longest = 0;
  for (const auto& [seg, span] : seg_span) {
    const std::size_t n = frames_in(span.first, span.second);
    longest = std::max(longest, n);
    s.segments.push_back({seg, span.first, span.second, seg_keyframes[seg], n});
  }
  s.counts = {rec.frames_read,          rec.keyframes.size(),  seg_span.size(),    rec.breaks.size(),
              rec.stages.registrations, rec.stages.backtracks, rec.windows.size(), rec.map_points};
  s.longest_segment_fraction = rec.frames_read ? double(longest) / double(rec.frames_read) : 0.0;
  s.fps = rec.total_s > 0 ? double(rec.frames_read) / rec.total_s : 0.0;
  return s;
}

void evaluate_against_ground_truth(RunRecord& rec, const Trajectory& gt) {
  if (gt.empty()) return;
  const AteResult ate = absolute_trajectory_error(gt, rec.trajectory, 0.02);
  if (ate.valid)
    rec.ate = AteSummary{ate.translation.rmse, ate.translation.mean,  ate.translation.median,
                         ate.translation.max,  ate.translation.pairs, "se3"};
  // The path of the frames the run read (--first / --last / a partial read), not of the whole
  // sequence: the ground truth within their time span (0.02 s either side).
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
  for (const FrameRecord& f : rec.frames) t0 = std::min(t0, f.timestamp_s), t1 = std::max(t1, f.timestamp_s);
  if (rec.frames.empty()) {
    rec.ground_truth_path_m = gt.path_length_m();
  } else {
    Trajectory span;
    for (const StampedPose& p : gt)
      if (p.timestamp_s >= t0 - 0.02 && p.timestamp_s <= t1 + 0.02) span.push_back(p);
    rec.ground_truth_path_m = span.path_length_m();
  }
  if (rec.backend && rec.odometry) {
    const AteResult o = absolute_trajectory_error(gt, *rec.odometry, 0.02);
    if (o.valid)
      rec.backend->odometry_ate = AteSummary{o.translation.rmse, o.translation.mean,  o.translation.median,
                                             o.translation.max,  o.translation.pairs, "se3"};
  }
}

namespace {
json duration_stats_json(const DurationStats& d) {
  return {{"count", d.count}, {"mean_ms", 1e3 * d.mean_s()}, {"stddev_ms", 1e3 * d.stddev_s()},
          {"sum_s", d.sum_s}, {"sum_sq_s2", d.sum_sq_s2}};
}

json ate_json(const AteSummary& a) {
  return {{"rmse_m", a.rmse_m}, {"mean_m", a.mean_m}, {"median_m", a.median_m},
          {"max_m", a.max_m},   {"pairs", a.pairs},   {"alignment", a.alignment}};
}
}  // namespace

std::string run_json_text(const RunRecord& rec) {
  const RunSummary s = summarize_run(rec);
  json j;
  j["schema_version"] = kRunSchemaVersion;
  j["input"] = rec.input;
  j["files"] = rec.files;
  j["kind"] = rec.kind;
  if (rec.depth_intrinsics) {
    auto k_json = [](const PinholeIntrinsics& k) {
      return json{{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"width", k.width}, {"height", k.height}};
    };
    j["intrinsics"] = {{"depth", k_json(*rec.depth_intrinsics)},
                       {"color", rec.color_intrinsics && rec.color_intrinsics->valid() ? k_json(*rec.color_intrinsics)
                                                                                       : json("registered to depth")}};
  }
  j["notes"] = rec.notes;
  j["parameters"] = parameters_object(rec.parameters_json);
  const RunCounts& n = s.counts;
  j["counts"] = {{"frames", n.frames},
                 {"keyframes", n.keyframes},
                 {"segments", n.segments},
                 {"tracking_breaks", n.tracking_breaks},
                 {"registrations", n.registrations},
                 {"backtracks", n.backtracks},
                 {"windows", n.windows},
                 {"map_points", n.map_points}};
  json segs = json::array();
  for (const auto& g : s.segments)
    segs.push_back({{"segment", g.segment},
                    {"first_frame", g.first_frame},
                    {"last_frame", g.last_frame},
                    {"keyframes", g.keyframes},
                    {"frames_spanned", g.frames_spanned}});
  j["segments"] = segs;
  j["longest_segment_fraction"] = s.longest_segment_fraction;
  json breaks = json::array();
  for (const auto& b : rec.breaks)
    breaks.push_back({{"after_frame", b.after_frame_index}, {"new_segment", b.new_segment}});
  j["breaks"] = breaks;
  j["times"] = {{"total_s", rec.total_s},
                {"decode_s", rec.decode_s},
                {"features_s", rec.stages.features_s},
                {"matching_s", rec.stages.matching_s},
                {"ransac_s", rec.stages.ransac_s},
                {"selection_s", rec.stages.selection_s},
                {"fps", s.fps},
                {"peak_rss_mb", rec.peak_rss_mb},
                {"registration", duration_stats_json(rec.stages.registration)},
                {"refinement", duration_stats_json(rec.stages.refinement)}};
  if (rec.ate) j["ate"] = ate_json(*rec.ate);
  if (rec.ground_truth_path_m) j["ground_truth_path_m"] = *rec.ground_truth_path_m;
  if (rec.backend) {
    const BackendSummary& b = *rec.backend;
    j["backend"] = {{"loop_candidates", b.loop_candidates}, {"loops_accepted", b.loops_accepted},
                    {"loops_removed", b.loops_removed},     {"joins", b.joins},
                    {"pieces", b.pieces},                   {"local_edges", b.local_edges},
                    {"optimizations", b.optimizations},     {"optimizer", b.optimizer},
                    {"seconds", b.seconds},                 {"bytes_per_keyframe", b.bytes_per_keyframe},
                    {"graph_bytes", b.graph_bytes}};
    if (b.odometry_ate) j["backend"]["odometry_ate"] = ate_json(*b.odometry_ate);
  }
  if (rec.model) {
    const ModelSummary& m = *rec.model;
    j["model"] = {{"kind", m.kind},           {"voxel_m", m.voxel_m},         {"truncation_m", m.truncation_m},
                  {"keyframes", m.keyframes}, {"vertices", m.vertices},       {"triangles", m.triangles},
                  {"blocks", m.blocks},       {"memory_bytes", m.memory_bytes}, {"integrate_s", m.integrate_s},
                  {"extract_s", m.extract_s}};
  }
  return j.dump(2) + '\n';
}

const std::vector<std::string>& run_output_names() {
  static const std::vector<std::string> names = {"trajectory.tum", "odometry.tum", "keyframes.txt", "frames.csv", "frames.tum",
                                                 "windows.csv",    "matrix.csv",   "loops.csv",     "graph.g2o",
                                                 "map.ply",        "mesh.ply",     "run.json"};
  return names;
}

namespace {
// The files write_run_record writes for `rec`, then the caller's.
std::vector<std::string> files_of(const RunRecord& rec) {
  std::vector<std::string> f = {"trajectory.tum", "keyframes.txt", "frames.csv"};
  if (rec.frame_trajectory) f.push_back("frames.tum");
  f.push_back("windows.csv");
  if (rec.matrix) f.push_back("matrix.csv");
  if (rec.odometry) f.push_back("odometry.tum");
  if (rec.loops) f.push_back("loops.csv");
  if (rec.graph) f.push_back("graph.g2o");
  f.push_back("run.json");
  for (const auto& e : rec.extra_files) f.push_back(e);
  return f;
}
}  // namespace

void write_run_record(const std::string& dir_name, const RunRecord& rec) {
  const std::vector<std::string> files = files_of(rec);
  RunRecord listed = rec;
  listed.files = files;
  const std::string run_json = run_json_text(listed);  // before any file: a bad parameters_json writes nothing
  const fs::path dir(dir_name);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw OutputError(dir_name, "cannot create output folder");
  write_file(dir / "trajectory.tum", [&](std::ostream& out) {
    out << kTrajectoryHeader << rec.selector << ", " << rec.trajectory.size() << " keyframes, "
        << rec.breaks.size() + 1 << " segment(s)\n# timestamp tx ty tz qx qy qz qw\n";
    write_tum(out, rec.trajectory);
  });
  write_file(dir / "keyframes.txt", [&](std::ostream& out) { write_keyframes(out, rec.keyframes); });
  write_file(dir / "frames.csv", [&](std::ostream& out) { write_frames(out, rec.frames); });
  if (rec.frame_trajectory)
    write_file(dir / "frames.tum", [&](std::ostream& out) {
      out << kFrameTrajectoryHeader;
      write_tum(out, *rec.frame_trajectory);
    });
  write_file(dir / "windows.csv", [&](std::ostream& out) { write_windows(out, rec.windows); });
  if (rec.matrix)
    write_file(dir / "matrix.csv", [&](std::ostream& out) {
      out << kMatrixHeader << '\n';
      for (const auto& m : *rec.matrix) out << m.from << ',' << m.to << ',' << m.inliers << '\n';
    });
  if (rec.odometry)
    write_file(dir / "odometry.tum", [&](std::ostream& out) {
      out << "# ifs run: the front-end's keyframe poses T_world_camera, before the back-end\n"
             "# timestamp tx ty tz qx qy qz qw\n";
      write_tum(out, *rec.odometry);
    });
  if (rec.loops)
    write_file(dir / "loops.csv", [&](std::ostream& out) {
      out << kLoopsHeader << '\n';
      for (const auto& l : *rec.loops)
        out << l.from << ',' << l.to << ',' << l.source << ',' << std::setprecision(4) << l.score << ',' << l.inliers
            << ',' << l.overlap << ',' << int(l.accepted) << ',' << int(l.join) << ',' << int(l.removed) << ','
            << l.reason << '\n';
    });
  if (rec.graph) write_then_rename(dir / "graph.g2o", [&](const std::string& path) { write_g2o(path, *rec.graph); });
  write_file(dir / "run.json", [&](std::ostream& out) { out << run_json; });
  // Outputs of an earlier run that this one did not write (map.ply after --no-map, matrix.csv
  // without --full-matrix): files of ifs's own names only, never folders or other files.
  for (const std::string& name : run_output_names()) {
    if (std::find(files.begin(), files.end(), name) != files.end()) continue;
    const fs::path p = dir / name;
    std::error_code e;
    const fs::file_status st = fs::symlink_status(p, e);
    if (e || !(fs::is_regular_file(st) || fs::is_symlink(st))) continue;
    if (!fs::remove(p, e) || e) throw OutputError(p.string(), "cannot remove this output of an earlier run");
  }
}

RunRecord read_run_record(const std::string& dir_name) {
  const fs::path dir(dir_name);
  RunRecord rec;
  read_run_json(dir / "run.json", rec);
  rec.trajectory = read_trajectory(dir / "trajectory.tum", rec.selector);
  rec.keyframes = read_keyframes(dir / "keyframes.txt");
  read_csv(dir / "frames.csv", kFramesHeader, [&](const Row& r) { rec.frames.push_back(frame_of(r)); },
           {kFramesHeaderV2});
  if (fs::exists(dir / "frames.tum")) {
    std::ifstream in = open_for_reading(dir / "frames.tum");
    rec.frame_trajectory = read_tum(in, (dir / "frames.tum").string());
  }
  read_csv(dir / "windows.csv", kWindowsHeader, [&](const Row& r) { rec.windows.push_back(window_of(r)); });
  if (fs::exists(dir / "matrix.csv")) {
    rec.matrix.emplace();
    read_csv(dir / "matrix.csv", kMatrixHeader,
             [&](const Row& r) { rec.matrix->push_back(matrix_row_of(r)); });
  }
  if (fs::exists(dir / "odometry.tum")) {
    std::ifstream in = open_for_reading(dir / "odometry.tum");
    rec.odometry = read_tum(in, (dir / "odometry.tum").string());
  }
  if (fs::exists(dir / "loops.csv")) {
    rec.loops.emplace();
    read_csv(dir / "loops.csv", kLoopsHeader, [&](const Row& r) {
      LoopRow l;
      l.from = r.index(0);
      l.to = r.index(1);
      l.source = r.text(2);
      l.score = r.real(3);
      l.inliers = r.signed_int(4);
      l.overlap = r.real(5);
      l.accepted = r.flag(6);
      l.join = r.flag(7);
      l.removed = r.flag(8);
      l.reason = r.text(9);
      rec.loops->push_back(std::move(l));
    });
  }
  return rec;
}

}  // namespace ifs
