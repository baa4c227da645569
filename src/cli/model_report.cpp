// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "model_report.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include <ifs/eval/metrics.hpp>
#include <ifs/io/mesh_ply.hpp>

#include "model_view.hpp"
#include "svg_plot.hpp"

#ifndef IFS_VIEWER_BUILD_JS
#define IFS_VIEWER_BUILD_JS ""
#endif

namespace ifs::cli {

namespace fs = std::filesystem;

namespace {

constexpr std::array<std::uint8_t, 3> kEstimateRgb{214, 39, 40}, kGroundTruthRgb{0, 0, 0};

// The viewer: one WebGL canvas per model, orbit (drag), pan (shift- or right-drag), zoom (wheel),
// reset (double-click). After its first frame it counts the pixels that differ from the
// background into the canvas's data-nonblank-pixels (the report's test reads it).
constexpr const char* kViewerJs = R"JS(
function ifsViewer(id, m) {
  var canvas = document.getElementById(id), note = document.getElementById(id + '-note');
  function arr(s, T) {
    var r = atob(s), u = new Uint8Array(r.length);
    for (var i = 0; i < r.length; ++i) u[i] = r.charCodeAt(i);
    return new T(u.buffer);
  }
  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true, preserveDrawingBuffer: true});
  } catch (e) {
    note.textContent = 'interactive viewer unavailable: this browser has no WebGL (' + e.message + ')';
    canvas.setAttribute('data-error', 'webgl');
    return;
  }
  renderer.setClearColor(0xf4f4f4);
  var V = function (a) { return new THREE.Vector3().fromArray(a); };
  var up = V(m.up), major = V(m.major), minor = up.clone().cross(major), home = V(m.centre);
  var target = home.clone(), radius = 1.9 * m.radius, az = -0.9, el = 0.65;
  var scene = new THREE.Scene();
  var camera = new THREE.PerspectiveCamera(45, canvas.width / canvas.height, m.radius * 0.01, m.radius * 60);
  camera.up.copy(up);
  scene.add(camera);
  var g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(arr(m.pos, Float32Array), 3));
  g.setAttribute('color', new THREE.BufferAttribute(arr(m.col, Uint8Array), 3, true));
  if (m.idx) {
    g.setIndex(new THREE.BufferAttribute(arr(m.idx, Uint32Array), 1));
    g.computeVertexNormals();
    scene.add(new THREE.Mesh(g, new THREE.MeshLambertMaterial({vertexColors: true})));
    var sky = new THREE.HemisphereLight(0xffffff, 0x777777, 0.55);
    sky.position.copy(up);
    scene.add(sky);
    var lamp = new THREE.DirectionalLight(0xffffff, 0.6);
    lamp.position.set(0.3, 0.4, 1);
    camera.add(lamp);
  } else {
    scene.add(new THREE.Points(g, new THREE.PointsMaterial({vertexColors: true, size: m.point_size})));
  }
  m.paths.forEach(function (p) {
    var pg = new THREE.BufferGeometry();
    pg.setAttribute('position', new THREE.BufferAttribute(arr(p.pts, Float32Array), 3));
    var line = new THREE.Line(pg, new THREE.LineBasicMaterial({color: p.color, depthTest: false}));
    line.renderOrder = 1;
    scene.add(line);
    if (p.dots) {
      var dots = new THREE.Points(pg, new THREE.PointsMaterial({color: p.color, size: 5, sizeAttenuation: false, depthTest: false}));
      dots.renderOrder = 1;
      scene.add(dots);
    }
  });
  function draw() {
    var c = Math.cos(el);
    camera.position.copy(target).addScaledVector(major, radius * c * Math.cos(az))
        .addScaledVector(minor, radius * c * Math.sin(az)).addScaledVector(up, radius * Math.sin(el));
    camera.lookAt(target);
    renderer.render(scene, camera);
  }
  var drag = null;
  canvas.addEventListener('pointerdown', function (e) {
    drag = {x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button !== 0};
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointerup', function () { drag = null; });
  canvas.addEventListener('pointermove', function (e) {
    if (!drag) return;
    var dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX, drag.y = e.clientY;
    if (drag.pan) {
      var k = radius * 0.0015, right = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 0),
          cup = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 1);
      target.addScaledVector(right, -dx * k).addScaledVector(cup, dy * k);
    } else {
      az -= dx * 0.008;
      el = Math.max(-1.5, Math.min(1.5, el + dy * 0.008));
    }
    draw();
  });
  canvas.addEventListener('wheel', function (e) {
    e.preventDefault();
    radius *= Math.exp(e.deltaY * 0.001);
    draw();
  }, {passive: false});
  canvas.addEventListener('contextmenu', function (e) { e.preventDefault(); });
  canvas.addEventListener('dblclick', function () {
    target.copy(home), radius = 1.9 * m.radius, az = -0.9, el = 0.65;
    draw();
  });
  draw();
  var gl = renderer.getContext(), w = gl.drawingBufferWidth, h = gl.drawingBufferHeight, px = new Uint8Array(w * h * 4), n = 0;
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
  for (var i = 0; i < px.length; i += 4)
    if (Math.abs(px[i] - 244) + Math.abs(px[i + 1] - 244) + Math.abs(px[i + 2] - 244) > 24) ++n;
  canvas.setAttribute('data-nonblank-pixels', String(n));
}
)JS";

