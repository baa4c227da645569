// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Pictures of a run's model for the report, without a GPU: a z-buffered software rasteriser for
// triangle meshes (mesh.ply) and point splats for clouds (map.ply), shaded by normal x vertex
// colour, with the trajectories drawn over it, from three viewpoints (top-down, side, oblique)
// chosen from the cameras' up direction and the model's principal axes. Also the vertex
// clustering that bounds a model's size for the report's interactive viewer.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <ifs/mapping/tsdf.hpp>

namespace ifs::cli {

/// A polyline over the model (a trajectory), optionally with a dot at every vertex (keyframes).
struct ViewPath {
  std::string label;
  std::array<std::uint8_t, 3> rgb{0, 0, 0};
  std::vector<Eigen::Vector3f> points;
  bool dots = false;
};

/// What a view shows: the model (no triangles: a point cloud) and paths in the model's frame.
struct ModelScene {
  TriangleMesh model;
  std::vector<ViewPath> paths;
  /// The world's up direction, e.g. from the cameras' orientations (-y of the camera frames);
  /// without it, the model's axis of least spread.
  std::optional<Eigen::Vector3f> up;
};

/// The frame the views are set in: up, the horizontal principal axes (major, minor), the
/// centre and a radius of the model (robust to stray vertices).
struct ViewFrame {
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ(), major = Eigen::Vector3f::UnitX(), minor = Eigen::Vector3f::UnitY();
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  float radius = 1.0f;
};

ViewFrame view_frame(const ModelScene& scene);

/// The spacing of a cloud's points [m] (from how many cells of a coarse grid they occupy).
float point_spacing(const TriangleMesh& cloud, const ViewFrame& frame);

/// One rendered view, PNG encoded.
struct ModelImage {
  std::string name;  ///< "top-down", "side", "oblique"
  std::vector<unsigned char> png;
};

struct RenderOptions {
  int width = 480, height = 360;
  std::size_t max_triangles = 400000;  ///< larger meshes are decimated first (vertex clustering)
  std::size_t max_points = 400000;     ///< the same for clouds
};

/// The three views; empty when the model has no vertices.
std::vector<ModelImage> render_model_views(const ModelScene& scene, const ViewFrame& frame,
                                           const RenderOptions& o = {});

/// `mesh` with its vertices merged on a grid coarse enough that at most max_elements triangles
/// (a mesh) or vertices (a cloud) remain; colours averaged, degenerate triangles dropped. The
/// mesh itself when it is already small enough.
TriangleMesh decimate(const TriangleMesh& mesh, std::size_t max_elements);

/// RFC 4648 base64 of `n` bytes.
std::string base64(const void* data, std::size_t n);

}  // namespace ifs::cli
