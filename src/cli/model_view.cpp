// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "model_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include <ifs/opencv/image_codec.hpp>

namespace ifs::cli {

namespace {

// Every k-th vertex, so that at most `n` are looked at (for the axes and bounds).
std::vector<Eigen::Vector3f> sample(const std::vector<Eigen::Vector3f>& v, std::size_t n) {
  const std::size_t step = std::max<std::size_t>(1, v.size() / n);
  std::vector<Eigen::Vector3f> s;
  for (std::size_t i = 0; i < v.size(); i += step) s.push_back(v[i]);
  return s;
}

// The q-quantile of x (0 <= q <= 1); x is reordered.
float quantile(std::vector<float>& x, double q) {
  if (x.empty()) return 0.0f;
  const auto k = std::size_t(std::lround(q * double(x.size() - 1)));
  std::nth_element(x.begin(), x.begin() + long(k), x.end());
  return x[k];
}

Eigen::Vector3f any_perpendicular(const Eigen::Vector3f& u) {
  const Eigen::Vector3f t = std::abs(u.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  return (t - t.dot(u) * u).normalized();
}

// One orthographic view: the viewer sits along +dir (scene -> viewer), `screen_up` is up.
struct Camera {
  Eigen::Vector3f right, up, dir, centre;
  float scale = 1, x0 = 0, y0 = 0;
  int w = 0, h = 0;
  Eigen::Vector3f project(const Eigen::Vector3f& p) const {  // pixel x, pixel y, depth (larger: nearer)
    const Eigen::Vector3f q = p - centre;
    return {(q.dot(right) - x0) * scale, float(h) - (q.dot(up) - y0) * scale, q.dot(dir)};
  }
};

Camera make_camera(const Eigen::Vector3f& dir, const Eigen::Vector3f& up_hint, const ModelScene& scene,
                   const ViewFrame& f, int w, int h) {
  Camera c;
  c.dir = dir.normalized();
  c.up = (up_hint - up_hint.dot(c.dir) * c.dir).normalized();
  c.right = c.up.cross(c.dir);
  c.centre = f.centre;
  c.w = w, c.h = h;
  // Bounds: the model's 0.5 .. 99.5 % (stray vertices do not shrink it), and every path point.
  std::vector<float> xs, ys;
  for (const auto& p : sample(scene.model.vertices, 20000)) {
    xs.push_back((p - c.centre).dot(c.right));
    ys.push_back((p - c.centre).dot(c.up));
  }
  float xlo = quantile(xs, 0.005), xhi = quantile(xs, 0.995), ylo = quantile(ys, 0.005), yhi = quantile(ys, 0.995);
  for (const auto& path : scene.paths)
    for (const auto& p : path.points) {
      const float x = (p - c.centre).dot(c.right), y = (p - c.centre).dot(c.up);
      xlo = std::min(xlo, x), xhi = std::max(xhi, x), ylo = std::min(ylo, y), yhi = std::max(yhi, y);
    }
  const float margin = 12, span_x = std::max(xhi - xlo, 1e-3f), span_y = std::max(yhi - ylo, 1e-3f);
  c.scale = std::min((float(w) - 2 * margin) / span_x, (float(h) - 2 * margin - 14) / span_y);
  // Centre the bounds in the image (the title line takes the top 14 px).
  c.x0 = xlo - (float(w) / c.scale - span_x) / 2;
  c.y0 = ylo - (float(h - 14) / c.scale - span_y) / 2;
  return c;
}

struct Raster {
  cv::Mat3b image;
  cv::Mat1f depth;
};

Eigen::Vector3f color_of(const TriangleMesh& m, std::size_t i) {
  if (m.colors.size() != m.vertices.size()) return {200, 200, 200};
  const auto& c = m.colors[i];
  return {float(c[0]), float(c[1]), float(c[2])};
}

// Triangles facing the viewer (they face the free space: the walls between the viewer and the
// trajectory are culled), flat shaded by their normal, vertex colours interpolated.
void draw_triangles(const TriangleMesh& m, const Camera& c, Raster& r) {
  const Eigen::Vector3f light = (c.dir + 0.35f * c.up + 0.25f * c.right).normalized();
  std::vector<Eigen::Vector3f> px(m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) px[i] = c.project(m.vertices[i]);
  for (const auto& t : m.triangles) {
    const Eigen::Vector3f& a = m.vertices[t[0]];
    const Eigen::Vector3f n = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a);
    const float nn = n.norm();
    if (!(nn > 0) || n.dot(c.dir) <= 0) continue;
    const float shade = 0.3f + 0.7f * std::max(0.0f, n.dot(light) / nn);
    const Eigen::Vector3f &p0 = px[t[0]], &p1 = px[t[1]], &p2 = px[t[2]];
    const float area = (p1.x() - p0.x()) * (p2.y() - p0.y()) - (p1.y() - p0.y()) * (p2.x() - p0.x());
    if (std::abs(area) < 1e-12f) continue;
    const int x0 = std::max(0, int(std::floor(std::min({p0.x(), p1.x(), p2.x()}))));
    const int x1 = std::min(c.w - 1, int(std::ceil(std::max({p0.x(), p1.x(), p2.x()}))));
    const int y0 = std::max(0, int(std::floor(std::min({p0.y(), p1.y(), p2.y()}))));
    const int y1 = std::min(c.h - 1, int(std::ceil(std::max({p0.y(), p1.y(), p2.y()}))));
    if (x0 > x1 || y0 > y1) continue;
    const Eigen::Vector3f c0 = color_of(m, t[0]) * shade, c1 = color_of(m, t[1]) * shade,
                          c2 = color_of(m, t[2]) * shade;
    const float inv = 1.0f / area;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const float qx = float(x) + 0.5f, qy = float(y) + 0.5f;
        const float w0 = ((p1.x() - qx) * (p2.y() - qy) - (p1.y() - qy) * (p2.x() - qx)) * inv;
        const float w1 = ((p2.x() - qx) * (p0.y() - qy) - (p2.y() - qy) * (p0.x() - qx)) * inv;
        const float w2 = 1.0f - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const float z = w0 * p0.z() + w1 * p1.z() + w2 * p2.z();
        float& zb = r.depth(y, x);
        if (z <= zb) continue;
        zb = z;
        const Eigen::Vector3f col = w0 * c0 + w1 * c1 + w2 * c2;
        r.image(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(col.z()), cv::saturate_cast<uchar>(col.y()),
                                  cv::saturate_cast<uchar>(col.x()));
      }
  }
}

// Square splats, darker with distance (a depth cue: a cloud has no normals).
void draw_points(const TriangleMesh& m, const Camera& c, float radius, Raster& r) {
  float zlo = std::numeric_limits<float>::max(), zhi = -zlo;
  std::vector<Eigen::Vector3f> px(m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    px[i] = c.project(m.vertices[i]);
    zlo = std::min(zlo, px[i].z()), zhi = std::max(zhi, px[i].z());
  }
  const int s = std::max(1, int(std::lround(0.75f * radius * c.scale)));  // half-width + 1
  for (std::size_t i = 0; i < px.size(); ++i) {
    const float shade = 0.55f + 0.45f * (px[i].z() - zlo) / std::max(zhi - zlo, 1e-6f);
    const Eigen::Vector3f col = color_of(m, i) * shade;
    const cv::Vec3b bgr(cv::saturate_cast<uchar>(col.z()), cv::saturate_cast<uchar>(col.y()),
                        cv::saturate_cast<uchar>(col.x()));
    const int cx = int(px[i].x()), cy = int(px[i].y());
    for (int y = std::max(0, cy - s + 1); y <= std::min(c.h - 1, cy + s - 1); ++y)
      for (int x = std::max(0, cx - s + 1); x <= std::min(c.w - 1, cx + s - 1); ++x)
        if (px[i].z() > r.depth(y, x)) r.depth(y, x) = px[i].z(), r.image(y, x) = bgr;
  }
}

// The paths over the model (not depth tested: the trajectory stays visible).
void draw_paths(const std::vector<ViewPath>& paths, const Camera& c, Raster& r) {
  for (const auto& path : paths) {
    const cv::Scalar col(path.rgb[2], path.rgb[1], path.rgb[0]);
    std::vector<cv::Point> pts;
    for (const auto& p : path.points) {
      const Eigen::Vector3f q = c.project(p);
      pts.emplace_back(int(std::lround(q.x() * 4)), int(std::lround(q.y() * 4)));  // 2 fractional bits
    }
    if (pts.size() >= 2) cv::polylines(r.image, pts, false, col, 2, cv::LINE_AA, 2);
    if (path.dots)
      for (const auto& p : pts) cv::circle(r.image, p, 3 * 4, col, cv::FILLED, cv::LINE_AA, 2);
  }
}

// The normal of the model's horizontal surfaces (a room's floor, table tops) nearest `hint`:
// starting from the hint, the area-weighted mean of the face normals within a cone around the
// current estimate, the cone narrowing (a cameras' mean up direction is tilted by their mean
// pitch: a handheld camera looks down). The hint when no surface lies within 40 deg of it.
Eigen::Vector3f refined_up(const TriangleMesh& m, const Eigen::Vector3f& hint) {
  std::vector<Eigen::Vector3f> normals;  // area-weighted
  const std::size_t step = std::max<std::size_t>(1, m.triangles.size() / 50000);
  for (std::size_t i = 0; i < m.triangles.size(); i += step) {
    const auto& t = m.triangles[i];
    normals.push_back((m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]));
  }
  Eigen::Vector3f up = hint;
  for (const float cone_deg : {40.0f, 30.0f, 20.0f, 12.0f, 12.0f}) {
    const float c = std::cos(cone_deg * float(M_PI) / 180.0f);
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (const auto& n : normals) {
      const float area = n.norm(), d = area > 0 ? n.dot(up) / area : 0;
      if (std::abs(d) > c) sum += d > 0 ? n : Eigen::Vector3f(-n);  // floors and ceilings alike
    }
    if (sum.norm() <= 0) return up;
    up = sum.normalized();
  }
  return up;
}

}  // namespace

