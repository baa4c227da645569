// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Internal to ifs::opencv (not installed): ORB keypoints detected in the manner of ORB-SLAM2
// (per-level budgets, FAST per grid cell with a low-threshold retry, quadtree distribution,
// intensity-centroid orientation), described by cv::ORB::compute (OpenCV's rBRIEF).
#pragma once

#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

namespace ifs::detail {

struct GridOrbParams {
  int max_features = 1000;     ///< keypoints over all levels at most (> 0)
  float scale_factor = 1.2f;   ///< pyramid scale between levels (> 1)
  int levels = 8;              ///< pyramid levels (>= 1)
  int fast_threshold = 20;     ///< FAST threshold of the first pass per cell
  int fast_min_threshold = 7;  ///< FAST threshold where the first pass finds nothing in a cell
  int cell_px = 32;            ///< nominal cell side on each level's usable area [level px]
};

/// The per-level budgets: proportional to the level's area (a geometric series of ratio
/// 1 / scale_factor^2), rounded, the last level taking what is left; they sum to max_features.
std::vector<int> grid_orb_level_budgets(const GridOrbParams& p);

/// The usable border of `level` [level px]: keypoints lie at least this far from the level
/// image's edges, so that the orientation patch (radius 15) fits and cv::ORB::compute, which
/// drops keypoints within 31 px of the level-0 border, keeps every one.
int grid_orb_border(const GridOrbParams& p, int level);

/// Keypoints of the 8-bit gray image `gray`: coordinates at level-0 scale, `octave` the level,
/// `size` 31 * scale_factor^level, `angle` the intensity-centroid orientation [deg, 0..360),
/// `response` the FAST score. At most max_features; level by level; deterministic.
std::vector<cv::KeyPoint> detect_grid_orb(const cv::Mat& gray, const GridOrbParams& p);

/// detect_grid_orb + cv::ORB::compute as a cv::Feature2D (32-byte binary descriptors, Hamming).
/// With useProvidedKeypoints the given keypoints (octave and angle set) are only described.
/// A mask is not supported (InvalidArgument when one is given). Not safe for concurrent use on
/// one object (cv::ORB is not documented as such).
class GridOrb : public cv::Feature2D {
 public:
  explicit GridOrb(const GridOrbParams& p);
  void detectAndCompute(cv::InputArray image, cv::InputArray mask, std::vector<cv::KeyPoint>& keypoints,
                        cv::OutputArray descriptors, bool useProvidedKeypoints = false) override;
  int descriptorSize() const override { return 32; }
  int descriptorType() const override { return CV_8U; }
  int defaultNorm() const override { return cv::NORM_HAMMING; }
  cv::String getDefaultName() const override { return "ifs.GridOrb"; }

 private:
  GridOrbParams params_;
  cv::Ptr<cv::ORB> describer_;
};

}  // namespace ifs::detail
