// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Dense registration as pipeline policies: an extractor wrapper that keeps each frame's point
// cloud next to its features, and estimators that register with ICP / point-to-plane / GICP
// alone or as the second paper's hybrid (the visual RANSAC estimate refined by ICP, ICP alone
// when the visual step has too few inliers, so no gap opens in the trajectory).
#pragma once

#include <memory>
#include <utility>

#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/core/icp.hpp>
#include <ifs/core/ransac.hpp>

namespace ifs {

/// What dense and image-based policies keep of a frame in FrameFeatures::dense.
struct DenseData {
  std::shared_ptr<const PreparedCloud> cloud;  ///< for ICP / point-to-plane / GICP; null when unused
  Frame frame;  ///< the frame itself, for correspondence policies that track in the images (KLT)
};

/// The DenseData a FrameFeatures carries, or null.
inline const DenseData* dense_data(const FrameFeatures& f) noexcept {
  return static_cast<const DenseData*>(f.dense.get());
}

/// Extractor wrapper: `inner`'s features plus the frame's cloud for `Dense` (IcpPointToPoint,
/// IcpPointToPlane, GeneralizedIcp), kept in FrameFeatures::dense as DenseData.
template <class Inner, class Dense>
struct WithDenseCloud {
  Inner inner;
  Dense dense;
  FrameFeatures extract(const Frame& f) const {
    FrameFeatures out = inner.extract(f);
    auto d = std::make_shared<DenseData>();
    if (!f.depth.empty()) d->cloud = std::make_shared<const PreparedCloud>(dense.make_cloud(f));
    out.dense = std::move(d);
    return out;
  }
};

/// How DenseEstimator registers a candidate.
enum class DenseMode {
  kDenseOnly,  ///< ICP from identity (the frames' visual matches are ignored)
  kHybrid,     ///< RANSAC, refined by ICP; ICP from identity when RANSAC is invalid
};

/// A RigidEstimator over the clouds that WithDenseCloud keeps. The result's `method` says which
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

  /// Without the frames only the visual estimate is possible.
  RigidResult estimate(const Correspondences& c) const { return visual.estimate(c); }

  RigidResult estimate(const Correspondences& c, const FrameFeatures& origin, const FrameFeatures& candidate) const {
    const DenseData* od = dense_data(origin);
    const DenseData* kd = dense_data(candidate);
    const PreparedCloud* o = od ? od->cloud.get() : nullptr;
    const PreparedCloud* k = kd ? kd->cloud.get() : nullptr;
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
