// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `ifs eval ape|rpe GT EST` and `ifs eval waypoints MARKS EST`: trajectory metrics
// (definitions in ifs/eval/metrics.hpp); `ifs eval mesh EST.ply REF.ply|--hallway DIR`: model
// distances (ifs/eval/mesh_distance.hpp).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/core/error.hpp>
#include <ifs/eval/mesh_distance.hpp>
#include <ifs/io/atomic_write.hpp>
#include <ifs/opencv/image_codec.hpp>
#include <ifs/eval/metrics.hpp>
#include <ifs/eval/waypoints.hpp>
#include <ifs/io/mesh_ply.hpp>
#include <ifs/mapping/tsdf.hpp>
#include <ifs/sim/hallway_spec.hpp>
#include <ifs/io/line_reader.hpp>
#include <ifs/io/marks.hpp>
#include <ifs/io/run_record.hpp>
#include <ifs/io/tum_io.hpp>

#include "checks.hpp"
#include "commands.hpp"
#include "svg_plot.hpp"
#include "trajectory_input.hpp"

namespace ifs::cli {

namespace {

namespace fs = std::filesystem;

struct CommonArgs {
  std::string gt, est;
  std::string assoc = "tum";
  double max_diff_s = -1.0;
  double offset_s = 0.0;
  double fps = 30.0;
  bool scale = false, no_align = false, align_origin = false;
  bool json = false;
  std::string save_aligned, plot;
};

struct RpeArgs : CommonArgs {
  double delta = 1.0;
  std::string unit = "frames";
};

EvalOptions make_options(const CommonArgs& a) {
  EvalOptions o;
  if (a.assoc == "tum")
    o.association = Association::kTum;
  else if (a.assoc == "nearest")
    o.association = Association::kNearest;
  else
    throw InvalidArgument("--assoc must be 'tum' or 'nearest', not '" + a.assoc + "'");
  o.max_diff_s = a.max_diff_s;
  if (a.max_diff_s != -1.0 && !(a.max_diff_s >= 0.0)) throw InvalidArgument("--max-diff must be >= 0");
  o.offset_s = a.offset_s;
  if (int(a.scale) + int(a.no_align) + int(a.align_origin) > 1)
    throw InvalidArgument("--scale, --no-align and --align-origin exclude each other");
  o.align = a.no_align ? AlignMode::kNone : a.scale ? AlignMode::kSim3 : a.align_origin ? AlignMode::kOrigin
                                                                                        : AlignMode::kSE3;
  o.gt_name = a.gt;
  o.est_name = a.est;
  return o;
}

const char* align_name(AlignMode m) {
  switch (m) {
    case AlignMode::kNone: return "none";
    case AlignMode::kSE3: return "se3";
    case AlignMode::kSim3: return "sim3";
    case AlignMode::kOrigin: return "origin";
  }
  return "?";
}

nlohmann::json stats_json(const ErrorStats& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std},
          {"min", s.min},   {"max", s.max},   {"sse", s.sse},       {"pairs", s.pairs}};
}

/// Top level: translation statistics by name, rotation under "rotation_deg".
nlohmann::json result_json(const ErrorStats& t, const ErrorStats* r_deg, const Similarity& sim, AlignMode mode) {
  nlohmann::json j = stats_json(t);
  if (r_deg) {
    j["rotation_deg"] = stats_json(*r_deg);
    j["rotation_deg"].erase("pairs");
  }
  j["alignment"] = {{"mode", align_name(mode)}, {"scale", sim.scale}, {"t", {sim.t.x(), sim.t.y(), sim.t.z()}}};
  return j;
}

void print_stats(const char* title, const ErrorStats& s, const char* unit) {
  std::printf("%s [%s]\n", title, unit);
  std::printf("  rmse   %.6f\n  mean   %.6f\n  median %.6f\n  std    %.6f\n  min    %.6f\n  max    %.6f\n  sse    %.6f\n",
              s.rmse, s.mean, s.median, s.std, s.min, s.max, s.sse);
}

// ---- plot ---------------------------------------------------------------------------------

/// The eval figure in pixels: drawn once, written as SVG or PNG.
struct Figure {
  struct Line {
    std::vector<std::pair<double, double>> pts;
    cv::Scalar bgr;
    const char* svg_color;
    double width;
  };
  struct Text {
    double x, y;
    std::string s;
    double size;  ///< font size [px]
  };
  int width = 600, height = 760;
  std::vector<Line> lines;
  std::vector<Text> texts;
  double box[4] = {0, 0, 0, 0};  ///< the error strip's frame: x, y, w, h
};

