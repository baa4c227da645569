// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace ifs::cli {

namespace {

constexpr int kLeft = 62, kRight = 14, kTop = 30, kBottom = 44;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

// A tick's value with as many decimals as the step needs to be written exactly (0.25: two;
// one would print 0.75 as "0.8").
std::string tick_label(double v, double step) {
  char b[32];
  int digits = 0;
  for (double scaled = step; digits < 6 && std::abs(scaled - std::round(scaled)) > 1e-6 * std::max(1.0, scaled);
       scaled *= 10)
    ++digits;
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

double nice_step(double range) {
  if (!(range > 0)) return 1;
  const double raw = range / 5.0, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * mag) return m * mag;
  return 10 * mag;
}

}  // namespace

const char* series_color(std::size_t i) {
  static const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                  "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
  return kColors[i % (sizeof kColors / sizeof *kColors)];
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

SvgPlot::SvgPlot(int width_px, int height_px, std::string title, std::string x_label, std::string y_label)
    : w_(width_px), h_(height_px), title_(std::move(title)), xl_(std::move(x_label)), yl_(std::move(y_label)) {}

void SvgPlot::set_bounds(double x0, double x1, double y0, double y1, bool equal_aspect) {
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) y1 = y0 + 1;
  if (equal_aspect) {
    const double pw = w_ - kLeft - kRight, ph = h_ - kTop - kBottom;
    const double sxr = (x1 - x0) / pw, syr = (y1 - y0) / ph, s = std::max(sxr, syr);
    const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    x0 = cx - s * pw / 2, x1 = cx + s * pw / 2, y0 = cy - s * ph / 2, y1 = cy + s * ph / 2;
  }
  x0_ = x0, x1_ = x1, y0_ = y0, y1_ = y1;
}

void SvgPlot::fit(const std::vector<std::vector<std::pair<double, double>>>& series, bool equal_aspect) {
  double a = std::numeric_limits<double>::max(), b = -a, c = a, d = -a;
  for (const auto& s : series)
    for (const auto& [x, y] : s) a = std::min(a, x), b = std::max(b, x), c = std::min(c, y), d = std::max(d, y);
  if (a > b) a = 0, b = 1, c = 0, d = 1;
  const double mx = 0.04 * (b - a) + 1e-9, my = 0.06 * (d - c) + 1e-9;
  set_bounds(a - mx, b + mx, c - my, d + my, equal_aspect);
}

double SvgPlot::sx(double x) const { return kLeft + (x - x0_) / (x1_ - x0_) * (w_ - kLeft - kRight); }
double SvgPlot::sy(double y) const { return h_ - kBottom - (y - y0_) / (y1_ - y0_) * (h_ - kTop - kBottom); }

void SvgPlot::line(const std::vector<std::pair<double, double>>& pts, const std::string& color, double width,
                   const std::string& label, bool dashed) {
  if (pts.empty()) return;
  body_ += "<polyline class=\"series\" fill=\"none\" stroke=\"" + color + "\" stroke-width=\"" + num(width) + "\"" +
           (dashed ? " stroke-dasharray=\"5,3\"" : "") + " points=\"";
  for (const auto& [x, y] : pts) body_ += num(sx(x)) + "," + num(sy(y)) + " ";
  body_ += "\"/>\n";
  if (!label.empty()) legend_.emplace_back(color, label);
}

void SvgPlot::markers(const std::vector<std::pair<double, double>>& pts, const std::string& color, double radius,
                      const std::string& label) {
  for (const auto& [x, y] : pts)
    body_ += "<circle class=\"marker\" cx=\"" + num(sx(x)) + "\" cy=\"" + num(sy(y)) + "\" r=\"" + num(radius) +
             "\" fill=\"" + color + "\"/>\n";
  if (!label.empty()) legend_.emplace_back(color, label);
}

void SvgPlot::bars(const std::vector<std::pair<double, double>>& pts, double bar_width, const std::string& color,
                   const std::string& label) {
  for (const auto& [x, y] : pts) {
    const double l = sx(x - bar_width / 2), r = sx(x + bar_width / 2), t = sy(std::max(0.0, y)), b = sy(0.0);
    body_ += "<rect class=\"bar\" x=\"" + num(l) + "\" y=\"" + num(std::min(t, b)) + "\" width=\"" +
             num(std::max(1.0, r - l - 1)) + "\" height=\"" + num(std::abs(b - t)) + "\" fill=\"" + color + "\"/>\n";
  }
  if (!label.empty()) legend_.emplace_back(color, label);
}

