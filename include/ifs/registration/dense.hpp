// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Dense registration as pipeline policies: FrameData (a frame's features plus its prepared cloud
// and, for image-based matchers, the frame itself), extractor wrappers that fill it, and
// DenseEstimator: ICP / point-to-plane / GICP alone or as the second paper's hybrid (the visual
// RANSAC estimate refined by ICP, ICP alone when the visual step has too few inliers).
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <string_view>
#include <utility>

#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/registration/icp.hpp>
#include <ifs/registration/ransac.hpp>

namespace ifs {

/// What dense estimators and image-based matchers need of a frame besides its features: a
/// FeatureStore's features type (the store keeps it while the window passes the frame).
struct FrameData : FrameFeatures {
  /// A cloud made on first use (then kept): for estimators that need one for few frames.
  struct LazyCloud {
    std::function<std::shared_ptr<const PreparedCloud>()> make;
    std::once_flag once;
    std::shared_ptr<const PreparedCloud> cloud;
  };
  FrameData() = default;
  explicit FrameData(FrameFeatures f) : FrameFeatures(std::move(f)) {}
  std::shared_ptr<const PreparedCloud> cloud;  ///< for ICP / point-to-plane / GICP; null when unused or no depth
  std::shared_ptr<LazyCloud> lazy_cloud;       ///< when `cloud` is null: made by prepared_cloud() on first use
  std::shared_ptr<const Frame> frame;          ///< the frame itself, for matchers that track in the images (KLT)

  /// `cloud`, else the lazy one (made now on first use; safe to call from several threads);
  /// null when the frame has neither. The maker is dropped once it has run, and with it the
  /// frame's pixels it holds.
  const PreparedCloud* prepared_cloud() const {
    if (cloud) return cloud.get();
    if (!lazy_cloud) return nullptr;
    LazyCloud& l = *lazy_cloud;
    std::call_once(l.once, [&l] {
      if (l.make) l.cloud = l.make();
      l.make = nullptr;
    });
    return l.cloud.get();
  }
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
  /// Features first, dense where it pays (the `auto` estimator): every window registration is
  /// RANSAC alone (the selector's histogram); the chosen keyframe step is refined by ICP
  /// (refine(), once per keyframe); where no frame of a window has feature support, the
  /// pipeline registers densely from its motion prediction (estimate_dense()).
  kFeaturesFirst,
};

/// How DenseEstimator in kFeaturesFirst mode accepts its refinement of a RANSAC step.
struct RefineGate {
  /// Steps RANSAC supports with at least this many inliers are well conditioned and kept as
  /// they are; ICP refines the weaker ones. (On 7-Scenes, where keyframe steps have 80-300
  /// inliers, refining every step lowered the per-step error but added a bias that drift
  /// accumulates; see the generalisation protocol.) 0: never refine.
  int refine_below_inliers = 60;
  /// The refined pose may differ from RANSAC's by at most this much, else RANSAC's is kept
  /// (ICP slid into another minimum: the features disagree with it).
  double max_translation_m = 0.10;
  double max_rotation_deg = 5.0;
  /// Beyond those bounds ICP's pose still replaces RANSAC's (method "icp>ransac") when ICP
  /// leaves at most `override_max_dof` directions unobserved and moves the position by at most
  /// `override_max_translation_m`: the geometry pins the rotation, which a few feature inliers
  /// clustered on dim or repetitive texture can get several degrees wrong, while the features
  /// pin the position, along which ICP slides where walls are all it sees. Chosen on the tune
  /// hallways and the earlier held-out ones (README, "Defaults"): the steps it corrected moved
  /// 0.04-0.24 m, the ones where ICP was wrong (doubled depth noise) 0.57-0.87 m; with three
  /// unobserved directions ICP was wrong on every such step. -1: never.
  int override_max_dof = 2;
  double override_max_translation_m = 0.4;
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
  RefineGate gate;
  /// kHybrid: estimate() leaves a valid RANSAC result unrefined (method "ransac") and
  /// complete() refines it. A Pipeline completes the registrations it keeps (keyframe steps,
  /// the back-end's edges), so the trajectory is the hybrid's while the window's other
  /// registrations, which the selector needs only for their validity and (visual) inlier
  /// counts, cost RANSAC alone. Off: every estimate() is refined (for callers that do not call
  /// complete()).
  bool defer_refinement = false;

  DenseEstimator() = default;
  DenseEstimator(Dense d, RansacSvdEstimator v, DenseMode m) : dense(std::move(d)), visual(std::move(v)), mode(m) {}