// On a grid of cells much larger than it, a surface sampled at
// spacing s puts (cell / s)^2 points into each cell it crosses.
float point_spacing(const TriangleMesh& m, const ViewFrame& f) {
  if (m.vertices.empty()) return 0.01f;
  const float cell = f.radius / 40;
  std::unordered_map<std::uint64_t, int> occupied;
  for (const auto& p : m.vertices) {
    const Eigen::Vector3f q = (p - f.centre) / cell + Eigen::Vector3f::Constant(1 << 20);
    auto bits = [](float x) { return std::uint64_t(std::max(0.0f, x)) & 0x1fffff; };
    ++occupied[bits(q.x()) | bits(q.y()) << 21 | bits(q.z()) << 42];
  }
  return std::clamp(cell * std::sqrt(float(occupied.size()) / float(m.vertices.size())), 0.002f, 0.1f);
}

ViewFrame view_frame(const ModelScene& scene) {
  ViewFrame f;
  std::vector<Eigen::Vector3f> pts = sample(scene.model.vertices, 20000);
  if (pts.empty())
    for (const auto& path : scene.paths) pts.insert(pts.end(), path.points.begin(), path.points.end());
  if (pts.empty()) return f;
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  for (const auto& p : pts) mean += p;
  mean /= float(pts.size());
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> es(cov);  // eigenvalues ascending
  if (scene.up && scene.up->norm() > 0) {
    f.up = refined_up(scene.model, scene.up->normalized());
  } else {
    f.up = es.eigenvectors().col(0).normalized();
    if (f.up.dot(-Eigen::Vector3f::UnitY()) < 0) f.up = -f.up;  // cameras' y points down
  }
  // The horizontal major axis: the principal axis of largest spread, made horizontal.
  Eigen::Vector3f major = Eigen::Vector3f::Zero();
  for (int k = 2; k >= 0 && major.norm() < 1e-3f; --k) {
    const Eigen::Vector3f e = es.eigenvectors().col(k);
    major = e - e.dot(f.up) * f.up;
  }
  f.major = major.norm() < 1e-3f ? any_perpendicular(f.up) : Eigen::Vector3f(major.normalized());
  f.minor = f.up.cross(f.major);
  // Centre and radius from the 1 .. 99 % of each coordinate.
  Eigen::Vector3f lo, hi;
  for (int k = 0; k < 3; ++k) {
    std::vector<float> x;
    for (const auto& p : pts) x.push_back(p(k));
    lo(k) = quantile(x, 0.01), hi(k) = quantile(x, 0.99);
  }
  f.centre = 0.5f * (lo + hi);
  f.radius = std::max(0.5f * (hi - lo).norm(), 0.05f);
  return f;
}