// Marks every static picture with its decoded size (data-decoded="WxH"; the report's test reads it).
constexpr const char* kImagesJs =
    "document.querySelectorAll('img.ifs-model-view').forEach(function(i){function f(){i.setAttribute("
    "'data-decoded',i.naturalWidth+'x'+i.naturalHeight);}if(i.complete)f();else i.addEventListener('load',f);});";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Text for inside a <script>: no "</script" may end it early.
std::string script_safe(std::string s) {
  for (std::size_t at = s.find("</"); at != std::string::npos; at = s.find("</", at + 3)) s.replace(at, 2, "<\\/");
  return s;
}

std::string hex(const std::array<std::uint8_t, 3>& c) {
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", c[0], c[1], c[2]);
  return b;
}

std::vector<Eigen::Vector3f> positions(const Trajectory& t) {
  std::vector<Eigen::Vector3f> p;
  for (const auto& x : t) p.push_back(x.T_world_camera.translation().cast<float>());
  return p;
}

// The ground truth over the estimate's time span, moved into the estimate's (the model's) frame.
std::vector<Eigen::Vector3f> ground_truth_in_model_frame(const Trajectory& gt, const Trajectory& est) {
  if (est.size() < 3) return {};
  Similarity s;
  try {
    s = absolute_pose_error(gt, est).data.alignment;  // estimate -> ground truth
  } catch (const std::exception&) {
    return {};
  }
  const double t0 = est.front().timestamp_s - 0.02, t1 = est.back().timestamp_s + 0.02;
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : gt)
    if (p.timestamp_s >= t0 && p.timestamp_s <= t1)
      out.push_back((s.R.transpose() * (p.T_world_camera.translation() - s.t) / s.scale).cast<float>());
  return out;
}

// The world's up from the cameras: their mean -y axis (images are taken roughly upright).
std::optional<Eigen::Vector3f> up_of(const Trajectory& t) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : t) sum -= p.T_world_camera.linear().col(1);
  if (t.size() == 0 || sum.norm() < 0.3 * double(t.size())) return std::nullopt;
  return sum.normalized().cast<float>();
}

nlohmann::json vec(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

std::string viewer_payload(const ModelScene& scene, const ViewFrame& f, std::size_t& shown) {
  const bool cloud = scene.model.triangles.empty();
  TriangleMesh m = decimate(scene.model, cloud ? kViewerMaxPoints : kViewerMaxTriangles);
  shown = cloud ? m.vertices.size() : m.triangles.size();
  if (m.colors.size() != m.vertices.size()) m.colors.assign(m.vertices.size(), {200, 200, 200});
  nlohmann::json j;
  j["pos"] = base64(m.vertices.data(), m.vertices.size() * sizeof(Eigen::Vector3f));
  j["col"] = base64(m.colors.data(), m.colors.size() * 3);
  if (!cloud) j["idx"] = base64(m.triangles.data(), m.triangles.size() * 3 * sizeof(std::uint32_t));
  j["up"] = vec(f.up), j["major"] = vec(f.major), j["centre"] = vec(f.centre), j["radius"] = f.radius;
  j["point_size"] = 1.5f * point_spacing(m, f);
  j["paths"] = nlohmann::json::array();
  for (const auto& p : scene.paths)
    j["paths"].push_back({{"label", p.label}, {"color", hex(p.rgb)}, {"dots", p.dots},
                          {"pts", base64(p.points.data(), p.points.size() * sizeof(Eigen::Vector3f))}});
  return script_safe(j.dump());
}

}  // namespace

