// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <ifs/opencv/feature_extractor.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <mutex>
#include <numeric>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#ifdef IFS_HAVE_XFEATURES2D
#include <opencv2/xfeatures2d/nonfree.hpp>
#endif

#include <ifs/core/error.hpp>

#include "depth_lookup.hpp"
#include "grid_orb.hpp"
#ifdef IFS_HAVE_OWN_SURF
#include "surf.hpp"
#endif

namespace ifs {
namespace {

constexpr const char* kSurfUnavailable =
    "SURF needs OpenCV built with xfeatures2d (nonfree); this OpenCV has none: use --features "
    "sift|orb|akaze|brisk, or build ifs with -DIFS_ENABLE_NONFREE=ON for ifs's own SURF";

/// The frame's color as a gray cv::Mat: a header on the frame's pixels when they are already
/// one channel, else converted into `storage`.
cv::Mat gray_of(const Frame& frame, cv::Mat& storage) {
  const ImageView<const std::uint8_t>& c = frame.color;
  if (c.empty()) throw InvalidArgument("feature extraction: the frame has no color image");
  if (c.channels != 1 && c.channels != 3)
    throw InvalidArgument("feature extraction: the color image has " + std::to_string(c.channels) +
                          " channels; 1 or 3 expected");
  const int type = c.channels == 3 ? CV_8UC3 : CV_8UC1;
  // The view is read-only; OpenCV only reads through this header.
  const cv::Mat wrapped(c.height, c.width, type, const_cast<std::uint8_t*>(c.data),
                        std::size_t(c.row_stride) * sizeof(std::uint8_t));
  if (c.channels == 1) return wrapped;
  cv::cvtColor(wrapped, storage,
               frame.color_order == ColorOrder::kBGR ? cv::COLOR_BGR2GRAY : cv::COLOR_RGB2GRAY);
  return storage;
}

/// Variance of the 3x3 Laplacian of `gray` downsampled 2x (INTER_AREA).
double sharpness_of(const cv::Mat& gray) {
  cv::Mat small, lap;
  if (gray.cols >= 2 && gray.rows >= 2)
    cv::resize(gray, small, cv::Size(gray.cols / 2, gray.rows / 2), 0, 0, cv::INTER_AREA);
  else
    small = gray;
  cv::Laplacian(small, lap, CV_16S, 1);
  cv::Scalar mean, stddev;
  cv::meanStdDev(lap, mean, stddev);
  return stddev[0] * stddev[0];
}

void check_settings(const FeatureSettings& s) {
  auto fail = [](const std::string& what) {
    throw InvalidArgument("FeatureSettings: " + what);
  };
  if (s.max_features <= 0) fail("max_features must be > 0, got " + std::to_string(s.max_features));
  if (!(s.min_depth_m > 0.0f) || !(s.max_depth_m >= s.min_depth_m))
    fail("need 0 < min_depth_m <= max_depth_m, got " + std::to_string(s.min_depth_m) + " and " +
         std::to_string(s.max_depth_m));
  switch (s.type) {
    case FeatureType::kOrb:
      if (!(s.orb_scale_factor > 1.0f)) fail("orb_scale_factor must be > 1");
      if (s.orb_levels < 1) fail("orb_levels must be >= 1");
      if (s.orb_fast_threshold < 0) fail("orb_fast_threshold must be >= 0");
      if (s.orb_detector != OrbDetector::kGrid && s.orb_detector != OrbDetector::kOpenCv)
        fail("orb_detector must be kGrid or kOpenCv");
      if (s.orb_fast_min_threshold < 0) fail("orb_fast_min_threshold must be >= 0");
      if (s.orb_detector == OrbDetector::kGrid && s.orb_fast_min_threshold > s.orb_fast_threshold)
        fail("orb_fast_min_threshold (" + std::to_string(s.orb_fast_min_threshold) +
             ") must be <= orb_fast_threshold (" + std::to_string(s.orb_fast_threshold) + ")");
      break;
    case FeatureType::kSift:
      if (!(s.sift_contrast_threshold > 0.0)) fail("sift_contrast_threshold must be > 0");
      if (!(s.sift_edge_threshold > 0.0)) fail("sift_edge_threshold must be > 0");
      break;
    case FeatureType::kAkaze:
      if (!(s.akaze_threshold > 0.0f)) fail("akaze_threshold must be > 0");
      break;
    case FeatureType::kBrisk:
      if (s.brisk_threshold < 0) fail("brisk_threshold must be >= 0");
      if (s.brisk_octaves < 0) fail("brisk_octaves must be >= 0");
      break;
    case FeatureType::kSurf:
      if (!feature_type_available(FeatureType::kSurf)) throw InvalidArgument(kSurfUnavailable);
      if (!(s.surf_hessian_threshold >= 0.0)) fail("surf_hessian_threshold must be >= 0");
      break;
  }
}

cv::Ptr<cv::Feature2D> make_detector(const FeatureSettings& s) {
  switch (s.type) {
    case FeatureType::kOrb:
      if (s.orb_detector == OrbDetector::kGrid) {
        detail::GridOrbParams p;
        p.max_features = s.max_features;
        p.scale_factor = s.orb_scale_factor;
        p.levels = s.orb_levels;
        p.fast_threshold = s.orb_fast_threshold;
        p.fast_min_threshold = s.orb_fast_min_threshold;
        return cv::makePtr<detail::GridOrb>(p);
      }
      return cv::ORB::create(s.max_features, s.orb_scale_factor, s.orb_levels, 31, 0, 2,
                             cv::ORB::HARRIS_SCORE, 31, s.orb_fast_threshold);
    case FeatureType::kSift:
      return cv::SIFT::create(s.max_features, 3, s.sift_contrast_threshold, s.sift_edge_threshold);
    case FeatureType::kAkaze:
      return cv::AKAZE::create(cv::AKAZE::DESCRIPTOR_MLDB, 0, 3, s.akaze_threshold);
    case FeatureType::kBrisk:
      return cv::BRISK::create(s.brisk_threshold, s.brisk_octaves);
    case FeatureType::kSurf:
#if defined(IFS_HAVE_OWN_SURF)
    {
      // ifs's own, preferred to xfeatures2d's where both exist: the same features whatever
      // OpenCV was built with.
      detail::SurfParams p;
      p.hessian_threshold = s.surf_hessian_threshold / detail::kOpenCvHessianRatio;
      p.upright = s.surf_upright;
      // Only the strongest max_features are kept (below): describing the others is wasted.
      p.max_features = s.max_features;
      return cv::makePtr<detail::Surf>(p);
    }
#elif defined(IFS_HAVE_XFEATURES2D)
      return cv::xfeatures2d::SURF::create(s.surf_hessian_threshold, 4, 3, false, s.surf_upright);
#else
      break;
#endif
  }
  throw InvalidArgument(kSurfUnavailable);
}

/// Indices of the `n` strongest keypoints (by response; ties by index), in index order.
std::vector<int> strongest(const std::vector<cv::KeyPoint>& kps, int n) {
  std::vector<int> idx(kps.size());
  std::iota(idx.begin(), idx.end(), 0);
  if (int(idx.size()) <= n) return idx;
  std::stable_sort(idx.begin(), idx.end(),
                   [&](int a, int b) { return kps[std::size_t(a)].response > kps[std::size_t(b)].response; });
  idx.resize(std::size_t(n));
  std::sort(idx.begin(), idx.end());
  return idx;
}

}  // namespace

const char* feature_type_name(FeatureType type) noexcept {
  switch (type) {
    case FeatureType::kOrb: return "orb";
    case FeatureType::kSift: return "sift";
    case FeatureType::kAkaze: return "akaze";
    case FeatureType::kBrisk: return "brisk";
    case FeatureType::kSurf: return "surf";
  }
  return "?";
}

FeatureType parse_feature_type(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char ch) { return char(std::tolower(ch)); });
  for (FeatureType t : {FeatureType::kOrb, FeatureType::kSift, FeatureType::kAkaze,
                        FeatureType::kBrisk, FeatureType::kSurf})
    if (lower == feature_type_name(t)) return t;
  throw InvalidArgument("unknown feature type '" + std::string(name) +
                        "': use orb, sift, akaze, brisk or surf");
}

