// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Real 7-Scenes frames for the feature and matcher tests, read here with cv::imread (not
// through the library's readers, so that these tests depend on the extractor only).
#pragma once

#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <ifs/core/frame.hpp>
#include <ifs/io/redwood_log.hpp>

#include "test_data.hpp"

namespace ifs::test {

/// The 7-Scenes depth camera defaults: fx = fy = 585, cx = 320, cy = 240, 640x480.
inline PinholeIntrinsics seven_scenes_intrinsics() {
  PinholeIntrinsics k;
  k.fx = k.fy = 585.0;
  k.cx = 320.0;
  k.cy = 240.0;
  k.width = 640;
  k.height = 480;
  return k;
}

inline std::string seven_scenes_stem(int i) {
  char name[32];
  std::snprintf(name, sizeof name, "frame-%06d", i);
  return (data("7scenes-seq") / name).string();
}

/// An owning frame made of a color image (8-bit, 1 or 3 channels) and a 16-bit depth in mm.
inline Frame frame_from_mats(const cv::Mat& color, const cv::Mat& depth_mm, ColorOrder order,
                             const PinholeIntrinsics& k, std::size_t index) {
  if (color.depth() != CV_8U || (color.channels() != 1 && color.channels() != 3))
    throw std::runtime_error("frame_from_mats: 8-bit color with 1 or 3 channels expected");
  FramePixels px;
  px.color = Image<std::uint8_t>(color.cols, color.rows, color.channels());
  for (int y = 0; y < color.rows; ++y)
    std::memcpy(px.color.data() + std::size_t(y) * color.cols * color.channels(), color.ptr(y),
                std::size_t(color.cols) * color.channels());
  if (!depth_mm.empty()) {
    if (depth_mm.type() != CV_16UC1) throw std::runtime_error("frame_from_mats: 16-bit depth expected");
    px.depth_raw = Image<std::uint16_t>(depth_mm.cols, depth_mm.rows, 1);
    for (int y = 0; y < depth_mm.rows; ++y)
      std::memcpy(px.depth_raw.data() + std::size_t(y) * depth_mm.cols, depth_mm.ptr(y),
                  std::size_t(depth_mm.cols) * sizeof(std::uint16_t));
  }
  return make_owning_frame(std::move(px), order, 0.001, k, index, double(index) / 30.0);
}

struct SevenScenesImages {
  cv::Mat color_bgr;  ///< as cv::imread gives it
  cv::Mat depth_mm;   ///< CV_16UC1
};

inline SevenScenesImages read_seven_scenes_images(int i) {
  const std::string stem = seven_scenes_stem(i);
  SevenScenesImages im;
  im.color_bgr = cv::imread(stem + ".color.jpg", cv::IMREAD_COLOR);
  im.depth_mm = cv::imread(stem + ".depth.png", cv::IMREAD_ANYDEPTH);
  if (im.color_bgr.empty() || im.depth_mm.empty() || im.depth_mm.type() != CV_16UC1)
    throw std::runtime_error("cannot read 7-Scenes frame " + stem);
  return im;
}

/// Frame `i` of 7scenes-seq as a BGR owning frame.
inline Frame seven_scenes_frame(int i) {
  const SevenScenesImages im = read_seven_scenes_images(i);
  return frame_from_mats(im.color_bgr, im.depth_mm, ColorOrder::kBGR, seven_scenes_intrinsics(),
                         std::size_t(i));
}

/// The 4x4 camera-to-world pose of frame `i` (frame-NNNNNN.pose.txt, row-major), as the library
/// reads it: the rotation re-orthonormalised. (The files' rotation columns have norms of
/// 0.99989-0.99996, which alone puts two equal rotations about 1 deg apart.)
inline Eigen::Matrix4d seven_scenes_pose(int i) {
  return read_pose_matrix(seven_scenes_stem(i) + ".pose.txt").matrix();
}

}  // namespace ifs::test
