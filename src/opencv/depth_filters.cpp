// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <ifs/opencv/depth_filters.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <type_traits>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/core/error.hpp>

namespace ifs {
namespace {

template <class T>
inline bool valid_depth(T v) noexcept {
  return v > T(0);  // NaN compares false
}

/// The pixels of a filtered frame: the new depth plus the input's storage, which keeps the
/// (untouched) color pixels alive.
struct FilteredPixels {
  std::shared_ptr<const void> inner;
  Image<std::uint8_t> color;  ///< only when the input did not own its pixels
  Image<std::uint16_t> depth_raw;
  Image<float> depth_m;
};

template <class T>
constexpr int cv_type() noexcept {
  return std::is_integral_v<T> ? CV_16UC1 : CV_32FC1;
}

// The depth as a cv::Mat with holes as 0 (float NaN too) and a zero border of r pixels, so
// that the filters' inner loops need no bounds checks (a 0 neighbour is skipped as a hole).
template <class T>
cv::Mat padded_copy(ImageView<const T> in, int r) {
  const cv::Mat wrapped(in.height, in.width, cv_type<T>(), const_cast<T*>(in.data),
                        std::size_t(in.row_stride) * sizeof(T));
  cv::Mat clean = wrapped;
  if constexpr (!std::is_integral_v<T>) {
    clean = wrapped.clone();
    clean.setTo(0.0f, ~(clean > 0.0f));  // NaN and negative values are holes
  }
  cv::Mat out;
  cv::copyMakeBorder(clean, out, r, r, r, r, cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

// Masked median: each valid pixel takes the (lower) median of the valid pixels in its window.
// Pixels whose whole window is valid and inside the image take cv::medianBlur's value (the
// same median, SIMD-fast; 3x3 and 5x5 only); the others are computed here.
template <class T>
void median_filter(ImageView<const T> in, ImageView<T> out, int kernel) {
  const int w = in.width, h = in.height, r = kernel / 2;
  const cv::Mat pad = padded_copy(in, r);
  cv::Mat fast, near_hole;
  if (kernel <= 5) {
    cv::medianBlur(pad, fast, kernel);
    cv::Mat hole = pad == 0;  // the zero border counts as a hole too
    cv::dilate(hole, near_hole, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(kernel, kernel)));
  }
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    std::vector<T> buf(std::size_t(kernel) * kernel);
    for (int v = rows.start; v < rows.end; ++v) {
      const T* src = pad.ptr<T>(v + r) + r;
      const T* fst = fast.empty() ? nullptr : fast.ptr<T>(v + r) + r;
      const unsigned char* nh = near_hole.empty() ? nullptr : near_hole.ptr<unsigned char>(v + r) + r;
      T* dst = out.row(v);
      for (int u = 0; u < w; ++u) {
        if (!valid_depth(src[u])) {
          dst[u] = T(0);
          continue;
        }
        if (fst && !nh[u]) {
          dst[u] = fst[u];
          continue;
        }
        std::size_t n = 0;
        for (int y = -r; y <= r; ++y) {
          const T* p = pad.ptr<T>(v + r + y) + r + u;
          for (int x = -r; x <= r; ++x)
            if (valid_depth(p[x])) buf[n++] = p[x];
        }
        auto mid = buf.begin() + std::ptrdiff_t((n - 1) / 2);
        std::nth_element(buf.begin(), mid, buf.begin() + std::ptrdiff_t(n));
        dst[u] = *mid;
      }
    }
  });
}

// Bilateral over the valid pixels: spatial Gaussian times a range Gaussian looked up in a
// table (range cut off at 4 sigma). Works in the input's units (raw or metres).
template <class T>
void bilateral_filter(ImageView<const T> in, ImageView<T> out, int diameter, double sigma_depth,
                      double sigma_space) {
  const int w = in.width, h = in.height, r = diameter / 2;
  const cv::Mat pad = padded_copy(in, r);
  std::vector<float> spatial(std::size_t(diameter) * diameter);
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      spatial[std::size_t((dy + r) * diameter + dx + r)] =
          float(std::exp(-(dx * dx + dy * dy) / (2.0 * sigma_space * sigma_space)));
  constexpr int kSteps = 1024;  // table entries over [0, 4 sigma]
  const float cutoff = float(4.0 * sigma_depth);
  const float to_index = float(kSteps) / cutoff;
  std::vector<float> range(kSteps + 2);
  for (int i = 0; i <= kSteps + 1; ++i) {
    const double dz = i / double(to_index);
    range[std::size_t(i)] = i > kSteps ? 0.0f : float(std::exp(-dz * dz / (2.0 * sigma_depth * sigma_depth)));
  }
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const T* src = pad.ptr<T>(v + r) + r;
      T* dst = out.row(v);
      for (int u = 0; u < w; ++u) {
        const T c = src[u];
        if (!valid_depth(c)) {
          dst[u] = T(0);
          continue;
        }
        const float zc = float(c);
        float sw = 0.0f, swz = 0.0f;
        for (int dy = -r; dy <= r; ++dy) {
          const T* p = pad.ptr<T>(v + r + dy) + r + u;
          const float* sp = &spatial[std::size_t((dy + r) * diameter + r)];
          for (int dx = -r; dx <= r; ++dx) {
            if (!valid_depth(p[dx])) continue;
            const float z = float(p[dx]);
            const float dz = std::abs(z - zc);
            if (!(dz <= cutoff)) continue;
            const float wt = sp[dx] * range[std::size_t(dz * to_index + 0.5f)];
            sw += wt;
            swz += wt * z;
          }
        }
        // sw >= 1: the centre always contributes with weight 1.
        const float z = swz / sw;
        if constexpr (std::is_integral_v<T>)
          dst[u] = T(std::max(1.0f, std::round(z)));  // a valid pixel stays valid
        else
          dst[u] = z;
      }
    }
  });
}

