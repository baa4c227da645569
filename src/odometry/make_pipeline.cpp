// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// make_pipeline: the RuntimePipeline a PipelineConfig describes, composed at the four type-erased seams.
#include <memory>
#include <string>
#include <utility>

#include <ifs/core/error.hpp>
#include <ifs/flann/flann_matcher.hpp>
#include <ifs/odometry/odometry.hpp>
#include <ifs/odometry/registry.hpp>
#include <ifs/opencv/feature_extractor.hpp>
#include <ifs/opencv/klt.hpp>
#include <ifs/pipeline/feature_store.hpp>
#include <ifs/registration/brute_force_matcher.hpp>

namespace ifs {

namespace {

// The store's extractor: the frame's features, plus its cloud when the estimator needs one and
// the frame itself when the matcher tracks in the images.
struct RuntimeExtractor {
  std::shared_ptr<const FeatureExtractor> features;
  std::function<std::shared_ptr<const PreparedCloud>(const Frame&)> make_cloud;
  bool keep_frame = false;
  bool lazy_cloud = false;  // made on first use: the frame's pixels stay with it until then
  FrameData extract(const Frame& f) const {
    FrameData out(features->extract(f));
    if (make_cloud && !f.depth.empty()) {
      if (lazy_cloud && f.owning()) {  // (a non-owning frame's pixels may be gone later)
        out.lazy_cloud = std::make_shared<FrameData::LazyCloud>();
        out.lazy_cloud->make = [make = make_cloud, frame = f] { return make(frame); };
      } else {
        out.cloud = make_cloud(f);
      }
    }
    if (keep_frame) out.frame = std::make_shared<const Frame>(f);
    return out;
  }
};

template <class Entry>
const Entry& find_entry(const std::vector<Entry>& entries, const std::string& name, const char* option) {
  for (const auto& e : entries)
    if (e.name == name) return e;
  throw InvalidArgument(std::string(option) + " '" + name + "': expected " + registry_names(entries));
}

AnyWindowMatcher make_matcher(const PipelineConfig& c) {
  if (c.correspondence == "klt") {
    // Shi-Tomasi corners of the origin tracked into the candidate replace the descriptor matches.
    if (c.klt_mode == "chain") return AnyWindowMatcher(KltChainMatcher{});
    return AnyWindowMatcher(KltMatcher{});
  }
  if (c.matcher == "flann") {
    FlannSettings f;
    f.matching = c.matcher_settings();
    return AnyWindowMatcher(FlannMatcher(f));
  }
  if (c.matcher == "bf") {
    BruteForceMatcher bf;
    bf.settings = c.matcher_settings();
    return AnyWindowMatcher(bf);
  }
  throw InvalidArgument("--matcher '" + c.matcher + "': expected bf or flann");
}

}  // namespace

RuntimePipeline make_pipeline(const PipelineConfig& c) {
  if (c.window == 0) throw InvalidArgument("--window must be at least 1");
  const SelectorEntry& selector = find_entry(selector_registry(), c.selector, "--selector");
  if (c.correspondence != "descriptors" && c.correspondence != "klt")
    throw InvalidArgument("--correspondence '" + c.correspondence + "': expected descriptors or klt");
  const EstimatorEntry& estimator = find_entry(estimator_registry(), c.estimator, "--estimator");
  if (c.klt_mode != "chain" && c.klt_mode != "direct")
    throw InvalidArgument("--klt-mode '" + c.klt_mode + "': expected chain or direct");

  FeatureSettings fs = c.feature_settings();
  fs.type = parse_feature_type(c.features);
  EstimatorParts parts = estimator.make(c);
  RuntimeExtractor ex{std::make_shared<const FeatureExtractor>(fs), parts.make_cloud, c.correspondence == "klt",
                      parts.lazy_cloud};
  AnyWindowMatcher matcher = make_matcher(c);
  return RuntimePipeline(PushOnly{}, AnyFeatureStore(WindowFeatureStore<RuntimeExtractor>(std::move(ex))),
                         std::move(matcher), selector.make(c), std::move(parts.estimator), c.pipeline_settings());
}

}  // namespace ifs
