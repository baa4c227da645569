// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// run_odometry: every frame of a source through make_pipeline(config), then the mapping
// back-end (config.backend), the map and the full matrix.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include <ifs/core/ordered_pool.hpp>
#include <ifs/core/threads.hpp>
#include <ifs/mapping/mesh_settings.hpp>
#include <ifs/odometry/odometry.hpp>
#include <ifs/opencv/klt.hpp>
#ifdef IFS_HAVE_CERES
#include <ifs/ceres/pose_graph_optimizer.hpp>
#endif

namespace ifs {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

KeyframeGraph<FrameData>::Optimize make_optimizer() {
#ifdef IFS_HAVE_CERES
  return [](PoseGraph& g) { return optimize_pose_graph_calibrated(g).removed_edges; };
#else
  return {};
#endif
}

// A kept keyframe's bytes: its features, its prepared cloud and, for image-based matchers (KLT
// tracks in the keyframe's image), its frame's pixels.
std::size_t keyframe_bytes(const FrameData& f) {
  std::size_t b = feature_bytes(f);
  if (f.frame) b += f.frame->pixel_bytes();
  // The prepared cloud (made on first use by dense estimators): points, normals or
  // covariances, and its KD-tree (an index per point, about 16 bytes).
  if (const PreparedCloud* c = f.cloud ? f.cloud.get() : (f.lazy_cloud ? f.lazy_cloud->cloud.get() : nullptr)) {
    const PointCloud& pc = c->cloud();
    b += pc.points.capacity() * sizeof(Eigen::Vector3d) + pc.normals.capacity() * sizeof(Eigen::Vector3d) +
         pc.covariances.capacity() * sizeof(Eigen::Matrix3d) + pc.size() * 16;
  }
  return b;
}

// Runs jobs in the order they are given: on a thread of its own when `threaded`, else at once
// on the caller's. At most `capacity` jobs wait (push() blocks beyond that: memory stays
// bounded when the jobs are slower than the frames). An exception thrown by a job is rethrown
// by the next push() or by finish().
template <class Job>
class OrderedWorker {
 public:
  OrderedWorker(std::function<void(Job&)> run, bool threaded, std::size_t capacity)
      : run_(std::move(run)), capacity_(std::max<std::size_t>(1, capacity)) {
    if (threaded) thread_ = std::thread([this] { loop(); });
  }
  OrderedWorker(const OrderedWorker&) = delete;
  OrderedWorker& operator=(const OrderedWorker&) = delete;
  ~OrderedWorker() { stop(); }

  void push(Job job) {
    if (!thread_.joinable()) return run_(job);
    std::unique_lock<std::mutex> lock(m_);
    room_.wait(lock, [this] { return jobs_.size() < capacity_ || error_; });
    if (error_) std::rethrow_exception(error_);
    jobs_.push_back(std::move(job));
    ready_.notify_one();
  }
  /// Jobs pushed and not yet finished (0 when not threaded).
  std::size_t pending() {
    if (!thread_.joinable()) return 0;
    std::lock_guard<std::mutex> lock(m_);
    return jobs_.size();
  }
  /// Waits for every job; rethrows the first exception a job threw.
  void finish() {
    stop();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void loop() {
    while (true) {
      std::unique_lock<std::mutex> lock(m_);
      ready_.wait(lock, [this] { return !jobs_.empty() || closed_; });
      if (jobs_.empty()) return;
      Job job = std::move(jobs_.front());
      lock.unlock();
      try {
        run_(job);
      } catch (...) {
        lock.lock();
        error_ = std::current_exception();
        jobs_.clear();
        room_.notify_all();
        return;
      }
      lock.lock();
      jobs_.pop_front();
      room_.notify_all();
    }
  }
  void stop() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(m_);
      closed_ = true;
    }
    ready_.notify_all();
    thread_.join();
  }

