// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// TsdfVolume: a truncated signed distance field in hashed voxel blocks, fused from RGB-D frames
// at known poses (Curless and Levoy 1996; KinectFusion's projective update; the voxel hashing of
// Niessner et al. 2013), and its surface as a coloured triangle mesh by marching cubes.
//
// Conventions. Voxel (i, j, k) has its centre at (i, j, k) * voxel_m in the world frame. A block
// with integer key b holds the block_size^3 voxels b * block_size + [0, block_size)^3. The field is
// positive in front of the surface (free space) and negative behind it, tsdf = sdf / truncation in
// [-1, 1]; the mesh's triangles face the free space (counter-clockwise seen from the camera).
//
// Integration of a frame (integrate()):
//  1. Allocation: every allocation_stride-th pixel in u and v with a depth d in [min_depth_m,
//     max_depth_m] marks the blocks its ray crosses between depths d - truncation and
//     d + truncation (samples half a block apart); missing blocks are created.
//  2. Update: each voxel of each block marked in step 1 is projected into the depth image. The
//     measured depth there is the bilinear interpolation of the inverse depth of the four
//     neighbouring pixels (exact on planes) when all four are valid and within one truncation of
//     each other, else the nearest pixel's. With z the voxel's depth in the camera,
//     sdf = d - z (projective distance along the optical axis); voxels with sdf < -truncation
//     (occluded) are left alone, else tsdf = min(1, sdf / truncation) enters a running weighted
//     average with the weight w(d) = (sigma(min_depth_m) / sigma(d))^2 where sigma is
//     noise.axial_sigma_m (Kinect v1, near limit 0.3-0.5 m: 1 there, 0.04 at 2 m, 0.004 at 3.5 m), or w = 1 when
//     noise_weighting is off. The accumulated weight is capped at max_weight, so the field keeps
//     adapting. Colour: voxels with |sdf| < truncation average the colour pixel seen along the
//     voxel's ray (Frame::depth_to_color_pixel) with the same weights tapered by
//     1 - |sdf| / truncation (a voxel's colour comes mostly from the views that see it on the
//     surface, not from rays grazing past a silhouette). The update is computed in single
//     precision (the block's origin in the camera frame in double).
//
// Only the blocks the frame's truncation band touches are updated: free space far in front of a
// surface is not carved (a moved object leaves its old surface until it is seen again near it).
//
// Mesh (extract_mesh()): marching cubes on the cubes whose 8 corner voxels all have weight > 0,
// looking neighbours up across block borders through the hash. The case table is generated, not
// typed in: on each cube face the zero crossings are joined so that each negative corner run is
// cut off (on a face with alternating signs the two negative corners are separated, a rule that
// depends on the face alone, so neighbouring cubes agree and the mesh has no cracks), the face
// segments chain into closed loops, and each loop becomes a triangle fan. Vertices lie on the
// voxel edges (linear interpolation of the tsdf, colour likewise) and are shared between the
// triangles of neighbouring cubes (one vertex per crossed edge), so the mesh is indexed and
// watertight where the field is. Output order is deterministic (blocks in key order).
//
// Memory: a voxel is 24 bytes (tsdf, weight, colour RGB and its weight, floats): a block of 8^3
// is 12 KiB plus its hash entry. Not thread-safe for concurrent integrate() calls.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <ifs/core/camera.hpp>
#include <ifs/core/depth_noise_model.hpp>
#include <ifs/core/error.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/core/threads.hpp>

namespace ifs {

/// An indexed triangle mesh with one colour per vertex (8-bit RGB). Triangles are vertex
/// indices, counter-clockwise seen from the side the normal points to.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<std::uint8_t, 3>> colors;  ///< one per vertex, or empty
  std::vector<std::array<std::uint32_t, 3>> triangles;

  bool empty() const noexcept { return triangles.empty(); }
};

