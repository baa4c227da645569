// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The report's model views: each run's model (mesh.ply or map.ply) as three static pictures
// with its trajectory (model_view.hpp; always) and, for the first few models, an interactive
// 3D viewer (three.js, inlined into the report when it is installed; see find_viewer_js).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include <ifs/core/trajectory.hpp>

namespace ifs::cli {

/// The three.js build the viewer inlines: $IFS_VIEWER_JS when set (even when that file is
/// missing), else <exe dir>/../share/ifs/viewer/three.min.js, else the build tree's copy that
/// scripts/setup.sh fetches with npm (IFS_VIEWER_BUILD_JS). nullopt when none exists.
std::optional<std::filesystem::path> find_viewer_js();

/// Models per input that get an interactive viewer (every model gets the static pictures).
inline constexpr std::size_t kViewersPerInput = 2;
/// The viewer's bound on a model: triangles of a mesh, points of a cloud (vertex clustering).
inline constexpr std::size_t kViewerMaxTriangles = 120000, kViewerMaxPoints = 150000;

class ModelReport {
 public:
  /// Looks the viewer library up once (find_viewer_js).
  ModelReport();

  bool viewer_available() const { return !library_.empty(); }

  /// For the report's <head>: the style of the model sections. (The library and the viewer's
  /// code come with the first viewer, so that a report without one does not carry them.)
  std::string head_html() const;

  /// The section of one run: title, the model's size, three pictures and (with_viewer and the
  /// library present) a viewer; "no model" when run_dir has neither mesh.ply nor map.ply or it is
  /// empty or unreadable. `estimate` is the run's trajectory (in the model's frame); `gt`, when
  /// given, is drawn too, aligned onto the estimate. Returns whether a viewer was written.
  bool section(std::string& html, const std::string& title, const std::filesystem::path& run_dir,
               const Trajectory& estimate, const Trajectory* gt, bool with_viewer);

  /// The line the report shows where a viewer would be when the library is missing.
  static std::string missing_note();

 private:
  std::string library_;
  int next_id_ = 0;
};

/// For the end of the report: marks each picture with its decoded size (data-decoded="WxH").
std::string model_images_script();

}  // namespace ifs::cli
