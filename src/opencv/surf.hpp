// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Internal to ifs::opencv (not installed), built only with IFS_ENABLE_NONFREE: ifs's own SURF
// (Bay, Tuytelaars and Van Gool, "SURF: Speeded Up Robust Features", ECCV 2006, and CVIU 110(3),
// 2008), for OpenCV builds without xfeatures2d. SURF is patent-encumbered in some jurisdictions:
// that is why it is behind the non-free option.
//
// Conventions (they follow OpenCV's keypoints, not OpenCV's SURF in every field):
//  * pt: pixel centres at integer coordinates, as OpenCV's.
//  * size = 2 * s, where s = 1.2 * L / 9 is the paper's scale (the sigma of the Gaussian the
//    box filters of size L stand for; the interpolated L) and sets the orientation and descriptor
//    windows: the diameter convention of OpenCV's SIFT (2 sigma). (OpenCV's SURF stores L itself.)
//    The box filters respond like somewhat wider Gaussians than 1.2 L / 9: a Gaussian blob of
//    standard deviation sigma is detected at s ~= 0.75 sigma, size ~= 1.5 sigma (surf_test.cpp).
//  * angle: the dominant orientation [deg, 0..360), measured in image coordinates (x right, y
//    down: clockwise on screen), as atan2 of the summed Haar responses; 0 for the upright variant.
//  * response: det(H) of the approximated Hessian at the detected sample (image in gray levels
//    0..255, box responses divided by the filter area L^2); the Hessian threshold compares to it.
//  * octave: the octave (0-based); class_id: the sign of the Laplacian (trace of H), +1 for a
//    dark blob on a bright background, -1 for a bright one (a cheap pre-test for matching).
#pragma once

#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

namespace ifs::detail {

/// OpenCV's SURF normalises each box of its filters by the box's own area, ifs's (as the paper)
/// all of them by the filter's area L^2: at a blob's centre OpenCV's det(H) is (9l / (2l - 1))^2
/// times ifs's (l = L / 3): 29 at L = 9, 25 at 15, 22 at 21, tending to 20. A threshold in
/// OpenCV's units (FeatureSettings::surf_hessian_threshold, shared with xfeatures2d's SURF)
/// divided by this is about the same threshold for ifs's SURF. (Worked out from the two
/// normalisations, not measured against xfeatures2d, which Debian's OpenCV lacks.)
constexpr double kOpenCvHessianRatio = 25.0;

struct SurfParams {
  /// det(H) a maximum must exceed (>= 0), in ifs's units (see response above; 4 is about
  /// OpenCV's default of 100, see kOpenCvHessianRatio).
  double hessian_threshold = 4.0;
  int octaves = 4;       ///< octaves of filter sizes 9,15,21,27 / 15,27,39,51 / ... (>= 1)
  bool upright = false;  ///< U-SURF: no orientation, descriptors in image axes
  /// Keep at most this many detected keypoints, the strongest (by response; ties by detection
  /// order), before orientation and description, which cost most; 0 keeps all.
  int max_features = 0;
};

/// A SURF keypoint before orientation: sub-pixel position, scale s (sigma), det(H), octave and
/// the Laplacian's sign.
struct SurfPoint {
  float x, y, scale, response;
  int octave, laplacian;
};

/// Fast-Hessian keypoints of the 8-bit gray image `gray`: maxima of det(H) over 3x3x3
/// neighbourhoods (space and scale) above the threshold, interpolated by a quadratic fit.
/// In octave, layer, row, column order; deterministic.
std::vector<SurfPoint> surf_detect(const cv::Mat& gray, const SurfParams& p);

/// SURF (detector, orientation, 64-float descriptor of unit length) as a cv::Feature2D
/// (descriptorType CV_32F, NORM_L2). Detected keypoints are in detection order (the strongest
/// max_features of them, when set). With useProvidedKeypoints the given keypoints are described:
/// their scale from size / 2, their orientation computed afresh (upright: none). A mask keeps the
/// keypoints whose pixel is non-zero in it. Holds only its parameters: detectAndCompute keeps
/// nothing between calls, so concurrent calls on one object are safe.
class Surf : public cv::Feature2D {
 public:
  explicit Surf(const SurfParams& p);
  void detectAndCompute(cv::InputArray image, cv::InputArray mask, std::vector<cv::KeyPoint>& keypoints,
                        cv::OutputArray descriptors, bool useProvidedKeypoints = false) override;
  int descriptorSize() const override { return 64; }
  int descriptorType() const override { return CV_32F; }
  int defaultNorm() const override { return cv::NORM_L2; }
  cv::String getDefaultName() const override { return "ifs.Surf"; }

 private:
  SurfParams params_;
};

}  // namespace ifs::detail