/// Settings of a TsdfVolume. The defaults suit a Kinect v1 class camera at room scale
/// (0.3 .. 4 m): 1 cm voxels, 4 cm truncation. for_depth_range() derives them from a depth range.
struct TsdfSettings {
  double voxel_m = 0.01;        ///< voxel edge [m], > 0
  double truncation_m = 0.04;   ///< truncation distance [m], >= voxel_m
  double min_depth_m = 0.3;     ///< depths below this are ignored [m], >= 0
  double max_depth_m = 4.0;     ///< depths above this are ignored [m], > min_depth_m
  bool noise_weighting = true;  ///< weight observations by (sigma(min_depth) / sigma(d))^2; false: 1
  DepthNoiseModel noise;        ///< the sensor's axial noise sigma(d) for the weights
  int block_size = 8;           ///< voxels per block edge, in [2, 64]
  float max_weight = 100.0f;    ///< cap on a voxel's accumulated weight, > 0
  int allocation_stride = 2;    ///< every n-th pixel (u and v) allocates blocks, >= 1
  bool integrate_color = true;  ///< false: colours are neither read nor stored in the mesh
  int threads = 0;              ///< threads updating blocks (0: all cores); the result is the same for any

  /// Throws InvalidArgument naming the first field outside its domain.
  void validate() const {
    auto bad = [](const std::string& what) { throw InvalidArgument("TsdfSettings: " + what); };
    if (!(voxel_m > 0.0) || !std::isfinite(voxel_m)) bad("voxel_m must be > 0");
    if (!(truncation_m >= voxel_m) || !std::isfinite(truncation_m)) bad("truncation_m must be >= voxel_m");
    if (!(min_depth_m >= 0.0)) bad("min_depth_m must be >= 0");
    if (!(max_depth_m > min_depth_m) || !std::isfinite(max_depth_m)) bad("max_depth_m must be > min_depth_m");
    if (block_size < 2 || block_size > 64) bad("block_size must be in [2, 64]");
    if (!(max_weight > 0.0f)) bad("max_weight must be > 0");
    if (allocation_stride < 1) bad("allocation_stride must be >= 1");
    if (!(noise.axial_sigma_m(min_depth_m) > 0.0)) bad("noise.axial_sigma_m must be > 0");
  }

  /// Settings for a scene seen between min_depth_m and max_depth_m (the sensor's usable range).
  /// Rule, with z_mid = (min + max) / 2 and sigma = noise.axial_sigma_m:
  ///   voxel_m      = clamp(max(sigma(z_mid), 2 z_mid noise.lateral_rad), 0.005, 0.05), rounded to
  ///                  0.5 mm: the axial noise or two pixel footprints at the middle depth, whichever
  ///                  is coarser (finer voxels only resolve noise);
  ///   truncation_m = max(4 voxel_m, 3 sigma(max_depth_m)): the band must hold the noise of the
  ///                  farthest measurements, and at least four voxels for a clean zero crossing.
  /// Kinect v1 (0.5 .. 4.5 m): voxel 9.5 mm, truncation 9.9 cm; 0.3 .. 2 m: voxel 5 mm, 2 cm.
  /// Throws InvalidArgument unless 0 <= min_depth_m < max_depth_m.
  static TsdfSettings for_depth_range(double min_depth_m, double max_depth_m, const DepthNoiseModel& noise = {}) {
    if (!(min_depth_m >= 0.0) || !(max_depth_m > min_depth_m) || !std::isfinite(max_depth_m))
      throw InvalidArgument("TsdfSettings::for_depth_range: need 0 <= min_depth_m < max_depth_m");
    TsdfSettings s;
    s.noise = noise;
    s.min_depth_m = min_depth_m;
    s.max_depth_m = max_depth_m;
    const double z_mid = 0.5 * (min_depth_m + max_depth_m);
    const double v = std::max(noise.axial_sigma_m(z_mid), 2.0 * z_mid * noise.lateral_rad);
    s.voxel_m = std::round(std::clamp(v, 0.005, 0.05) / 0.0005) * 0.0005;
    s.truncation_m = std::max(4.0 * s.voxel_m, 3.0 * noise.axial_sigma_m(max_depth_m));
    s.validate();
    return s;
  }
};

