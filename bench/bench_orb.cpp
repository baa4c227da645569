// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// ORB's two detectors (FeatureSettings::orb_detector: grid, opencv) on the same real frames:
// every 10th frame of 7scenes-seq (100 frames) as they are, with the library's gait blur
// (directional, horizontal; at the default 1.5 Hz every 10th frame falls mid-stride, so the
// default gait blur is its maximum, 40 px; also at a 10 px maximum) and with the contrast
// scaled down 4x. Prints a markdown table:
//
//   ifs_bench_orb [--frames N]      (data: $IFS_DATA_DIR/7scenes-seq)
//
// keypoints   detected per frame (before the depth check) and with valid depth (the extractor's)
// cells       occupied cells of an 8x6 grid over the image (of 48), by the detected keypoints
// repeat      share of the sharp frame's keypoints with one of the variant's within 3 px at the
//             same octave +-1
// matched     brute-force matches (ratio test) sharp -> variant whose keypoints lie within 3 px
//             (the variants do not move the scene): descriptor inliers per frame
// time        median wall time of FeatureExtractor::extract per frame (gray conversion, ORB,
//             depth look-up), on the frames of that row
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/core/frame.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/opencv/folder_sources.hpp>
#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/sim/gait_blur.hpp>

#include "../src/opencv/grid_orb.hpp"
#include "bench_util.hpp"

namespace {

using Clock = std::chrono::steady_clock;

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("IFS_DATA_DIR"); env && *env) return env;
  return IFS_BENCH_DATA_DIR;
}

/// `f` with its color replaced by `color` (same size and channel order); depth and the rest shared.
ifs::Frame with_color(const ifs::Frame& f, ifs::Image<std::uint8_t> color) {
  struct Keep {
    std::shared_ptr<const void> original;
    ifs::Image<std::uint8_t> color;
  };
  auto keep = std::make_shared<Keep>(Keep{f.storage, std::move(color)});
  ifs::Frame out = f;
  out.color = keep->color.view();
  out.storage = std::move(keep);
  return out;
}

/// The gait blur of the frame's color as GaitBlurSource applies it (kLinear, horizontal).
ifs::Frame gait_blurred(const ifs::Frame& f, double max_blur_px) {
  ifs::GaitBlurSettings s;
  s.max_blur_px = max_blur_px;
  const double len = s.blur_px(f.timestamp_s);
  if (len < s.sharp_below_px) return f;
  return with_color(f, ifs::directional_blur(f.color, len, s.direction_deg));
}

/// The frame's color with its contrast scaled down 4x about gray level 128.
ifs::Frame low_contrast(const ifs::Frame& f) {
  ifs::Image<std::uint8_t> out(f.color.width, f.color.height, f.color.channels);
  for (int y = 0; y < f.color.height; ++y)
    for (int x = 0; x < f.color.width * f.color.channels; ++x)
      out.view().row(y)[x] = std::uint8_t(96 + (f.color.row(y)[x] + 2) / 4);
  return with_color(f, std::move(out));
}

cv::Mat gray_of(const ifs::Frame& f) {
  const cv::Mat color(f.color.height, f.color.width, CV_8UC(f.color.channels), const_cast<std::uint8_t*>(f.color.data),
                      std::size_t(f.color.row_stride));
  cv::Mat gray;
  if (f.color.channels == 1) return color.clone();
  cv::cvtColor(color, gray, f.color_order == ifs::ColorOrder::kBGR ? cv::COLOR_BGR2GRAY : cv::COLOR_RGB2GRAY);
  return gray;
}

std::vector<cv::KeyPoint> detect(ifs::OrbDetector d, const ifs::Frame& frame) {
  const cv::Mat gray = gray_of(frame);
  if (d == ifs::OrbDetector::kGrid) return ifs::detail::detect_grid_orb(gray, ifs::detail::GridOrbParams{});
  const ifs::FeatureSettings s;
  std::vector<cv::KeyPoint> kps;
  cv::ORB::create(s.max_features, s.orb_scale_factor, s.orb_levels, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31,
                  s.orb_fast_threshold)
      ->detect(gray, kps);
  cv::KeyPointsFilter::retainBest(kps, s.max_features);
  return kps;
}

int occupied_cells(const std::vector<cv::KeyPoint>& kps) {
  std::set<int> cells;
  for (const cv::KeyPoint& k : kps) cells.insert(int(k.pt.y * 6.0f / 480.0f) * 8 + int(k.pt.x * 8.0f / 640.0f));
  return int(cells.size());
}