std::vector<ModelImage> render_model_views(const ModelScene& scene, const ViewFrame& f, const RenderOptions& o) {
  std::vector<ModelImage> out;
  if (scene.model.vertices.empty()) return out;
  const bool cloud = scene.model.triangles.empty();
  const TriangleMesh small = decimate(scene.model, cloud ? o.max_points : o.max_triangles);
  const TriangleMesh& m = small.vertices.empty() ? scene.model : small;
  const float el = 35.0f * float(M_PI) / 180.0f;
  const struct {
    const char* name;
    Eigen::Vector3f dir, up;
  } views[] = {
      {"top-down", f.up, f.minor},
      {"side", -f.minor, f.up},
      {"oblique", std::cos(el) * (-f.minor * 0.8f + f.major * 0.6f).normalized() + std::sin(el) * f.up, f.up},
  };
  const float spacing = cloud ? point_spacing(m, f) : 0;
  for (const auto& v : views) {
    // A view straight down needs another screen-up than the world's up.
    const Camera c = make_camera(v.dir, v.up, scene, f, o.width, o.height);
    Raster r{cv::Mat3b(o.height, o.width, cv::Vec3b(250, 250, 250)),
             cv::Mat1f(o.height, o.width, -std::numeric_limits<float>::infinity())};
    if (cloud)
      draw_points(m, c, spacing, r);
    else
      draw_triangles(m, c, r);
    draw_paths(scene.paths, c, r);
    cv::putText(r.image, v.name, {6, 13}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    ModelImage img{v.name, {}};
    img.png = encode_png(r.image);
    out.push_back(std::move(img));
  }
  return out;
}

TriangleMesh decimate(const TriangleMesh& mesh, std::size_t max_elements) {
  const bool cloud = mesh.triangles.empty();
  auto count = [&](const TriangleMesh& m) { return cloud ? m.vertices.size() : m.triangles.size(); };
  if (count(mesh) <= max_elements || max_elements == 0) return mesh;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const auto& p : mesh.vertices) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  // A surface of E elements at spacing s: E ~ area / s^2, so s grows with sqrt(E / max).
  double cell;
  if (cloud) {
    cell = std::cbrt(double((hi - lo).prod()) / double(mesh.vertices.size()));
  } else {
    double edges = 0;
    const std::size_t step = std::max<std::size_t>(1, mesh.triangles.size() / 5000);
    std::size_t n = 0;
    for (std::size_t i = 0; i < mesh.triangles.size(); i += step, ++n)
      edges += (mesh.vertices[mesh.triangles[i][0]] - mesh.vertices[mesh.triangles[i][1]]).norm();
    cell = edges / double(std::max<std::size_t>(n, 1));
  }
  // Starts finer than the estimate (vertices on a voxel grid merge early) and coarsens.
  cell = 0.6 * std::max(cell, 1e-6) * std::sqrt(double(count(mesh)) / double(max_elements));
  const bool colored = mesh.colors.size() == mesh.vertices.size();
  for (int attempt = 0; attempt < 60; ++attempt, cell *= 1.1) {
    TriangleMesh out;
    std::unordered_map<std::uint64_t, std::uint32_t> index;
    std::vector<Eigen::Vector3d> sum, rgb;
    std::vector<std::uint32_t> n, remap(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const Eigen::Vector3f q = (mesh.vertices[i] - lo) / float(cell);
      auto bits = [](float x) { return std::uint64_t(x) & 0x1fffff; };
      const std::uint64_t key = bits(q.x()) | bits(q.y()) << 21 | bits(q.z()) << 42;
      const auto [it, added] = index.emplace(key, std::uint32_t(sum.size()));
      if (added) sum.emplace_back(Eigen::Vector3d::Zero()), rgb.emplace_back(Eigen::Vector3d::Zero()), n.push_back(0);
      const std::uint32_t j = it->second;
      remap[i] = j;
      sum[j] += mesh.vertices[i].cast<double>(), ++n[j];
      if (colored) rgb[j] += Eigen::Vector3d(mesh.colors[i][0], mesh.colors[i][1], mesh.colors[i][2]);
    }
    for (std::size_t j = 0; j < sum.size(); ++j) {
      out.vertices.push_back((sum[j] / double(n[j])).cast<float>());
      if (colored) {
        const Eigen::Vector3d c = rgb[j] / double(n[j]);
        out.colors.push_back({std::uint8_t(std::lround(c.x())), std::uint8_t(std::lround(c.y())),
                              std::uint8_t(std::lround(c.z()))});
      }
    }
    for (const auto& t : mesh.triangles) {
      const std::array<std::uint32_t, 3> u{remap[t[0]], remap[t[1]], remap[t[2]]};
      if (u[0] != u[1] && u[1] != u[2] && u[0] != u[2]) out.triangles.push_back(u);
    }
    if (count(out) <= max_elements) return out;
  }
  return {};
}

std::string base64(const void* data, std::size_t n) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* b = static_cast<const unsigned char*>(data);
  std::string s;
  s.reserve((n + 2) / 3 * 4);
  for (std::size_t i = 0; i < n; i += 3) {
    const std::uint32_t v = std::uint32_t(b[i]) << 16 | (i + 1 < n ? std::uint32_t(b[i + 1]) << 8 : 0) |
                            (i + 2 < n ? std::uint32_t(b[i + 2]) : 0);
    s += k[v >> 18 & 63];
    s += k[v >> 12 & 63];
    s += i + 1 < n ? k[v >> 6 & 63] : '=';
    s += i + 2 < n ? k[v & 63] : '=';
  }
  return s;
}

}  // namespace ifs::cli