template <class T>
void run_filter(ImageView<const T> in, ImageView<T> out, const DepthFilterSettings& s, double units_per_metre) {
  if (s.kind == DepthFilterKind::kMedian)
    median_filter(in, out, s.median_kernel);
  else
    bilateral_filter(in, out, s.bilateral_diameter, s.sigma_depth_m * units_per_metre, s.sigma_space_px);
}

}  // namespace

const char* depth_filter_name(DepthFilterKind kind) noexcept {
  switch (kind) {
    case DepthFilterKind::kNone: return "none";
    case DepthFilterKind::kMedian: return "median";
    case DepthFilterKind::kBilateral: return "bilateral";
  }
  return "none";
}

DepthFilterKind parse_depth_filter(std::string_view name) {
  std::string n(name);
  for (char& ch : n) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  for (DepthFilterKind k : {DepthFilterKind::kNone, DepthFilterKind::kMedian, DepthFilterKind::kBilateral})
    if (n == depth_filter_name(k)) return k;
  throw InvalidArgument("unknown depth filter '" + std::string(name) + "' (accepted: none, median, bilateral)");
}

namespace {

// What is wrong with `s` ("" when nothing is), for check_depth_filter_settings and the spec parser.
std::string settings_problem(const DepthFilterSettings& s) {
  auto odd_in_range = [](int k) { return k >= 3 && k <= 15 && k % 2 == 1; };
  if (s.kind == DepthFilterKind::kMedian && !odd_in_range(s.median_kernel))
    return "the median kernel must be odd, 3..15 (got " + std::to_string(s.median_kernel) + ")";
  if (s.kind == DepthFilterKind::kBilateral) {
    if (!odd_in_range(s.bilateral_diameter))
      return "the bilateral diameter must be odd, 3..15 (got " + std::to_string(s.bilateral_diameter) + ")";
    if (!(s.sigma_depth_m > 0.0) || !std::isfinite(s.sigma_depth_m)) return "the bilateral depth sigma must be positive";
    if (!(s.sigma_space_px > 0.0) || !std::isfinite(s.sigma_space_px)) return "the bilateral space sigma must be positive";
  }
  return "";
}

constexpr const char* kSpecForms = "none, median[:K] or bilateral[:D[,SIGMA_DEPTH_M[,SIGMA_SPACE_PX]]]; K and D odd, "
                                   "3..15, the sigmas > 0 (metres, pixels)";

// The shortest %g form that reads back as v.
std::string shortest(double v) {
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace

void check_depth_filter_settings(const DepthFilterSettings& s) {
  const std::string problem = settings_problem(s);
  if (!problem.empty()) throw InvalidArgument("depth filter: " + problem);
}

DepthFilterSettings parse_depth_filter_spec(std::string_view spec) {
  const std::string text(spec);
  auto bad = [&](const std::string& what) {
    throw InvalidArgument("depth filter '" + text + "': " + what + " (accepted: " + kSpecForms + ")");
  };
  const std::size_t colon = text.find(':');
  DepthFilterSettings s;
  try {
    s.kind = parse_depth_filter(text.substr(0, colon));
  } catch (const InvalidArgument&) {
    bad("unknown filter '" + text.substr(0, colon) + "'");
  }
  if (colon == std::string::npos) return s;
  // The parameters: comma-separated numbers, each read in full.
  std::vector<double> values;
  std::size_t at = colon + 1;
  while (true) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string field = text.substr(at, comma - at);
    char* end = nullptr;
    const double v = field.empty() || std::isspace(static_cast<unsigned char>(field[0])) ? 0.0 : std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size() || !std::isfinite(v)) bad("'" + field + "' is not a number");
    values.push_back(v);
    if (comma == text.size()) break;
    at = comma + 1;
  }
  auto whole = [&](double v, const char* what) {
    if (!(v == std::floor(v)) || std::abs(v) > 1e6) bad(std::string("the ") + what + " must be a whole number (got " + shortest(v) + ")");
    return int(v);
  };
  if (s.kind == DepthFilterKind::kNone) bad("'none' takes no parameters");
  if (s.kind == DepthFilterKind::kMedian) {
    if (values.size() != 1) bad("median takes one parameter, the kernel K");
    s.median_kernel = whole(values[0], "median kernel");
  } else {
    if (values.size() > 3) bad("bilateral takes at most three parameters, D,SIGMA_DEPTH_M,SIGMA_SPACE_PX");
    s.bilateral_diameter = whole(values[0], "bilateral diameter");
    if (values.size() > 1) s.sigma_depth_m = values[1];
    if (values.size() > 2) s.sigma_space_px = values[2];
  }
  const std::string problem = settings_problem(s);
  if (!problem.empty()) bad(problem);
  return s;
}