  RigidResult estimate(const Correspondences& c, const FrameData& origin, const FrameData& candidate) const {
    if (mode == DenseMode::kFeaturesFirst) return visual.estimate(c);
    const PreparedCloud* o = origin.prepared_cloud();
    const PreparedCloud* k = candidate.prepared_cloud();
    if (mode == DenseMode::kHybrid) {
      RigidResult v = visual.estimate(c);
      if (v.valid && defer_refinement) return v;  // complete() finishes it where it is kept
      if (v.valid && o && k) return refined_visual(v, *o, *k);
      if (v.valid || !o || !k) return v;
    }
    RigidResult d = o && k ? dense.register_prepared(*o, k->cloud(), Pose::Identity()) : RigidResult{};
    if (!o || !k) d.failure = "no point cloud (no depth)";
    d.method = "icp";
    return d;
  }

  /// kHybrid with defer_refinement: estimate()'s valid RANSAC result refined by ICP, what
  /// estimate() gives without deferral; otherwise `r` unchanged.
  RigidResult complete(const RigidResult& r, const FrameData& origin, const FrameData& candidate) const {
    if (mode != DenseMode::kHybrid || !defer_refinement || !r.valid || std::string_view(r.method) != "ransac") return r;
    const PreparedCloud* o = origin.prepared_cloud();
    const PreparedCloud* k = o ? candidate.prepared_cloud() : nullptr;
    return o && k ? refined_visual(r, *o, *k) : r;
  }

  /// kFeaturesFirst: a valid RANSAC step with fewer than gate.refine_below_inliers inliers
  /// refined by ICP from it, kept when ICP is valid and
  /// within `gate` of it (method "ransac+icp"), or beyond it where the gate's override allows
  /// ("icp>ransac"); inliers stay RANSAC's; directions the geometry
  /// does not observe keep RANSAC's motion when the dense settings allow degenerate ones;
  /// otherwise, and in the other modes, `r` unchanged.
  RigidResult refine(const RigidResult& r, const FrameData& origin, const FrameData& candidate) const {
    if (mode != DenseMode::kFeaturesFirst || !r.valid) return r;
    if (r.inliers >= gate.refine_below_inliers) return r;  // well conditioned: the features' own
    if (std::string_view(r.method) != "ransac") return r;  // a dense result already
    const PreparedCloud* o = origin.prepared_cloud();
    const PreparedCloud* k = o ? candidate.prepared_cloud() : nullptr;
    if (!o || !k) return r;
    RigidResult refined = dense.register_prepared(*o, k->cloud(), r.T_origin_candidate);
    if (!refined.valid) return r;
    const PoseDifference d = pose_difference(r.T_origin_candidate, refined.T_origin_candidate);
    const bool agrees = d.translation_m <= gate.max_translation_m && d.rotation_deg <= gate.max_rotation_deg;
    if (!agrees && (refined.degenerate_dof > gate.override_max_dof || d.translation_m > gate.override_max_translation_m))
      return r;
    RigidResult out = r;
    out.T_origin_candidate = refined.T_origin_candidate;
    out.degenerate_dof = refined.degenerate_dof;
    out.method = agrees ? "ransac+icp" : "icp>ransac";
    return out;
  }

  /// Dense registration from `initial` (the pipeline's motion prediction): method "icp", or
  /// "icp+prediction" where degenerate directions kept the prediction.
  RigidResult estimate_dense(const FrameData& origin, const FrameData& candidate, const Pose& initial) const {
    const PreparedCloud* o = origin.prepared_cloud();
    const PreparedCloud* k = o ? candidate.prepared_cloud() : nullptr;
    if (!o || !k) {
      RigidResult r;
      r.failure = "no point cloud (no depth)";
      return r;
    }
    RigidResult d = dense.register_prepared(*o, k->cloud(), initial);
    d.method = d.degenerate_dof > 0 ? "icp+prediction" : "icp";
    return d;
  }

 private:
  // The hybrid's refinement of a valid RANSAC result: ICP from it ("ransac+icp", the inlier
  // count staying the visual one for the selector's histogram), or RANSAC's result ("ransac")
  // when ICP's is invalid.
  RigidResult refined_visual(const RigidResult& v, const PreparedCloud& o, const PreparedCloud& k) const {
    RigidResult refined = dense.register_prepared(o, k.cloud(), v.T_origin_candidate);
    if (refined.valid) {
      refined.method = "ransac+icp";
      refined.inliers = v.inliers;
      refined.correspondences = v.correspondences;
      return refined;
    }
    RigidResult out = v;
    out.method = "ransac";
    return out;
  }
};

}  // namespace ifs