bool feature_type_available(FeatureType type) noexcept {
  if (type != FeatureType::kSurf) return true;
#if defined(IFS_HAVE_OWN_SURF)
  return true;
#elif defined(IFS_HAVE_XFEATURES2D)
  // xfeatures2d may be built without the non-free algorithms: SURF::create throws then.
  static const bool available = [] {
    try {
      return !cv::xfeatures2d::SURF::create().empty();
    } catch (...) {
      return false;
    }
  }();
  return available;
#else
  return false;
#endif
}

// OpenCV's detectors are not documented as safe for concurrent use: each extraction borrows one
// of its own, made alike from the settings (a detector keeps nothing from one image to the
// next, so which one a frame gets does not change its features).
struct FeatureExtractor::Impl {
  FeatureSettings settings;
  std::mutex mutex;
  std::vector<cv::Ptr<cv::Feature2D>> idle;  // guarded by mutex

  cv::Ptr<cv::Feature2D> borrow() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!idle.empty()) {
        cv::Ptr<cv::Feature2D> d = std::move(idle.back());
        idle.pop_back();
        return d;
      }
    }
    return make_detector(settings);
  }
  void give_back(cv::Ptr<cv::Feature2D> d) {
    std::lock_guard<std::mutex> lock(mutex);
    idle.push_back(std::move(d));
  }
};