std::string depth_filter_spec(const DepthFilterSettings& s) {
  switch (s.kind) {
    case DepthFilterKind::kNone: return "none";
    case DepthFilterKind::kMedian: return "median:" + std::to_string(s.median_kernel);
    case DepthFilterKind::kBilateral:
      return "bilateral:" + std::to_string(s.bilateral_diameter) + "," + shortest(s.sigma_depth_m) + "," +
             shortest(s.sigma_space_px);
  }
  return "none";
}

Frame filter_depth(const Frame& frame, const DepthFilterSettings& s) {
  check_depth_filter_settings(s);
  if (s.kind == DepthFilterKind::kNone || frame.depth.empty()) return frame;
  const DepthView& d = frame.depth;
  if (d.is_raw() && !(d.metres_per_unit > 0.0))
    throw InvalidArgument("depth filter: the raw depth scale must be positive");
  auto px = std::make_shared<FilteredPixels>();
  if (frame.owning())
    px->inner = frame.storage;
  else if (!frame.color.empty())
    px->color = Image<std::uint8_t>::copy_of(frame.color);
  const int w = d.width(), h = d.height();
  if (d.is_raw()) {
    px->depth_raw = Image<std::uint16_t>(w, h);
    run_filter<std::uint16_t>(d.raw, px->depth_raw.view(), s, 1.0 / d.metres_per_unit);
  } else {
    px->depth_m = Image<float>(w, h);
    run_filter<float>(d.metres, px->depth_m.view(), s, 1.0);
  }
  Frame out = frame;
  if (!frame.owning() && !frame.color.empty()) out.color = px->color.view();
  out.depth = DepthView{};
  if (d.is_raw()) {
    out.depth.raw = px->depth_raw.view();
    out.depth.metres_per_unit = d.metres_per_unit;
  } else {
    out.depth.metres = px->depth_m.view();
  }
  out.storage = std::move(px);
  return out;
}

DepthFilterSource::DepthFilterSource(std::unique_ptr<FrameSource> inner, DepthFilterSettings s)
    : FrameTransform(std::move(inner)), s_(s) {
  check_depth_filter_settings(s_);
}

Frame DepthFilterSource::apply(Frame f) const { return filter_depth(f, s_); }

}  // namespace ifs