/// Top view (the two axes along which the ground truth extends most) of ground truth and aligned
/// estimate, and below it the error along the trajectory.
Figure eval_figure(const std::vector<Eigen::Vector3d>& gt, const std::vector<Eigen::Vector3d>& est,
                   const std::vector<double>& err, const std::string& err_label) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto* v : {&gt, &est})
    for (const auto& p : *v) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  Eigen::Vector3d ext = Eigen::Vector3d::Zero();
  for (const auto& p : gt) ext = ext.cwiseMax((p - gt.front()).cwiseAbs());
  int ax[3] = {0, 1, 2};
  std::sort(ax, ax + 3, [&](int a, int b) { return ext(a) > ext(b); });
  const int u = std::min(ax[0], ax[1]), v = std::max(ax[0], ax[1]);
  const double W = 600, H = 600, M = 40, SH = 160;
  const double span = std::max({hi(u) - lo(u), hi(v) - lo(v), 1e-9});
  auto top_view = [&](const std::vector<Eigen::Vector3d>& pts) {
    std::vector<std::pair<double, double>> out;
    for (const auto& p : pts)
      out.emplace_back(M + (p(u) - lo(u)) / span * (W - 2 * M), H - M - (p(v) - lo(v)) / span * (H - 2 * M));
    return out;
  };
  Figure f;
  f.width = int(W);
  f.height = int(H + SH);
  const char* names = "xyz";
  std::ostringstream title;
  title << "top view (" << names[u] << ", " << names[v] << ") [m], span " << span
        << " m: ground truth (black), aligned estimate (red)";
  f.texts.push_back({M, 20, title.str(), 14});
  f.lines.push_back({top_view(gt), cv::Scalar(0, 0, 0), "black", 1.5});
  f.lines.push_back({top_view(est), cv::Scalar(0, 0, 220), "red", 1.5});
  const double top = H + 10, bottom = H + SH - 25;
  const double emax = err.empty() ? 1.0 : std::max(*std::max_element(err.begin(), err.end()), 1e-12);
  f.box[0] = M, f.box[1] = top, f.box[2] = W - 2 * M, f.box[3] = bottom - top;
  Figure::Line strip{{}, cv::Scalar(220, 0, 0), "blue", 1.0};
  for (std::size_t k = 0; k < err.size(); ++k)
    strip.pts.emplace_back(M + (err.size() > 1 ? double(k) / double(err.size() - 1) : 0.0) * (W - 2 * M),
                           bottom - err[k] / emax * (bottom - top));
  f.lines.push_back(std::move(strip));
  std::ostringstream caption;
  caption << err_label << " along the trajectory, max " << emax;
  f.texts.push_back({M, H + SH - 8, caption.str(), 12});
  return f;
}

void write_svg(const std::string& path, const Figure& f) {
  write_file(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << f.width << "\" height=\"" << f.height
        << "\" viewBox=\"0 0 " << f.width << ' ' << f.height << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    out << "<rect x=\"" << f.box[0] << "\" y=\"" << f.box[1] << "\" width=\"" << f.box[2] << "\" height=\"" << f.box[3]
        << "\" fill=\"none\" stroke=\"gray\"/>\n";
    for (const auto& l : f.lines) {
      out << "<polyline fill=\"none\" stroke=\"" << l.svg_color << "\" stroke-width=\"" << l.width << "\" points=\"";
      for (const auto& [x, y] : l.pts) out << x << ',' << y << ' ';
      out << "\"/>\n";
    }
    for (const auto& t : f.texts)
      out << "<text x=\"" << t.x << "\" y=\"" << t.y << "\" font-family=\"sans-serif\" font-size=\"" << t.size << "\">"
          << html_escape(t.s) << "</text>\n";
    out << "</svg>\n";
  });
}