/// A TSDF in hashed voxel blocks (see the file comment for the method).
class TsdfVolume {
 public:
  /// One voxel: the running averages and their weights.
  struct Voxel {
    float tsdf = 1.0f;
    float weight = 0.0f;
    float rgb[3] = {0.0f, 0.0f, 0.0f};  ///< 0..255
    float color_weight = 0.0f;
  };
  /// Integer block coordinates.
  struct BlockKey {
    int x = 0, y = 0, z = 0;
    bool operator==(const BlockKey& o) const noexcept { return x == o.x && y == o.y && z == o.z; }
    bool operator<(const BlockKey& o) const noexcept {
      return x != o.x ? x < o.x : (y != o.y ? y < o.y : z < o.z);
    }
  };
  struct BlockKeyHash {
    std::size_t operator()(const BlockKey& k) const noexcept {
      return std::size_t((std::uint64_t(std::uint32_t(k.x)) * 73856093u) ^ (std::uint64_t(std::uint32_t(k.y)) * 19349669u) ^
                         (std::uint64_t(std::uint32_t(k.z)) * 83492791u));
    }
  };
  using Block = std::vector<Voxel>;  ///< block_size^3 voxels, x fastest

  /// Throws InvalidArgument for bad settings (TsdfSettings::validate).
  explicit TsdfVolume(const TsdfSettings& settings) : s_(settings) {
    s_.validate();
    n_ = s_.block_size;
    sigma_min_depth_ = s_.noise.axial_sigma_m(s_.min_depth_m);
  }

  const TsdfSettings& settings() const noexcept { return s_; }
  std::size_t block_count() const noexcept { return blocks_.size(); }
  /// Bytes held: the voxels plus an estimate of the hash table's nodes and buckets.
  std::size_t memory_bytes() const noexcept {
    const std::size_t per_block = std::size_t(n_) * n_ * n_ * sizeof(Voxel) + sizeof(Block) + sizeof(BlockKey) +
                                  2 * sizeof(void*);  // node: key, vector header, next pointer, cached hash
    return blocks_.size() * per_block + blocks_.bucket_count() * sizeof(void*) + sizeof(*this);
  }
  /// The block with key k, or null.
  const Block* find_block(const BlockKey& k) const {
    const auto it = blocks_.find(k);
    return it == blocks_.end() ? nullptr : &it->second;
  }
  /// The voxel with global index (i, j, k), or null when its block is not allocated.
  const Voxel* find_voxel(int i, int j, int k) const {
    const Block* b = find_block({floor_div(i), floor_div(j), floor_div(k)});
    return b ? &(*b)[local_index(i - floor_div(i) * n_, j - floor_div(j) * n_, k - floor_div(k) * n_)] : nullptr;
  }

  /// Fuses one frame seen from T_world_camera (camera-to-world). Uses frame.depth,
  /// frame.intrinsics (of the depth image; distortion ignored) and, when integrate_color is set
  /// and frame.color is not empty, frame.color (3 channels, frame.color_order) through
  /// frame.depth_to_color_pixel. Throws InvalidArgument when the depth is empty, the intrinsics
  /// are invalid or do not match the depth image's size, or the colour is not 3 channels.
  void integrate(const Frame& frame, const Pose& T_world_camera) {
    const PinholeIntrinsics& K = frame.intrinsics;
    if (frame.depth.empty()) throw InvalidArgument("TsdfVolume::integrate: the frame has no depth");
    if (!K.valid() || K.width != frame.depth.width() || K.height != frame.depth.height())
      throw InvalidArgument("TsdfVolume::integrate: intrinsics invalid or not of the depth image's size");
    const bool use_color = s_.integrate_color && !frame.color.empty();
    if (use_color && frame.color.channels != 3)
      throw InvalidArgument("TsdfVolume::integrate: colour must have 3 channels");

    const int W = K.width, H = K.height;
    // The depth in metres and its inverse once, 0 where invalid or out of range.
    depth_.assign(std::size_t(W) * std::size_t(H), 0.0f);
    inv_depth_.assign(depth_.size(), 0.0f);
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const float d = frame.depth.at_m(u, v);
        if (!(d >= s_.min_depth_m && d <= s_.max_depth_m)) continue;
        depth_[std::size_t(v) * std::size_t(W) + std::size_t(u)] = d;
        inv_depth_[std::size_t(v) * std::size_t(W) + std::size_t(u)] = 1.0f / d;
      }

