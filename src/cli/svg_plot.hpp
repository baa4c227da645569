// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// A small SVG plotter for the report: axes with ticks, polylines, markers and bars.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace ifs::cli {

class SvgPlot {
 public:
  SvgPlot(int width_px, int height_px, std::string title, std::string x_label, std::string y_label);

  /// Data bounds; call before adding elements (or use fit()).
  void set_bounds(double x0, double x1, double y0, double y1, bool equal_aspect = false);
  /// Bounds that fit all the given (x, y) series, with a margin.
  void fit(const std::vector<std::vector<std::pair<double, double>>>& series, bool equal_aspect = false);

  void line(const std::vector<std::pair<double, double>>& pts, const std::string& color, double width = 1.5,
            const std::string& label = "", bool dashed = false);
  void markers(const std::vector<std::pair<double, double>>& pts, const std::string& color, double radius = 2.5,
               const std::string& label = "");
  void bars(const std::vector<std::pair<double, double>>& pts, double bar_width, const std::string& color,
            const std::string& label = "");
  void hline(double y, const std::string& color, const std::string& label = "");

  /// The finished <svg> element (class "ifs-plot").
  std::string str() const;

 private:
  double sx(double x) const;
  double sy(double y) const;
  int w_, h_;
  std::string title_, xl_, yl_;
  double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
  std::string body_;
  std::vector<std::pair<std::string, std::string>> legend_;  // color, label
};

/// Colors for the i-th series.
const char* series_color(std::size_t i);

/// Escapes &, <, > and quotes for HTML and XML (SVG) text.
std::string html_escape(const std::string& s);

}  // namespace ifs::cli