void write_png(const std::string& path, const Figure& f) {
  cv::Mat img(f.height, f.width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::rectangle(img, cv::Rect2d(f.box[0], f.box[1], f.box[2], f.box[3]), cv::Scalar(128, 128, 128), 1, cv::LINE_AA);
  constexpr int kShift = 4;  // sub-pixel coordinates: 1/16 px
  for (const auto& l : f.lines) {
    std::vector<cv::Point> pts;
    for (const auto& [x, y] : l.pts) pts.emplace_back(int(std::lround(x * 16.0)), int(std::lround(y * 16.0)));
    const std::vector<std::vector<cv::Point>> poly{pts};
    if (!pts.empty()) cv::polylines(img, poly, false, l.bgr, std::max(1, int(std::lround(l.width))), cv::LINE_AA, kShift);
  }
  for (const auto& t : f.texts) {
    // Hershey glyphs are wider than a sans-serif font's: shrink a line to fit the image.
    double scale = t.size / 30.0;
    int baseline = 0;
    const int w = cv::getTextSize(t.s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
    if (w > 0 && t.x + w > f.width - 5) scale *= (f.width - 5 - t.x) / w;
    cv::putText(img, t.s, cv::Point(int(t.x), int(t.y)), cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  const std::vector<unsigned char> png = encode_png(img);
  write_file(path, [&](std::ostream& out) { out.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size())); });
}

/// --plot FILE.svg or FILE.png.
void write_plot(const std::string& path, const std::vector<Eigen::Vector3d>& gt, const std::vector<Eigen::Vector3d>& est,
                const std::vector<double>& err, const std::string& err_label) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  const Figure f = eval_figure(gt, est, err, err_label);
  if (ext == ".svg")
    write_svg(path, f);
  else if (ext == ".png")
    write_png(path, f);
  else
    throw InvalidArgument("--plot '" + path + "': expected a .svg or .png file name");
}

std::vector<Eigen::Vector3d> positions(const std::vector<Pose>& poses) {
  std::vector<Eigen::Vector3d> p;
  for (const auto& T : poses) p.push_back(T.translation());
  return p;
}

void save_outputs(const CommonArgs& a, const Trajectory& est, const AlignedPairs& d, const std::vector<double>& err,
                  const std::string& label) {
  if (!a.save_aligned.empty()) write_tum(a.save_aligned, apply_alignment(est, d.alignment));
  if (!a.plot.empty()) write_plot(a.plot, positions(d.gt), positions(d.est_aligned), err, label);
}

// ---- subcommands -------------------------------------------------------------------------

void run_ape(const CommonArgs& a) {
  const EvalOptions o = make_options(a);
  const Trajectory gt = read_ground_truth(a.gt, a.fps);
  const Trajectory est = read_estimate(a.est);
  const ApeResult r = absolute_pose_error(gt, est, o);
  save_outputs(a, est, r.data, r.errors_m, "translation error [m]");
  if (a.json) {
    nlohmann::json j = result_json(r.translation, &r.rotation_deg, r.data.alignment, o.align);
    j["metric"] = "ape";
    j["association"] = a.assoc;
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::printf("APE: %zu pairs (%s association), alignment %s, scale %.6f\n", r.translation.pairs, a.assoc.c_str(),
              align_name(o.align), r.data.alignment.scale);
  print_stats("translation", r.translation, "m");
  print_stats("rotation", r.rotation_deg, "deg");
}

DeltaUnit parse_unit(const std::string& u) {
  if (u == "frames" || u == "f") return DeltaUnit::kFrames;
  if (u == "s") return DeltaUnit::kSeconds;
  if (u == "m") return DeltaUnit::kMetres;
  if (u == "deg") return DeltaUnit::kDegrees;
  throw InvalidArgument("--unit must be frames, s, m or deg, not '" + u + "'");
}

void run_rpe(const RpeArgs& a) {
  RpeOptions o;
  static_cast<EvalOptions&>(o) = make_options(a);
  o.delta = a.delta;
  o.unit = parse_unit(a.unit);
  if (!(a.delta > 0.0)) throw InvalidArgument("--delta must be > 0");
  const Trajectory gt = read_ground_truth(a.gt, a.fps);
  const Trajectory est = read_estimate(a.est);
  const RpeResult r = relative_pose_error(gt, est, o);
  save_outputs(a, est, r.data, r.errors_m, "relative translation error [m]");
  if (a.json) {
    nlohmann::json j = result_json(r.translation, &r.rotation_deg, r.data.alignment, o.align);
    j["metric"] = "rpe";
    j["association"] = a.assoc;
    j["delta"] = a.delta;
    j["unit"] = a.unit;
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::printf("RPE: %zu pose pairs, delta %g %s, %zu associated poses (%s association), alignment %s\n",
              r.translation.pairs, a.delta, a.unit.c_str(), r.data.pairs.size(), a.assoc.c_str(), align_name(o.align));
  print_stats("translation", r.translation, "m");
  print_stats("rotation", r.rotation_deg, "deg");
}

struct WaypointArgs : CommonArgs {
  std::string positions;
};

// EST of `ifs eval waypoints`: a run folder (its frames.tum, and frames.csv's frame index ->
// timestamp) or a TUM file (no frame times: the marks' timestamps, else index / fps).
struct WaypointEstimate {
  Trajectory poses;
  std::map<std::size_t, double> frame_times;
};

WaypointEstimate read_waypoint_estimate(const std::string& est) {
  WaypointEstimate e;
  std::error_code ec;
  if (!fs::is_directory(est, ec)) {
    e.poses = read_estimate(est);
    return e;
  }
  const RunRecord rec = read_run_record(est);
  if (!rec.frame_trajectory)
    throw InputError((fs::path(est) / "frames.tum").string(),
                     "missing: a run folder from before frames.tum (run schema " + std::to_string(rec.schema_version) +
                         "); run ifs run again, or give its trajectory.tum");
  e.poses = *rec.frame_trajectory;
  for (const FrameRecord& f : rec.frames) e.frame_times[f.frame_index] = f.timestamp_s;
  return e;
}

void run_waypoints(const WaypointArgs& a) {
  const EvalOptions o = make_options(a);
  std::vector<Mark> marks = read_marks(a.gt);
  if (!a.positions.empty()) {
    const std::vector<Eigen::Vector3d> p = read_mark_positions(a.positions);
    for (const Mark& m : marks)
      if (m.position) throw InputError(a.gt, "the marks carry positions already: give --positions for a log without them");
    if (p.size() != marks.size())
      throw InputError(a.positions, std::to_string(p.size()) + " positions for the " + std::to_string(marks.size()) +
                                        " marks of " + a.gt);
    for (std::size_t k = 0; k < marks.size(); ++k) marks[k].position = p[k];
  }
  const WaypointEstimate est = read_waypoint_estimate(a.est);
  WaypointOptions wo;
  wo.align = o.align;
  wo.fps = a.fps;
  wo.est_name = a.est;
  wo.marks_name = a.positions.empty() ? a.gt : a.positions;
  const WaypointDeviation r = waypoint_deviation(marks, est.poses, est.frame_times, wo);
  std::vector<Eigen::Vector3d> real, aligned;
  std::vector<double> err;
  for (const MarkDeviation& m : r.marks) real.push_back(m.position_m), aligned.push_back(m.estimate_m), err.push_back(m.error_m);
  if (!a.save_aligned.empty()) write_tum(a.save_aligned, apply_alignment(est.poses, r.alignment));
  if (!a.plot.empty()) write_plot(a.plot, real, aligned, err, "waypoint error [m]");
  const char* matching = est.frame_times.empty() ? "the marks' timestamps or frame index / fps" : "the run's frame times";
  if (a.json) {
    nlohmann::json j = result_json(r.translation, nullptr, r.alignment, o.align);
    j["metric"] = "waypoints";
    j["waypoints"] = marks.size();
    j["unmatched"] = r.unmatched.size();
    j["cumulated_m"] = r.cumulated_m;
    j["matched_by"] = matching;
    nlohmann::json list = nlohmann::json::array();
    for (const MarkDeviation& m : r.marks)
      list.push_back({{"mark", m.mark + 1},
                      {"frame_index", m.frame_index},
                      {"timestamp_s", m.timestamp_s},
                      {"position_m", {m.position_m.x(), m.position_m.y(), m.position_m.z()}},
                      {"estimate_m", {m.estimate_m.x(), m.estimate_m.y(), m.estimate_m.z()}},
                      {"error_m", m.error_m}});
    j["marks"] = list;
    nlohmann::json missing = nlohmann::json::array();
    for (const std::size_t k : r.unmatched) missing.push_back({{"mark", k + 1}, {"frame_index", marks[k].frame_index}});
    j["unmatched_marks"] = missing;
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::printf("waypoints: %zu of %zu marks matched (by %s), alignment %s, scale %.6f\n", r.marks.size(), marks.size(),
              matching, align_name(o.align), r.alignment.scale);
  std::printf("  mark  frame   time [s]   error [m]   mark x y z [m]                 estimate x y z [m]\n");
  for (const MarkDeviation& m : r.marks)
    std::printf("  %4zu %6zu %10.3f %11.4f   %9.4f %9.4f %9.4f   %9.4f %9.4f %9.4f\n", m.mark + 1, m.frame_index,
                m.timestamp_s, m.error_m, m.position_m.x(), m.position_m.y(), m.position_m.z(), m.estimate_m.x(),
                m.estimate_m.y(), m.estimate_m.z());
  for (const std::size_t k : r.unmatched)
    std::printf("  %4zu %6zu   no estimated pose at this frame\n", k + 1, marks[k].frame_index);
  std::printf("cumulated deviation %.4f m, mean %.4f m, rmse %.4f m, max %.4f m\n", r.cumulated_m, r.translation.mean,
              r.translation.rmse, r.translation.max);
}

// ---- models ---------------------------------------------------------------------------------

struct MeshEvalArgs {
  std::string est, ref, hallway_dir;
  std::string json;  ///< "-": stdout; else a file
  bool json_given = false;
  bool refine = false;  ///< also the distances after refine_model_alignment
  double refine_max_pair_m = ModelAlignmentSettings{}.max_pair_distance_m;
};

struct MeshPoints {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

MeshPoints read_mesh_points(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "no such file");
  TriangleMesh m = read_mesh_ply(path);
  if (m.vertices.empty()) throw InputError(path, "the mesh has no vertices");
  MeshPoints out;
  out.points.reserve(m.vertices.size());
  for (const auto& v : m.vertices) out.points.push_back(v.cast<double>());
  out.triangles = std::move(m.triangles);
  return out;
}
std::vector<Eigen::Vector3d> mesh_points(const std::string& path) { return read_mesh_points(path).points; }

/// The hallway's box from DIR/hallway.json (written by `ifs synth hallway`).
hallway::HallwaySpec read_hallway_box(const std::string& dir) {
  const std::string path = (fs::path(dir) / "hallway.json").string();
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open (expected a folder written by `ifs synth hallway`)");
  nlohmann::json j;
  try {
    in >> j;
    const auto& h = j.at("hallway");
    hallway::HallwaySpec spec;
    spec.length_m = h.at("length_m").get<double>();
    spec.width_m = h.at("width_m").get<double>();
    spec.height_m = h.at("height_m").get<double>();
    spec.start_margin_m = -h.at("x_min_m").get<double>();
    spec.end_margin_m = h.at("x_max_m").get<double>() - spec.length_m;
    return spec;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("not a hallway description: ") + e.what());
  }
}

nlohmann::json distance_json(const DistanceStats& s) {
  return {{"count", s.count}, {"mean", s.mean}, {"median", s.median}, {"p90", s.p90}, {"p95", s.p95}, {"max", s.max}};
}

void print_distances(const char* title, const DistanceStats& s) {
  std::printf("%s [m], %zu points\n  mean   %.6f\n  median %.6f\n  p90    %.6f\n  p95    %.6f\n  max    %.6f\n", title,
              s.count, s.mean, s.median, s.p90, s.p95, s.max);
}

void run_mesh_eval(const MeshEvalArgs& a) {
  if (a.ref.empty() == a.hallway_dir.empty())
    throw InvalidArgument("ifs eval mesh: give either REF.ply or --hallway DIR (not both, not neither)");
  std::optional<hallway::HallwaySpec> box;
  if (!a.hallway_dir.empty()) box = read_hallway_box(a.hallway_dir);
  const std::vector<Eigen::Vector3d> est = mesh_points(a.est);
  nlohmann::json j = {{"metric", "mesh"}, {"estimate", a.est}};
  if (!a.ref.empty()) {
    const MeshPoints ref_mesh = read_mesh_points(a.ref);
    const std::vector<Eigen::Vector3d>& ref = ref_mesh.points;
    const ChamferResult r = chamfer_distance(est, ref, a.est, a.ref);
    j["reference"] = a.ref;
    j["est_to_ref"] = distance_json(r.a_to_b);
    j["ref_to_est"] = distance_json(r.b_to_a);
    j["chamfer"] = r.chamfer;
    if (a.json != "-") {
      std::printf("mesh: %s against %s (nearest vertex each way)\n", a.est.c_str(), a.ref.c_str());
      print_distances("estimate to reference", r.a_to_b);
      print_distances("reference to estimate", r.b_to_a);
      std::printf("symmetric Chamfer (mean of the two means) %.6f m\n", r.chamfer);
    }
    if (a.refine) {
      ModelAlignmentSettings ms;
      ms.max_pair_distance_m = a.refine_max_pair_m;
      ModelAlignment al;
      try {
        // Point-to-plane against REF's vertex normals (point-to-point for a PLY without faces).
        const std::vector<Eigen::Vector3d> normals =
            ref_mesh.triangles.empty() ? std::vector<Eigen::Vector3d>{} : vertex_normals(ref, ref_mesh.triangles);
        al = refine_model_alignment(est, ref, normals, ms);
      } catch (const InvalidArgument& e) {
        throw InputError(a.est, std::string("--refine: ") + e.what() + " (against " + a.ref + ")");
      }
      const ChamferResult rr = chamfer_distance(transformed_points(est, al.T_b_a), ref, a.est, a.ref);
      const PoseDifference moved = pose_difference(Pose::Identity(), al.T_b_a);
      const Eigen::Quaterniond qr(al.T_b_a.linear());
      j["refined"] = {{"max_pair_distance_m", ms.max_pair_distance_m},
                      {"iterations", al.iterations},
                      {"converged", al.converged},
                      {"point_to_plane", al.point_to_plane},
                      {"pairs", al.pairs},
                      {"translation_m", moved.translation_m},
                      {"rotation_deg", moved.rotation_deg},
                      {"T_ref_est", {al.T_b_a.translation().x(), al.T_b_a.translation().y(), al.T_b_a.translation().z(),
                                     qr.x(), qr.y(), qr.z(), qr.w()}},
                      {"est_to_ref", distance_json(rr.a_to_b)},
                      {"ref_to_est", distance_json(rr.b_to_a)},
                      {"chamfer", rr.chamfer}};
      if (a.json != "-") {
        std::printf("after rigid ICP refinement of the estimate (%s, %d iterations%s, moved %.4f m, %.3f deg):\n",
                    al.point_to_plane ? "point-to-plane" : "point-to-point", al.iterations,
                    al.converged ? "" : ", not converged", moved.translation_m, moved.rotation_deg);
        print_distances("estimate to reference", rr.a_to_b);
        print_distances("reference to estimate", rr.b_to_a);
        std::printf("symmetric Chamfer (mean of the two means) %.6f m\n", rr.chamfer);
      }
    }
  } else {
    if (a.refine) throw InvalidArgument("ifs eval mesh: --refine needs REF.ply (the hallway's surfaces are exact)");
    std::vector<double> d;
    d.reserve(est.size());
    for (const auto& p : est) d.push_back(hallway::surface_distance(*box, p));
    const DistanceStats s = distance_stats(std::move(d));
    j["hallway"] = a.hallway_dir;
    j["to_surfaces"] = distance_json(s);
    if (a.json != "-") {
      std::printf("mesh: %s against the true surfaces of the hallway in %s\n", a.est.c_str(), a.hallway_dir.c_str());
      print_distances("vertex to the nearest wall, floor or ceiling", s);
    }
  }
  if (!a.json_given) return;
  if (a.json == "-") {
    std::cout << j.dump(2) << '\n';
    return;
  }
  write_file(a.json, [&](std::ostream& out) { out << j.dump(2) << '\n'; });
}

void add_common(CLI::App& cmd, CommonArgs& a, const std::string& first, const std::string& first_help,
                bool association) {
  cmd.add_option(first, a.gt, first_help)->required();
  cmd.add_option("EST", a.est, "Estimated trajectory (TUM file)")->required();
  if (association) {
    cmd.add_option("--assoc", a.assoc,
                   "Timestamp association: 'tum' (associate.py: pairs below --max-diff, greedy one-to-one by "
                   "difference) or 'nearest' (evo: each stamp of the shorter trajectory to the nearest of the other)")
        ->capture_default_str();
    cmd.add_option("--max-diff", a.max_diff_s, "Association window [s] (default 0.02 for tum, 0.01 for nearest)")
        ->check(non_negative(3600.0));
    cmd.add_option("--offset", a.offset_s, "Time offset added to the estimate's stamps [s]")->capture_default_str();
  }
  cmd.add_option("--fps", a.fps, "Frame rate for index-based timestamps (7-Scenes folder, .log, waypoints)")
      ->capture_default_str()
      ->check(in_range(0.001, 10000.0));
  cmd.add_flag("--scale", a.scale, "Sim(3) alignment (Umeyama with scale)");
  cmd.add_flag("--no-align", a.no_align, "No alignment");
  cmd.add_flag("--align-origin", a.align_origin, "Align the first associated poses");
  cmd.add_flag("--json", a.json, "Print the figures as JSON");
  cmd.add_option("--save-aligned", a.save_aligned, "Write the aligned estimate (TUM)");
  cmd.add_option("--plot", a.plot, "Write a plot (FILE.svg or FILE.png): top view and error along the trajectory");
}

}  // namespace

void add_eval_command(CLI::App& app) {
  CLI::App* eval = app.add_subcommand("eval", "Trajectory metrics (APE, RPE, waypoint error) and model distances (mesh)");
  eval->require_subcommand(1);
  const std::string gt_help = "Ground truth: TUM file, 7-Scenes folder (frame-N.pose.txt) or Redwood .log";

  auto ape = std::make_shared<CommonArgs>();
  CLI::App* c = eval->add_subcommand("ape", "Absolute pose error (translation and rotation), TUM evaluate_ate / evo_ape");
  add_common(*c, *ape, "GT", gt_help, true);
  c->callback([ape] { run_ape(*ape); });

  auto rpe = std::make_shared<RpeArgs>();
  c = eval->add_subcommand("rpe", "Relative pose error, E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j)");
  add_common(*c, *rpe, "GT", gt_help, true);
  c->add_option("--delta", rpe->delta, "Pair distance, in --unit")->capture_default_str()->check(positive());
  c->add_option("--unit", rpe->unit, "Unit of --delta: frames, s (TUM evaluate_rpe), m (ground-truth path), deg")
      ->capture_default_str();
  c->callback([rpe] { run_rpe(*rpe); });

  auto wp = std::make_shared<WaypointArgs>();
  c = eval->add_subcommand("waypoints",
                           "Error at marks passed while recording (the evaluation paper's measure): per mark, and the "
                           "cumulated deviation (their sum), mean, RMSE and max");
  add_common(*c, *wp, "MARKS",
             "Marks file, one mark per line ('#' comments): 'frame_index timestamp x y z' (ifs synth hallway's "
             "marks.txt), 'frame_index timestamp' (ifs record --marks; positions from --positions) or 'frame_index x y z'",
             false);
  c->get_option("EST")->description(
      "A run folder (its frames.tum, a pose for every frame; marks matched by frame index through its frames.csv) "
      "or a TUM file (marks matched by their timestamps, else by frame index / --fps)");
  c->add_option("--positions", wp->positions,
                "The marks' surveyed positions, 'x y z' per line, the k-th line the k-th mark's (for MARKS without them)");
  c->callback([wp] { run_waypoints(*wp); });

  auto mesh = std::make_shared<MeshEvalArgs>();
  c = eval->add_subcommand("mesh",
                           "Model distance: EST.ply against REF.ply (nearest vertex each way, symmetric Chamfer = mean "
                           "of the two means) or against the true surfaces of a synthetic hallway (--hallway)");
  c->add_option("EST", mesh->est, "Mesh to evaluate (binary PLY, e.g. ifs run's mesh.ply or ifs mesh's output)")
      ->required();
  c->add_option("REF", mesh->ref, "Reference mesh (binary PLY) in the same frame (see ifs mesh --align-to)");
  c->add_flag("--refine", mesh->refine,
              "Also the distances after a rigid ICP refinement of EST onto REF (point-to-plane against REF's vertex "
              "normals, point-to-point for a REF without faces; from the given alignment: what a trajectory alignment "
              "leaves of the models' rigid offset; JSON key `refined`)");
  c->add_option("--refine-max-distance", mesh->refine_max_pair_m, "Pairs farther apart are left out of the refinement [m]")
      ->capture_default_str()
      ->check(in_range(1e-4, 10.0));
  c->add_option("--hallway", mesh->hallway_dir,
                "Folder written by `ifs synth hallway` (hallway.json): distances of EST's vertices to its walls, "
                "floor and ceiling instead of a reference mesh; EST must be in the hallway frame");
  c->add_option_function<std::string>(
       "--json", [mesh](const std::string& f) { mesh->json_given = true, mesh->json = f.empty() ? "-" : f; },
       "Write the figures as JSON to FILE (without FILE: print them as JSON instead of text)")
      ->expected(0, 1)
      ->type_name("FILE");
  c->callback([mesh] { run_mesh_eval(*mesh); });
}

}  // namespace ifs::cli