FeatureExtractor::FeatureExtractor(FeatureSettings settings) : impl_(std::make_unique<Impl>()) {
  check_settings(settings);
  impl_->settings = settings;
  impl_->idle.push_back(make_detector(settings));  // settings the detector rejects throw here
}

FeatureExtractor::~FeatureExtractor() = default;
FeatureExtractor::FeatureExtractor(FeatureExtractor&&) noexcept = default;
FeatureExtractor& FeatureExtractor::operator=(FeatureExtractor&&) noexcept = default;

const FeatureSettings& FeatureExtractor::settings() const noexcept { return impl_->settings; }

FrameFeatures FeatureExtractor::extract(const Frame& frame) const {
  const FeatureSettings& s = impl_->settings;
  const PinholeIntrinsics& k = frame.intrinsics;
  if (k.fx == 0.0 || k.fy == 0.0)
    throw InvalidArgument("feature extraction: the frame's intrinsics have a zero focal length");

  FrameFeatures out;
  out.frame_index = frame.index;
  out.timestamp_s = frame.timestamp_s;
  out.descriptors.kind = s.type == FeatureType::kSift || s.type == FeatureType::kSurf
                             ? Descriptors::Kind::kFloat
                             : Descriptors::Kind::kBinary;

  cv::Mat gray_storage;
  const cv::Mat gray = gray_of(frame, gray_storage);
  if (s.compute_sharpness) out.sharpness = sharpness_of(gray);

  // Below this size no detector finds a describable keypoint (ORB's patch is 31 px), and some
  // (BRISK's pyramid) fail outright.
  constexpr int kMinSide = 32;
  if (gray.cols < kMinSide || gray.rows < kMinSide) return out;

  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  {
    cv::Ptr<cv::Feature2D> detector = impl_->borrow();
    detector->detectAndCompute(gray, cv::noArray(), kps, desc);  // (an exception drops the detector)
    impl_->give_back(std::move(detector));
  }
  if (kps.empty() || desc.empty()) return out;

  const std::vector<int> keep = strongest(kps, s.max_features);
  out.detected = keep.size();

  if (frame.depth.empty()) return out;
  const detail::DepthRules rules{s.min_depth_m, s.max_depth_m, s.max_depth_step};

  const bool binary = out.descriptors.kind == Descriptors::Kind::kBinary;
  const int cols = desc.cols;
  const std::size_t row_bytes = std::size_t(cols) * desc.elemSize();
  if (binary ? desc.type() != CV_8U : desc.type() != CV_32F)
    throw InvalidArgument("feature extraction: unexpected descriptor type from OpenCV");
  out.keypoints.reserve(keep.size());
  out.points.reserve(keep.size());
  std::vector<int> rows;
  rows.reserve(keep.size());
  for (int i : keep) {
    const cv::Point2f& p = kps[std::size_t(i)].pt;
    const std::optional<Eigen::Vector3d> x = detail::lift_color_pixel(frame, p.x, p.y, gray.cols, gray.rows, rules);
    if (!x) continue;
    out.keypoints.emplace_back(p.x, p.y);
    out.points.push_back(*x);
    rows.push_back(i);
  }

  Descriptors& d = out.descriptors;
  d.rows = int(rows.size());
  d.cols = cols;
  if (binary)
    d.bytes.resize(rows.size() * std::size_t(cols));
  else
    d.floats.resize(rows.size() * std::size_t(cols));
  auto* dst = binary ? static_cast<void*>(d.bytes.data()) : static_cast<void*>(d.floats.data());
  for (std::size_t r = 0; r < rows.size(); ++r)
    std::memcpy(static_cast<unsigned char*>(dst) + r * row_bytes, desc.ptr(rows[r]), row_bytes);
  return out;
}

double image_sharpness(const Frame& frame) {
  cv::Mat storage;
  return sharpness_of(gray_of(frame, storage));
}

}  // namespace ifs