void SvgPlot::hline(double y, const std::string& color, const std::string& label) {
  body_ += "<line x1=\"" + num(sx(x0_)) + "\" x2=\"" + num(sx(x1_)) + "\" y1=\"" + num(sy(y)) + "\" y2=\"" +
           num(sy(y)) + "\" stroke=\"" + color + "\" stroke-dasharray=\"6,3\"/>\n";
  if (!label.empty()) legend_.emplace_back(color, label);
}

std::string SvgPlot::str() const {
  std::string s = "<svg class=\"ifs-plot\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(w_) +
                  "\" height=\"" + std::to_string(h_) + "\" viewBox=\"0 0 " + std::to_string(w_) + " " +
                  std::to_string(h_) + "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + std::to_string(w_ / 2) + "\" y=\"18\" text-anchor=\"middle\" font-size=\"13\">" +
       html_escape(title_) + "</text>\n";
  // Axes and ticks.
  const double xs = nice_step(x1_ - x0_), ys = nice_step(y1_ - y0_);
  s += "<g stroke=\"#ddd\">";
  for (double x = std::ceil(x0_ / xs) * xs; x <= x1_; x += xs)
    s += "<line x1=\"" + num(sx(x)) + "\" x2=\"" + num(sx(x)) + "\" y1=\"" + num(sy(y0_)) + "\" y2=\"" + num(sy(y1_)) +
         "\"/>";
  for (double y = std::ceil(y0_ / ys) * ys; y <= y1_; y += ys)
    s += "<line x1=\"" + num(sx(x0_)) + "\" x2=\"" + num(sx(x1_)) + "\" y1=\"" + num(sy(y)) + "\" y2=\"" + num(sy(y)) +
         "\"/>";
  s += "</g>\n<g fill=\"#444\">";
  for (double x = std::ceil(x0_ / xs) * xs; x <= x1_; x += xs)
    s += "<text x=\"" + num(sx(x)) + "\" y=\"" + num(sy(y0_) + 14) + "\" text-anchor=\"middle\">" + tick_label(x, xs) +
         "</text>";
  for (double y = std::ceil(y0_ / ys) * ys; y <= y1_; y += ys)
    s += "<text x=\"" + num(sx(x0_) - 4) + "\" y=\"" + num(sy(y) + 4) + "\" text-anchor=\"end\">" + tick_label(y, ys) +
         "</text>";
  s += "</g>\n";
  s += "<rect x=\"" + num(sx(x0_)) + "\" y=\"" + num(sy(y1_)) + "\" width=\"" + num(sx(x1_) - sx(x0_)) +
       "\" height=\"" + num(sy(y0_) - sy(y1_)) + "\" fill=\"none\" stroke=\"#888\"/>\n";
  s += "<text x=\"" + num((sx(x0_) + sx(x1_)) / 2) + "\" y=\"" + std::to_string(h_ - 8) +
       "\" text-anchor=\"middle\">" + html_escape(xl_) + "</text>\n";
  s += "<text transform=\"translate(14," + num((sy(y0_) + sy(y1_)) / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
       html_escape(yl_) + "</text>\n";
  s += "<svg x=\"" + num(sx(x0_)) + "\" y=\"" + num(sy(y1_)) + "\" width=\"" + num(sx(x1_) - sx(x0_)) + "\" height=\"" +
       num(sy(y0_) - sy(y1_)) + "\" overflow=\"hidden\"><g transform=\"translate(" +
       num(-sx(x0_)) + "," + num(-sy(y1_)) + ")\">\n" + body_ + "</g></svg>\n";
  double ly = sy(y1_) + 14;
  for (const auto& [c, l] : legend_) {
    s += "<rect x=\"" + num(sx(x1_) - 150) + "\" y=\"" + num(ly - 9) + "\" width=\"10\" height=\"10\" fill=\"" + c +
         "\"/><text x=\"" + num(sx(x1_) - 135) + "\" y=\"" + num(ly) + "\">" + html_escape(l) + "</text>\n";
    ly += 14;
  }
  return s + "</svg>\n";
}

}  // namespace ifs::cli