  std::function<void(Job&)> run_;
  std::size_t capacity_;
  std::mutex m_;
  std::condition_variable ready_, room_;
  std::deque<Job> jobs_;
  bool closed_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

// The mesh model: the keyframes integrated into a TSDF at their final poses, with the settings
// the shared rule picks from their depths (mapping/mesh_settings.hpp; `ifs mesh` uses it too).
void make_mesh(OdometryRun& rec, const PipelineConfig& config, const std::vector<Frame>& frames,
               const std::vector<Pose>& poses) {
  std::vector<float> depths;
  for (const Frame& f : frames) add_depth_samples(f, depths);
  TsdfSettings ts = mesh_tsdf_settings(depths, config.mesh_voxel_m, config.mesh_truncation_m, config.mesh_min_voxel_m);
  ts.threads = int(resolve_threads(config.threads));
  TsdfVolume volume(ts);
  OdometryRun::MeshStats st;
  st.voxel_m = ts.voxel_m;
  st.truncation_m = ts.truncation_m;
  auto t0 = Clock::now();
  for (std::size_t i = 0; i < frames.size() && i < poses.size(); ++i)
    if (!frames[i].depth.empty()) volume.integrate(frames[i], poses[i]), ++st.keyframes;
  st.integrate_s = seconds_since(t0);
  t0 = Clock::now();
  rec.mesh = volume.extract_mesh();
  st.extract_s = seconds_since(t0);
  st.blocks = volume.block_count();
  st.memory_bytes = volume.memory_bytes();
  rec.mesh_stats = st;
}

}  // namespace

