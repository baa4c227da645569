// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Dense registration as pipeline policies: FrameData (a frame's features plus its prepared cloud
// and, for image-based matchers, the frame itself), extractor wrappers that fill it, and
// DenseEstimator: ICP / point-to-plane / GICP alone or as the second paper's hybrid (the visual
// RANSAC estimate refined by ICP, ICP alone when the visual step has too few inliers).
#pragma once

#include <memory>
#include <utility>

#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/registration/icp.hpp>
#include <ifs/registration/ransac.hpp>

namespace ifs {

/// What dense estimators and image-based matchers need of a frame besides its features: a
/// FeatureStore's features type (the store keeps it while the window passes the frame).
struct FrameData : FrameFeatures {
  FrameData() = default;
  explicit FrameData(FrameFeatures f) : FrameFeatures(std::move(f)) {}
  std::shared_ptr<const PreparedCloud> cloud;  ///< for ICP / point-to-plane / GICP; null when unused or no depth
  std::shared_ptr<const Frame> frame;          ///< the frame itself, for matchers that track in the images (KLT)
};

/// Extractor wrapper: `inner`'s features plus the frame's cloud for `Dense` (IcpPointToPoint,
/// IcpPointToPlane, GeneralizedIcp) and, when `keep_frame`, the frame.
template <class Inner, class Dense>
struct WithDenseCloud {
  Inner inner;
  Dense dense;
  bool keep_frame = false;
  FrameData extract(const Frame& f) const {
    FrameData out(inner.extract(f));
    if (!f.depth.empty()) out.cloud = std::make_shared<const PreparedCloud>(dense.make_cloud(f));
    if (keep_frame) out.frame = std::make_shared<const Frame>(f);
    return out;
  }
};

/// Extractor wrapper: `inner`'s features plus the frame (image-based matchers: KLT).
template <class Inner>
struct WithFrame {
  Inner inner;
  FrameData extract(const Frame& f) const {
    FrameData out(inner.extract(f));
    out.frame = std::make_shared<const Frame>(f);
    return out;
  }
};

/// How DenseEstimator registers a candidate.
enum class DenseMode {
  kDenseOnly,  ///< ICP from identity (the frames' visual matches are ignored)
  kHybrid,     ///< RANSAC, refined by ICP; ICP from identity when RANSAC is invalid
};

/// A RigidEstimator over the clouds that WithDenseCloud keeps in FrameData. The result's `method` says which
/// path produced it: "icp" (dense only, or the hybrid's fallback), "ransac+icp" (refined),
/// "ransac" (the hybrid kept RANSAC's result because the refinement was invalid).
template <class Dense>
class DenseEstimator {
 public:
  Dense dense;
  RansacSvdEstimator visual;
  DenseMode mode = DenseMode::kHybrid;

  DenseEstimator() = default;
  DenseEstimator(Dense d, RansacSvdEstimator v, DenseMode m) : dense(std::move(d)), visual(std::move(v)), mode(m) {}

  RigidResult estimate(const Correspondences& c, const FrameData& origin, const FrameData& candidate) const {
    const PreparedCloud* o = origin.cloud.get();
    const PreparedCloud* k = candidate.cloud.get();
    if (mode == DenseMode::kHybrid) {
      RigidResult v = visual.estimate(c);
      if (v.valid && o && k) {
        RigidResult refined = dense.register_prepared(*o, k->cloud(), v.T_origin_candidate);
        if (refined.valid) {
          refined.method = "ransac+icp";
          refined.inliers = v.inliers;  // the selector's histogram stays the visual inlier count
          refined.correspondences = v.correspondences;
          return refined;
        }
        v.method = "ransac";
        return v;
      }
      if (v.valid || !o || !k) return v;
    }
    RigidResult d = o && k ? dense.register_prepared(*o, k->cloud(), Pose::Identity()) : RigidResult{};
    if (!o || !k) d.failure = "no point cloud (no depth)";
    d.method = "icp";
    return d;
  }
};

}  // namespace ifs