double repeatability(const std::vector<cv::KeyPoint>& sharp, const std::vector<cv::KeyPoint>& other) {
  if (sharp.empty()) return 0.0;
  int hit = 0;
  for (const cv::KeyPoint& a : sharp)
    for (const cv::KeyPoint& b : other)
      if (std::abs(a.octave - b.octave) <= 1 && std::hypot(a.pt.x - b.pt.x, a.pt.y - b.pt.y) <= 3.0f) {
        ++hit;
        break;
      }
  return double(hit) / double(sharp.size());
}

int matched_within(const ifs::FrameFeatures& a, const ifs::FrameFeatures& b, double px) {
  int n = 0;
  for (const ifs::Match& m : ifs::BruteForceMatcher{}.match(a, b)) {
    const auto& p = a.keypoints[std::size_t(m.query)];
    const auto& q = b.keypoints[std::size_t(m.train)];
    if (std::hypot(p.x() - q.x(), p.y() - q.y()) <= px) ++n;
  }
  return n;
}

struct Row {
  double detected = 0, with_depth = 0, cells = 0, repeat = 0, matched = 0;
  std::vector<double> ms;
};

}  // namespace

int main(int argc, char** argv) {
  int n_frames = 100;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc) {
      n_frames = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: ifs_bench_orb [--frames N]   (every 10th frame of 7scenes-seq, N <= 100)\n");
      return 2;
    }
  }
  std::vector<ifs::Frame> raw;
  {
    const std::string folder = (data_dir() / "7scenes-seq").string();
    const std::unique_ptr<ifs::FrameSource> source = ifs::open_7scenes(folder);
    while (int(raw.size()) < n_frames) {
      std::optional<ifs::Frame> f = source->next();
      if (!f) break;
      if (f->index % 10 == 0) raw.push_back(std::move(*f));
    }
    if (raw.empty()) {
      std::fprintf(stderr, "no frames in %s\n", folder.c_str());
      return 1;
    }
  }
  struct Variant {
    const char* name;
    ifs::Frame (*make)(const ifs::Frame&);
  };
  const Variant variants[] = {
      {"sharp", [](const ifs::Frame& f) { return f; }},
      {"gait blur 10 px", [](const ifs::Frame& f) { return gait_blurred(f, 10.0); }},
      {"gait blur 40 px (default)", [](const ifs::Frame& f) { return gait_blurred(f, 40.0); }},
      {"contrast / 4", [](const ifs::Frame& f) { return low_contrast(f); }},
  };
  const nlohmann::json machine = ifs::bench::machine_description();
  std::printf("ORB detectors on %zu frames (every 10th of 7scenes-seq), 1000 features; %s, %u threads, load %s\n\n",
              raw.size(), machine["cpu"].get<std::string>().c_str(), std::thread::hardware_concurrency(),
              machine["loadavg_start"].get<std::string>().c_str());
  std::printf("| detector | frames | keypoints / frame | with depth | cells of 48 | repeat vs sharp (3 px, octave +-1) "
              "| matched vs sharp within 3 px | time / frame (median) |\n|---|---|---|---|---|---|---|---|\n");
  for (ifs::OrbDetector d : {ifs::OrbDetector::kGrid, ifs::OrbDetector::kOpenCv}) {
    ifs::FeatureSettings s;
    s.orb_detector = d;
    const ifs::FeatureExtractor ex(s);
    std::vector<std::vector<cv::KeyPoint>> sharp_kps;
    std::vector<ifs::FrameFeatures> sharp_features;
    for (const Variant& v : variants) {
      Row row;
      for (std::size_t f = 0; f < raw.size(); ++f) {
        const ifs::Frame frame = v.make(raw[f]);
        const auto t0 = Clock::now();
        ifs::FrameFeatures features = ex.extract(frame);
        row.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        const std::vector<cv::KeyPoint> kps = detect(d, frame);
        row.detected += double(features.detected);
        row.with_depth += double(features.size());
        row.cells += occupied_cells(kps);
        if (sharp_kps.size() < raw.size()) {
          sharp_kps.push_back(kps);
          sharp_features.push_back(std::move(features));
          row.repeat += 1.0;
          row.matched += double(sharp_features.back().size());
        } else {
          row.repeat += repeatability(sharp_kps[f], kps);
          row.matched += matched_within(sharp_features[f], features, 3.0);
        }
      }
      const double n = double(raw.size());
      std::printf("| %s | %s | %.0f | %.0f | %.1f | %.0f%% | %.0f | %.1f ms |\n", ifs::orb_detector_name(d), v.name,
                  row.detected / n, row.with_depth / n, row.cells / n, 100.0 * row.repeat / n, row.matched / n,
                  ifs::bench::median(row.ms));
      std::fflush(stdout);
    }
  }
  std::printf("\nload average at the end: %s\n", ifs::bench::loadavg().c_str());
  return 0;
}