std::optional<fs::path> find_viewer_js() {
  if (const char* env = std::getenv("IFS_VIEWER_JS"); env && *env)
    return fs::is_regular_file(env) ? std::optional<fs::path>(env) : std::nullopt;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path() / ".." / "share" / "ifs" / "viewer" / "three.min.js";
    if (fs::is_regular_file(installed, ec)) return installed.lexically_normal();
  }
  const fs::path built = IFS_VIEWER_BUILD_JS;
  if (!built.empty() && fs::is_regular_file(built, ec)) return built;
  return std::nullopt;
}

ModelReport::ModelReport() {
  if (const auto js = find_viewer_js()) library_ = slurp(*js);
}

std::string ModelReport::missing_note() {
  return "interactive viewer unavailable: three.min.js not found; run scripts/setup.sh";
}

std::string ModelReport::head_html() const {
  std::string h = "<style>img.ifs-model-view{margin:4px;border:1px solid #ddd}canvas.ifs-viewer{border:1px solid #ccc;"
                  "max-width:100%;touch-action:none;cursor:grab}.ifs-viewer-note{color:#666;font-size:90%}</style>\n";
  return h;
}

bool ModelReport::section(std::string& html, const std::string& title, const fs::path& run_dir,
                          const Trajectory& estimate, const Trajectory* gt, bool with_viewer) {
  html += "<h4>" + html_escape(title) + "</h4>\n";
  fs::path file;
  for (const char* name : {"mesh.ply", "map.ply"})
    if (fs::is_regular_file(run_dir / name)) {
      file = run_dir / name;
      break;
    }
  if (file.empty()) {
    html += "<p class=\"ifs-no-model\">no model (the run wrote neither mesh.ply nor map.ply)</p>\n";
    return false;
  }
  const auto t0 = std::chrono::steady_clock::now();
  ModelScene scene;
  try {
    scene.model = read_mesh_ply(file.string());
  } catch (const std::exception& e) {
    html += "<p class=\"ifs-no-model\">no model: " + html_escape(e.what()) + "</p>\n";
    return false;
  }
  if (scene.model.vertices.empty()) {
    html += "<p class=\"ifs-no-model\">no model (" + html_escape(file.filename().string()) + " is empty)</p>\n";
    return false;
  }
  const bool cloud = scene.model.triangles.empty();
  std::vector<Eigen::Vector3f> gt_pts;
  if (gt) gt_pts = ground_truth_in_model_frame(*gt, estimate);
  if (gt_pts.size() >= 2) scene.paths.push_back({"ground truth", kGroundTruthRgb, gt_pts, false});
  scene.paths.push_back({"estimate", kEstimateRgb, positions(estimate), true});
  scene.up = up_of(estimate);
  const ViewFrame f = view_frame(scene);
  const std::vector<ModelImage> views = render_model_views(scene, f);
  const double render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  char info[256];
  std::snprintf(info, sizeof info, "%s: %zu %s%s; pictures rendered in %.2f s", file.filename().string().c_str(),
                cloud ? scene.model.vertices.size() : scene.model.triangles.size(), cloud ? "points" : "triangles",
                cloud ? "" : (", " + std::to_string(scene.model.vertices.size()) + " vertices").c_str(), render_s);
  html += "<p class=\"ifs-model-info\">" + html_escape(info) + ". Red: the estimated keyframe trajectory (dots: keyframes)" +
          (gt_pts.size() >= 2 ? "; black: the ground truth, aligned onto it" : "") + ".</p>\n<div>";
  for (const auto& v : views)
    html += "<img class=\"ifs-model-view\" alt=\"" + v.name + "\" title=\"" + v.name + "\" src=\"data:image/png;base64," +
            base64(v.png.data(), v.png.size()) + "\">";
  html += "</div>\n";
  if (!with_viewer || !viewer_available()) return false;  // the section's introduction says why
  if (next_id_ == 0)  // the library and the viewer's code once, before the first viewer
    html += "<script>" + script_safe(library_) + "</script>\n<script>" + kViewerJs + "</script>\n";
  const std::string id = "ifs-viewer-" + std::to_string(next_id_++);
  std::size_t shown = 0;
  const std::string payload = viewer_payload(scene, f, shown);
  html += "<canvas class=\"ifs-viewer\" id=\"" + id + "\" width=\"720\" height=\"480\"></canvas>\n<p class=\"ifs-viewer-note\" id=\"" +
          id + "-note\">Interactive: drag to orbit, shift- or right-drag to pan, wheel to zoom, double-click to reset (" +
          std::to_string(shown) + (cloud ? " points" : " triangles") + " shown).</p>\n<script>ifsViewer('" + id + "', " +
          payload + ");</script>\n";
  return true;
}

std::string model_images_script() { return std::string("<script>") + kImagesJs + "</script>\n"; }

}  // namespace ifs::cli