OdometryRun run_odometry(FrameSource& src, const PipelineConfig& config, const OdometryCallbacks& callbacks) {
  RuntimePipeline p = make_pipeline(config);
  OdometryRun rec;
  const bool backend = config.backend_enabled();
  const bool mesh = config.map && config.model == "mesh";
  if (config.map && !mesh) {
    if (config.model != "cloud") throw InvalidArgument("--model '" + config.model + "': expected mesh, cloud or none");
    rec.map.emplace(config.voxel_m);
  }

  std::optional<KeyframeGraph<FrameData>> graph;
  double backend_s = 0.0;
  if (backend) {
    rec.backend.emplace();
    BackendSettings bs = config.backend;
    KeyframeGraph<FrameData>::Optimize opt = make_optimizer();
    rec.backend->optimizer_available = bool(opt);
    if (!opt) bs.optimize = false;
    KeyframeGraph<FrameData>::RegisterDense dense;
    if (p.estimator.dense_available())
      dense = [&p](const FrameData& o, const FrameData& c, const Pose& initial) { return p.estimator.estimate_dense(o, c, initial); };
    // KLT through every frame (the chain) cannot reach keyframes far apart in time: their frames
    // are gone, and the chain is the front-end's, changing on its thread meanwhile. The back-end
    // tracks KLT directly from keyframe to keyframe (the same for any thread count).
    std::shared_ptr<const AnyWindowMatcher> direct;
    if (config.correspondence == "klt") direct = std::make_shared<const AnyWindowMatcher>(KltMatcher{});
    graph.emplace(
        bs,
        [&p, direct](const FrameData& o, const FrameData& c) {
          if (!direct) return p.register_edge(o, c);
          return p.estimator.complete(p.estimator.estimate(direct->match(o, c), o, c), o, c);
        },
        std::move(dense), std::move(opt));
  }
  // The features of the frames still in the pipeline, for the keyframes the back-end keeps.
  std::deque<std::shared_ptr<const FrameData>> recent;
  std::vector<Frame> keyframe_frames;  // with the back-end: fused into the map at the optimised poses
  // The back-end takes the keyframes in order, beside the front-end when there are threads for it.
  struct BackendJob {
    KeyframeEvent event;  // without pixels
    std::shared_ptr<const FrameData> features;
  };
  const unsigned threads = resolve_threads(config.threads);
  std::optional<OrderedWorker<BackendJob>> backend_worker;
  if (graph)
    backend_worker.emplace(
        [&](BackendJob& j) {
          const auto t0 = Clock::now();
          // A lazy cloud's maker holds the frame's pixels until it runs: made now (the maker is
          // then dropped), a keyframe the graph keeps costs its features and cloud, not its pixels.
          j.features->prepared_cloud();
          graph->add(j.event, std::move(j.features));
          backend_s += seconds_since(t0);
        },
        threads > 1, 64);

  auto take = [&](StepOutput&& o) {
    if (callbacks.step) callbacks.step(o);
    for (auto& k : o.keyframes) {
      if (graph) {
        std::shared_ptr<const FrameData> f;
        for (const auto& r : recent)
          if (r->frame_index == k.frame.index) f = r;
        if (!f) f = p.store.add(k.frame);  // (never: keyframes leave the pipeline within its buffer)
        rec.backend->odometry.push_back(k.frame.timestamp_s, k.T_world_camera);
        // A queued keyframe whose cloud is not made yet holds its frame's pixels (the lazy
        // cloud's maker): when the back-end lags, the front-end makes the cloud itself, so that
        // at most kPixelJobs queued keyframes hold pixels (1.5 MB each at 640x480), the rest their
        // features and cloud. The cloud is the same whichever thread makes it.
        constexpr std::size_t kPixelJobs = 4;
        if (backend_worker->pending() >= kPixelJobs) f->prepared_cloud();
        BackendJob job{k, std::move(f)};
        job.event.frame.color = {};
        job.event.frame.depth = {};
        job.event.frame.storage.reset();
        backend_worker->push(std::move(job));
      } else {
        if (rec.map) rec.map->add(k.frame, k.T_world_camera);
        rec.trajectory.push_back(k.frame.timestamp_s, k.T_world_camera);
      }
      // Models made at the final poses keep the keyframes' pixels until then.
      if (mesh || (graph && rec.map)) keyframe_frames.push_back(model_frame(k.frame, config.mesh_pixel_step));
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
  std::deque<std::shared_ptr<const FrameData>> matrix_recent;
  auto full_matrix_row = [&](const std::shared_ptr<const FrameData>& feats) {
    for (const auto& prev : matrix_recent)
      rec.matrix.push_back({int(prev->frame_index), int(feats->frame_index), p.register_features(*prev, *feats).inliers});
    matrix_recent.push_back(feats);
    if (matrix_recent.size() > config.window) matrix_recent.pop_front();
  };
  const std::size_t keep = p.settings.buffer_limit() + 2;

  const auto start = Clock::now();
  double features_s = 0.0;
  const std::optional<std::size_t> total = src.size();
  // Frames are decoded (where the source defers its decoding) and their features extracted
  // ahead of the selector, on `threads` workers, and taken back in stream order: every frame's
  // features are what the store would make of it alone, so the output is the same whatever the
  // thread count. With one thread all of it runs here, in turn.
  struct Prepared {
    Frame frame;
    std::shared_ptr<const FrameData> features;  // null: the store extracts in push()
    double decode_s = 0.0, features_s = 0.0;
  };
  const bool apart = p.store.extracts_apart();
  OrderedPool<Prepared> ahead(threads > 1 ? threads : 0);
  // A window's registrations to its origin, concurrently (Pipeline::parallel).
  OrderedPool<bool> registrations(threads > 1 ? threads : 0);
  if (threads > 1)
    p.parallel = [&registrations](std::size_t n, const std::function<void(std::size_t)>& body) {
      parallel_for(registrations, n, body);
    };
  // Once the stream has ended the front-end's threads are idle: the back-end, still busy with the
  // keyframes it has queued, registers each keyframe's local edges, and its candidates `threads`
  // at a time, on them (the same results as in turn).
  std::atomic<bool> stream_ended{false};
  if (graph && threads > 1)
    graph->set_parallel([&](std::size_t n, const std::function<void(std::size_t)>& body) {
      if (!stream_ended.load(std::memory_order_acquire)) return false;
      parallel_for(registrations, n, body);
      return true;
    }, threads);
  const std::size_t max_ahead = threads > 1 ? 2 * std::size_t(threads) + 2 : 1;
  bool more = true;
  auto fill = [&] {
    while (more && ahead.in_flight() < max_ahead) {
      const auto t0 = Clock::now();
      std::optional<DeferredFrame> d = src.next_deferred();
      rec.decode_s += seconds_since(t0);  // (a source that does not defer decodes here)
      if (!d) {
        more = false;
        break;
      }
      ahead.submit([&p, apart, d = std::move(*d)] {
        Prepared r;
        const auto t1 = Clock::now();
        r.frame = d();
        const auto t2 = Clock::now();
        if (apart) r.features = p.store.extract(r.frame);
        r.decode_s = std::chrono::duration<double>(t2 - t1).count();
        r.features_s = seconds_since(t2);
        return r;
      });
    }
  };
  for (fill(); ahead.in_flight() > 0; fill()) {
    Prepared r = ahead.pop();
    rec.decode_s += r.decode_s;
    features_s += r.features_s;  // found by push(): counted as push() would
    Frame& f = r.frame;
    if (rec.frames_read == 0) {
      rec.depth_intrinsics = f.intrinsics;
      rec.color_intrinsics = f.color_intrinsics;
    }
    if (r.features || config.full_matrix || graph) {
      const auto tf = Clock::now();
      auto feats = r.features ? p.store.add(f, std::move(r.features)) : p.store.add(f);
      features_s += seconds_since(tf);
      if (config.full_matrix) full_matrix_row(feats);
      if (graph) {
        recent.push_back(std::move(feats));
        if (recent.size() > keep) recent.pop_front();
      }
    }
    take(p.push(std::move(f)));
    ++rec.frames_read;
    if (callbacks.progress) callbacks.progress(rec.frames_read, total);
  }
  take(p.finish());
  p.parallel = {};  // (the pool goes before the pipeline)
  if (graph) {
    const auto t0 = Clock::now();
    stream_ended.store(true, std::memory_order_release);  // (the pool is the back-end's from here)
    backend_worker->finish();
    graph->finish();
    BackendRun& b = *rec.backend;
    b.graph = graph->graph();
    b.candidates = graph->candidates();
    b.piece_of_keyframe = graph->pieces();
    b.pieces = graph->piece_count();
    b.optimizations = graph->optimizations();
    b.graph_bytes = graph->memory_bytes();
    for (std::size_t i = 0; i < b.graph.nodes.size(); ++i) b.keyframe_bytes += keyframe_bytes(graph->features(i));
    for (const auto& n : b.graph.nodes) rec.trajectory.push_back(n.timestamp_s, n.T_world_camera);
    if (rec.map)
      for (std::size_t i = 0; i < keyframe_frames.size() && i < b.graph.nodes.size(); ++i)
        rec.map->add(keyframe_frames[i], b.graph.nodes[i].T_world_camera);
    b.seconds = backend_s + seconds_since(t0);
  }
  {
    // Every frame at the keyframes' final poses (the back-end's nodes, when it ran).
    std::vector<KeyframePose> final_poses;
    if (rec.backend)
      for (const auto& n : rec.backend->graph.nodes) final_poses.push_back({n.frame_index, n.T_world_camera});
    else
      for (std::size_t i = 0; i < rec.keyframes.size() && i < rec.trajectory.size(); ++i)
        final_poses.push_back({rec.keyframes[i].frame.index, rec.trajectory[i].T_world_camera});
    rec.frame_trajectory = place_frames(rec.frames, final_poses);
  }
  if (mesh) {
    std::vector<Pose> poses;
    for (const auto& kp : rec.trajectory) poses.push_back(kp.T_world_camera);
    make_mesh(rec, config, keyframe_frames, poses);
  }
  keyframe_frames.clear();
  rec.total_s = seconds_since(start);
  rec.stages = p.times();
  rec.stages.features_s += features_s;
  return rec;
}

}  // namespace ifs