    const std::size_t threads = std::min<std::size_t>(resolve_threads(s_.threads), 16);
    // 1. Allocation along the truncation band of every allocation_stride-th pixel.
    const std::vector<std::pair<BlockKey, Block*>> touched = touched_blocks(K, T_world_camera, threads);

    // 2. Projective update of every voxel of the touched blocks. The camera-frame position of
    // voxel (i, j, k) of a block is its origin's plus i, j, k steps along the voxel axes.
    const Eigen::Matrix3d R_cw = T_world_camera.linear().transpose();
    const Eigen::Vector3d t_cw = -R_cw * T_world_camera.translation();
    const Eigen::Matrix3d step = R_cw * s_.voxel_m;  // columns: one voxel along world x, y, z
    const double trunc = s_.truncation_m, inv_trunc = 1.0 / trunc;
    // Blocks are allocated first (the hash changes), then updated in parallel: each voxel by
    // one thread, in the same order, so the result does not depend on the thread count.
    // In single precision: a voxel's camera-frame position, pixel and depth need no more (at
    // 10 m a float resolves 1 micrometre, a pixel 1/1000 of itself).
    const Eigen::Matrix3f stepf = step.cast<float>();
    const float truncf = float(trunc), inv_truncf = float(inv_trunc);
    const float fx = float(K.fx), fy = float(K.fy), cx = float(K.cx), cy = float(K.cy);
    const float umax = float(W - 1), vmax = float(H - 1);
    auto update = [&](std::size_t b) {
      const BlockKey& key = touched[b].first;
      Block& block = *touched[b].second;
      const Eigen::Vector3f origin =
          (R_cw * (Eigen::Vector3d(double(key.x), double(key.y), double(key.z)) * (n_ * s_.voxel_m)) + t_cw).cast<float>();
      for (int k = 0; k < n_; ++k)
        for (int j = 0; j < n_; ++j) {
          const Eigen::Vector3f row = origin + stepf.col(1) * float(j) + stepf.col(2) * float(k);
          Voxel* vrow = &block[local_index(0, j, k)];
          for (int i = 0; i < n_; ++i) {
            const Eigen::Vector3f pc = row + stepf.col(0) * float(i);
            if (!(pc.z() > 0.0f)) continue;
            const float iz = 1.0f / pc.z();
            const float u = fx * pc.x() * iz + cx, v = fy * pc.y() * iz + cy;
            if (!(u >= 0.0f && v >= 0.0f && u <= umax && v <= vmax)) continue;
            const float d = sample_depth(u, v, W, H);
            if (!(d > 0.0f)) continue;
            const float sdf = d - pc.z();
            if (sdf < -truncf) continue;
            const float tsdf = std::min(1.0f, sdf * inv_truncf);
            Voxel& vx = vrow[i];
            const float wf = weight(d);
            vx.tsdf = (vx.tsdf * vx.weight + tsdf * wf) / (vx.weight + wf);
            vx.weight = std::min(vx.weight + wf, s_.max_weight);
            // Colour from the observations that see the voxel near the surface, tapered.
            if (use_color && sdf < truncf) add_color(frame, u, v, wf * (1.0f - std::abs(sdf) * inv_truncf), vx);
          }
        }
    };
    in_parallel(touched.size() < 64 ? 1 : threads, [&](std::size_t t, std::size_t n) {
      for (std::size_t b = t; b < touched.size(); b += n) update(b);
    });
  }

  /// The zero crossing as a triangle mesh (see the file comment). Deterministic.
  TriangleMesh extract_mesh() const {
    TriangleMesh mesh;
    std::vector<BlockKey> keys;
    keys.reserve(blocks_.size());
    for (const auto& kv : blocks_) keys.push_back(kv.first);
    std::sort(keys.begin(), keys.end());
    const auto& table = detail_case_table();
    // Vertex of a crossed edge: keyed by the edge's lower voxel (global index) and its axis.
    std::unordered_map<std::uint64_t, std::uint32_t> edge_vertex;
    const Voxel* corner[8];
    for (const BlockKey& key : keys) {
      const Block& block = blocks_.at(key);
      const Block* nb[8];  // the neighbour blocks at +x, +y, +z offsets (bit 0, 1, 2), self at 0
      for (int c = 0; c < 8; ++c) nb[c] = c == 0 ? &block : find_block({key.x + (c & 1), key.y + ((c >> 1) & 1), key.z + ((c >> 2) & 1)});
      for (int k = 0; k < n_; ++k)
        for (int j = 0; j < n_; ++j)
          for (int i = 0; i < n_; ++i) {
            int cube = 0;
            bool complete = true;
            for (int c = 0; c < 8 && complete; ++c) {
              int ci = i + (c & 1), cj = j + ((c >> 1) & 1), ck = k + ((c >> 2) & 1);
              const int b = (ci == n_ ? 1 : 0) | (cj == n_ ? 2 : 0) | (ck == n_ ? 4 : 0);
              if (!nb[b]) {
                complete = false;
                break;
              }
              if (ci == n_) ci = 0;
              if (cj == n_) cj = 0;
              if (ck == n_) ck = 0;
              corner[c] = &(*nb[b])[local_index(ci, cj, ck)];
              if (!(corner[c]->weight > 0.0f)) complete = false;
              if (corner[c]->tsdf < 0.0f) cube |= 1 << c;
            }
            if (!complete || cube == 0 || cube == 255) continue;
            const int gi = key.x * n_ + i, gj = key.y * n_ + j, gk = key.z * n_ + k;
            const auto& tris = table[std::size_t(cube)];
            for (std::size_t t = 0; t + 2 < tris.size(); t += 3) {
              std::array<std::uint32_t, 3> tri{};
              for (int e = 0; e < 3; ++e)
                tri[std::size_t(e)] = edge_vertex_index(tris[t + std::size_t(e)], gi, gj, gk, corner, edge_vertex, mesh);
              mesh.triangles.push_back(tri);
            }
          }
    }
    if (!s_.integrate_color) mesh.colors.clear();
    return mesh;
  }

 private:
  int floor_div(int a) const noexcept { return a >= 0 ? a / n_ : -((-a + n_ - 1) / n_); }
  std::size_t local_index(int i, int j, int k) const noexcept {
    return (std::size_t(k) * std::size_t(n_) + std::size_t(j)) * std::size_t(n_) + std::size_t(i);
  }

  /// Runs body(t, n) for t in [0, n) on n threads (n = 1: here).
  template <class Body>
  static void in_parallel(std::size_t n, Body&& body) {
    if (n <= 1) return body(std::size_t{0}, std::size_t{1});
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < n; ++t) pool.emplace_back([&body, t, n] { body(t, n); });
    body(std::size_t{0}, n);
    for (auto& th : pool) th.join();
  }

  /// The blocks crossed by the truncation band of the sampled pixels, allocated, with their keys
  /// in key order. The rows of samples are split among `threads`.
  std::vector<std::pair<BlockKey, Block*>> touched_blocks(const PinholeIntrinsics& K, const Pose& T_world_camera, std::size_t threads) {
    const int stride = s_.allocation_stride;
    const int rows = (K.height + stride - 1) / stride;
    std::vector<std::vector<BlockKey>> found(std::max<std::size_t>(1, std::min<std::size_t>(threads, std::size_t(rows))));
    in_parallel(found.size(), [&](std::size_t t, std::size_t n) {
      touched_rows(K, T_world_camera, int(t), int(n), found[t]);
    });
    std::vector<BlockKey> keys = std::move(found[0]);
    for (std::size_t t = 1; t < found.size(); ++t) keys.insert(keys.end(), found[t].begin(), found[t].end());
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    std::vector<std::pair<BlockKey, Block*>> out;
    out.reserve(keys.size());
    for (const BlockKey& key : keys) {
      Block& b = blocks_[key];  // (the map's nodes stay put as it grows)
      if (b.empty()) b.resize(std::size_t(n_) * n_ * n_);
      out.emplace_back(key, &b);
    }
    return out;
  }

  /// The blocks of touched_blocks() seen from rows first, first + step, ... of the samples, each once.
  void touched_rows(const PinholeIntrinsics& K, const Pose& T_world_camera, int first, int step,
                    std::vector<BlockKey>& out) const {
    std::unordered_set<BlockKey, BlockKeyHash> seen;
    const double block_m = s_.voxel_m * n_;
    const double inv_voxel = 1.0 / s_.voxel_m;
    const Eigen::Matrix3d& R = T_world_camera.linear();
    const Eigen::Vector3d& t = T_world_camera.translation();
    const int stride = s_.allocation_stride;
    for (int v = first * stride; v < K.height; v += step * stride)
      for (int u = 0; u < K.width; u += stride) {
        const double d = depth_[std::size_t(v) * std::size_t(K.width) + std::size_t(u)];
        if (!(d > 0.0)) continue;
        const Eigen::Vector3d ray = R * Eigen::Vector3d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
        const double z0 = std::max(d - s_.truncation_m, 1e-3), z1 = d + s_.truncation_m;
        const int steps = int(std::ceil((z1 - z0) * ray.norm() / (0.5 * block_m)));
        BlockKey last{0, 0, 0};
        bool have_last = false;
        for (int s = 0; s <= steps; ++s) {
          const Eigen::Vector3d p = (t + ray * (z0 + (z1 - z0) * s / std::max(steps, 1))) * inv_voxel;
          const BlockKey key{floor_div(int(std::floor(p.x() + 0.5))), floor_div(int(std::floor(p.y() + 0.5))),
                             floor_div(int(std::floor(p.z() + 0.5)))};
          if (have_last && key == last) continue;
          last = key;
          have_last = true;
          if (seen.insert(key).second) out.push_back(key);
        }
      }
  }

  /// The weight of an observation at depth d: (sigma(min_depth) / sigma(d))^2, or 1.
  float weight(double d) const {
    if (!s_.noise_weighting) return 1.0f;
    const double r = sigma_min_depth_ / s_.noise.axial_sigma_m(d);
    return float(r * r);
  }

  /// The depth at continuous pixel (u, v): bilinear in inverse depth when the four neighbours
  /// are valid and agree within one truncation, else the nearest pixel's; 0 when invalid.
  float sample_depth(float u, float v, int W, int H) const {
    if (W >= 2 && H >= 2) {
      const int u0 = std::min(int(u), W - 2), v0 = std::min(int(v), H - 2);
      const float a = u - float(u0), b = v - float(v0);
      const float* r0 = &inv_depth_[std::size_t(v0) * std::size_t(W) + std::size_t(u0)];
      const float* r1 = r0 + W;
      const float i00 = r0[0], i10 = r0[1], i01 = r1[0], i11 = r1[1];
      const float lo = std::min(std::min(i00, i10), std::min(i01, i11));
      if (lo > 0.0f) {
        const float hi = std::max(std::max(i00, i10), std::max(i01, i11));
        if (hi - lo < float(s_.truncation_m) * hi * lo)  // 1 / lo - 1 / hi < truncation
          return 1.0f / ((1 - b) * ((1 - a) * i00 + a * i10) + b * ((1 - a) * i01 + a * i11));
      }
    }
    const int un = std::min(int(u + 0.5f), W - 1), vn = std::min(int(v + 0.5f), H - 1);
    return depth_[std::size_t(vn) * std::size_t(W) + std::size_t(un)];
  }

  void add_color(const Frame& frame, double u, double v, float w, Voxel& vx) const {
    const Eigen::Vector2d c = frame.depth_to_color_pixel(u, v);
    const int cu = int(std::floor(c.x() + 0.5)), cv = int(std::floor(c.y() + 0.5));
    if (cu < 0 || cv < 0 || cu >= frame.color.width || cv >= frame.color.height) return;
    const bool bgr = frame.color_order == ColorOrder::kBGR;
    if (!(w > 0.0f)) return;
    const float sum = vx.color_weight + w, inv = 1.0f / sum;
    for (int ch = 0; ch < 3; ++ch) {
      const float val = float(frame.color(cu, cv, bgr ? 2 - ch : ch));
      vx.rgb[ch] = (vx.rgb[ch] * vx.color_weight + val * w) * inv;
    }
    vx.color_weight = std::min(sum, s_.max_weight);
  }

  /// The mesh vertex on cube edge `edge` (0..11) of the cube with lower corner (gi, gj, gk).
  std::uint32_t edge_vertex_index(int edge, int gi, int gj, int gk, const Voxel* const corner[8],
                                  std::unordered_map<std::uint64_t, std::uint32_t>& edge_vertex,
                                  TriangleMesh& mesh) const {
    const auto& e = detail_edges()[std::size_t(edge)];
    const int a = e[0], b = e[1];  // corner a has the lower coordinate along the edge's axis
    const int axis = (a ^ b) == 1 ? 0 : ((a ^ b) == 2 ? 1 : 2);
    const int ai = gi + (a & 1), aj = gj + ((a >> 1) & 1), ak = gk + ((a >> 2) & 1);
    const std::uint64_t id = (std::uint64_t(std::uint32_t(ai) & 0x1FFFFFu) << 43) |
                             (std::uint64_t(std::uint32_t(aj) & 0x1FFFFFu) << 22) |
                             (std::uint64_t(std::uint32_t(ak) & 0xFFFFFu) << 2) | std::uint64_t(axis);
    const auto found = edge_vertex.find(id);
    if (found != edge_vertex.end()) return found->second;
    const Voxel& va = *corner[a];
    const Voxel& vb = *corner[b];
    const float denom = va.tsdf - vb.tsdf;
    const float f = denom != 0.0f ? std::clamp(va.tsdf / denom, 0.0f, 1.0f) : 0.5f;
    Eigen::Vector3f p{float(ai), float(aj), float(ak)};
    p[axis] += f;
    mesh.vertices.push_back(p * float(s_.voxel_m));
    std::array<std::uint8_t, 3> rgb{};
    for (int ch = 0; ch < 3; ++ch) {
      const float val = va.rgb[ch] + f * (vb.rgb[ch] - va.rgb[ch]);
      rgb[std::size_t(ch)] = std::uint8_t(std::clamp(val + 0.5f, 0.0f, 255.0f));
    }
    mesh.colors.push_back(rgb);
    const auto index = std::uint32_t(mesh.vertices.size() - 1);
    edge_vertex.emplace(id, index);
    return index;
  }

  /// The 12 cube edges as corner pairs (lower corner first); corner c is at (c & 1, c >> 1 & 1, c >> 2 & 1).
  static const std::array<std::array<int, 2>, 12>& detail_edges() {
    static const std::array<std::array<int, 2>, 12> edges = [] {
      std::array<std::array<int, 2>, 12> e{};
      std::size_t n = 0;
      for (int c = 0; c < 8; ++c)
        for (int bit = 1; bit < 8; bit <<= 1)
          if (!(c & bit)) e[n++] = {c, c | bit};
      return e;
    }();
    return edges;
  }

  /// Marching cubes: for each of the 256 sign configurations (bit c set: corner c negative), the
  /// triangles as edge indices, three per triangle, generated as the file comment describes.
  static const std::vector<std::vector<int>>& detail_case_table() {
    static const std::vector<std::vector<int>> table = [] {
      const auto& edges = detail_edges();
      auto edge_of = [&](int a, int b) {
        for (int e = 0; e < 12; ++e)
          if ((edges[std::size_t(e)][0] == a && edges[std::size_t(e)][1] == b) ||
              (edges[std::size_t(e)][0] == b && edges[std::size_t(e)][1] == a))
            return e;
        return -1;
      };
      // Faces: corners counter-clockwise seen from outside the cube.
      std::array<std::array<int, 4>, 6> faces{};
      for (int axis = 0; axis < 3; ++axis) {
        const int b1 = 1 << ((axis + 1) % 3), b2 = 1 << ((axis + 2) % 3), ba = 1 << axis;
        for (int side = 0; side < 2; ++side) {
          const int base = side ? ba : 0;
          std::array<int, 4> f = {base, base | b1, base | b1 | b2, base | b2};  // ccw about +axis
          if (!side) std::swap(f[1], f[3]);  // ccw about -axis
          faces[std::size_t(axis * 2 + side)] = f;
        }
      }
      std::vector<std::vector<int>> out(256);
      for (int cube = 1; cube < 255; ++cube) {
        auto neg = [&](int c) { return (cube >> c) & 1; };
        std::array<int, 12> next;
        next.fill(-1);
        for (const auto& f : faces) {
          // Walking the face's boundary counter-clockwise: each run of negative corners is entered
          // on one edge and left on another; the segment goes from the entry to the exit.
          for (int s = 0; s < 4; ++s) {
            const int c = f[std::size_t(s)], prev = f[std::size_t((s + 3) % 4)];
            if (!neg(c) || neg(prev)) continue;  // c starts a negative run
            int last = s;
            while (neg(f[std::size_t((last + 1) % 4)])) last = (last + 1) % 4;
            const int entry = edge_of(prev, c);
            const int exit = edge_of(f[std::size_t(last)], f[std::size_t((last + 1) % 4)]);
            next[std::size_t(entry)] = exit;
          }
        }
        std::array<bool, 12> used{};
        for (int e0 = 0; e0 < 12; ++e0) {
          if (next[std::size_t(e0)] < 0 || used[std::size_t(e0)]) continue;
          std::vector<int> loop;
          for (int e = e0; !used[std::size_t(e)]; e = next[std::size_t(e)]) {
            used[std::size_t(e)] = true;
            loop.push_back(e);
          }
          for (std::size_t i = 1; i + 1 < loop.size(); ++i) {
            out[std::size_t(cube)].push_back(loop[0]);
            out[std::size_t(cube)].push_back(loop[i]);
            out[std::size_t(cube)].push_back(loop[i + 1]);
          }
        }
      }
      return out;
    }();
    return table;
  }

  TsdfSettings s_;
  int n_ = 8;
  std::unordered_map<BlockKey, Block, BlockKeyHash> blocks_;
  double sigma_min_depth_ = 0.0;  ///< noise.axial_sigma_m(min_depth_m), for weight()
  std::vector<float> depth_;      ///< scratch: the current frame's depth [m], 0 invalid
  std::vector<float> inv_depth_;  ///< scratch: its inverse [1/m], 0 invalid
};

}  // namespace ifs
