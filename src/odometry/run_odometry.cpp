// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// run_odometry: every frame of a source through make_pipeline(config), with the map and the full matrix.
#include <chrono>
#include <deque>
#include <memory>
#include <optional>
#include <utility>

#include <ifs/odometry/odometry.hpp>

namespace ifs {

OdometryRun run_odometry(FrameSource& src, const PipelineConfig& config, const OdometryCallbacks& callbacks) {
  RuntimePipeline p = make_pipeline(config);
  OdometryRun rec;
  if (config.map) rec.map.emplace(config.voxel_m);

  auto take = [&](StepOutput&& o) {
    if (callbacks.step) callbacks.step(o);
    for (auto& k : o.keyframes) {
      if (rec.map) rec.map->add(k.frame, k.T_world_camera);
      rec.trajectory.push_back(k.frame.timestamp_s, k.T_world_camera);
      k.frame.color = {};  // the pixels are fused: keep the record small
      k.frame.depth = {};
      k.frame.storage.reset();
      rec.keyframes.push_back(std::move(k));
    }
    rec.frames.insert(rec.frames.end(), o.frames.begin(), o.frames.end());
    rec.windows.insert(rec.windows.end(), o.windows.begin(), o.windows.end());
    rec.breaks.insert(rec.breaks.end(), o.breaks.begin(), o.breaks.end());
  };

  // full_matrix: every frame registered to each of the N before it (for the histogram
  // pictures), outside the pipeline's own bookkeeping. The store extracts each frame once; the
  // pipeline's push() below finds the features already there.
  std::deque<std::shared_ptr<const FrameData>> recent;
  auto full_matrix_row = [&](const Frame& f) {
    const auto feats = p.store.add(f);
    for (const auto& prev : recent)
      rec.matrix.push_back({int(prev->frame_index), int(feats->frame_index), p.register_features(*prev, *feats).inliers});
    recent.push_back(feats);
    if (recent.size() > config.window) recent.pop_front();
  };

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const std::optional<std::size_t> total = src.size();
  while (true) {
    const auto t0 = Clock::now();
    std::optional<Frame> f = src.next();
    rec.decode_s += std::chrono::duration<double>(Clock::now() - t0).count();
    if (!f) break;
    if (config.full_matrix) full_matrix_row(*f);
    take(p.push(std::move(*f)));
    ++rec.frames_read;
    if (callbacks.progress) callbacks.progress(rec.frames_read, total);
  }
  take(p.finish());
  rec.total_s = std::chrono::duration<double>(Clock::now() - start).count();
  rec.stages = p.times();
  return rec;
}

}  // namespace ifs
