// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// AppearanceIndex: which earlier keyframes look like this one, by descriptor voting over a
// locality-sensitive hash of every keyframe's descriptors (no vocabulary file).
#pragma once

#include <algorithm>
#include <cstring>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <ifs/core/error.hpp>
#include <ifs/core/features.hpp>
#include <ifs/mapping/backend_settings.hpp>
#include <ifs/registration/brute_force_matcher.hpp>

namespace ifs {

/// Every keyframe's descriptors in `tables` hash tables. Binary descriptors: a key is `bits`
/// sampled bits of the descriptor (bit-sampling LSH for Hamming distance); float descriptors: the
/// signs of `bits` random projections (hyperplane LSH for angular distance). A query descriptor
/// votes once for each keyframe with a descriptor that shares a bucket with it in any table and
/// is near it (AppearanceSettings::max_hamming, max_float_distance_ratio: a shared bucket alone
/// is chance once the tables hold many keyframes); a keyframe's score is its votes over the
/// query's descriptor count.
class AppearanceIndex {
 public:
  explicit AppearanceIndex(AppearanceSettings s = {}) : s_(s) {
    if (s_.tables < 1 || s_.bits < 1 || s_.bits > 32)
      throw InvalidArgument("AppearanceIndex: tables must be >= 1 and bits within 1..32");
    tables_.resize(std::size_t(s_.tables));
  }

  /// Adds keyframe `id`'s descriptors (copied). The first call fixes the descriptor kind and width.
  /// Throws InvalidArgument for an id added before.
  void add(std::size_t id, const Descriptors& d) {
    if (d.empty()) return;
    for (const Stored& st : stored_)
      if (st.id == id) throw InvalidArgument("AppearanceIndex: keyframe " + std::to_string(id) + " was added before");
    prepare(d);
    const std::uint32_t slot = std::uint32_t(stored_.size());
    stored_.push_back({id, d});
    for (int r = 0; r < d.rows; ++r)
      for (int t = 0; t < s_.tables; ++t) tables_[std::size_t(t)][key(d, r, t)].push_back({slot, std::uint32_t(r)});
  }

  /// The `k` best-scoring keyframes (score > 0), best first (lower id among equals), leaving out
  /// those `exclude` returns true for.
  template <class Exclude>
  std::vector<std::pair<std::size_t, double>> query(const Descriptors& d, std::size_t k, Exclude&& exclude) const {
    std::vector<std::pair<std::size_t, double>> out;
    if (d.empty() || !prepared_ || d.kind != kind_ || d.cols != cols_) return out;
    // Votes and exclusions by slot (a keyframe's place in stored_): exclude() is asked once per
    // keyframe that shares a bucket, not once per vote.
    std::vector<int> votes(stored_.size(), 0);
    std::vector<signed char> excluded(stored_.size(), -1);
    std::vector<std::uint32_t> voted;
    for (int r = 0; r < d.rows; ++r) {
      voted.clear();
      for (int t = 0; t < s_.tables; ++t) {
        const auto& table = tables_[std::size_t(t)];
        const auto it = table.find(key(d, r, t));
        if (it == table.end()) continue;
        for (const Entry& e : it->second)
          if (similar(d, r, stored_[e.slot].descriptors, int(e.row))) voted.push_back(e.slot);
      }
      std::sort(voted.begin(), voted.end());
      voted.erase(std::unique(voted.begin(), voted.end()), voted.end());
      // A descriptor that matches in many keyframes (a plain wall's) says nothing about where one is.
      if (voted.size() > s_.max_bucket_keyframes) continue;
      for (const std::uint32_t slot : voted) {
        if (excluded[slot] < 0) excluded[slot] = exclude(stored_[slot].id) ? 1 : 0;
        if (!excluded[slot]) ++votes[slot];
      }
    }
    for (std::size_t slot = 0; slot < votes.size(); ++slot)
      if (votes[slot] > 0) out.emplace_back(stored_[slot].id, double(votes[slot]) / double(d.rows));
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
      return a.second != b.second ? a.second > b.second : a.first < b.first;
    });
    if (out.size() > k) out.resize(k);
    return out;
  }

  std::size_t size() const noexcept { return stored_.size(); }
  /// Bytes held: the descriptor copies and the tables' entries.
  std::size_t memory_bytes() const {
    std::size_t b = 0;
    for (const auto& st : stored_) b += st.descriptors.bytes.capacity() + st.descriptors.floats.capacity() * sizeof(float);
    for (const auto& t : tables_)
      for (const auto& kv : t) b += sizeof(kv) + kv.second.capacity() * sizeof(Entry) + 16;
    return b;
  }

 private:
  struct Entry {
    std::uint32_t slot;  ///< into stored_
    std::uint32_t row;
  };
  struct Stored {
    std::size_t id;
    Descriptors descriptors;
  };

  // Whether two descriptors are near enough to count as the same landmark.
  bool similar(const Descriptors& a, int ra, const Descriptors& b, int rb) const {
    if (kind_ == Descriptors::Kind::kBinary) {
      const std::uint8_t* x = a.binary_row(ra);
      const std::uint8_t* y = b.binary_row(rb);
      int d = 0, c = 0;
      for (; c + 8 <= cols_; c += 8) {
        std::uint64_t wx, wy;
        std::memcpy(&wx, x + c, 8);
        std::memcpy(&wy, y + c, 8);
        d += detail::popcount64(wx ^ wy);
      }
      for (; c < cols_; ++c) d += detail::popcount64(std::uint64_t(x[c] ^ y[c]));
      return d <= s_.max_hamming;
    }
    const float* x = a.float_row(ra);
    const float* y = b.float_row(rb);
    float dd = 0.0f, nn = 0.0f;
    for (int c = 0; c < cols_; ++c) dd += (x[c] - y[c]) * (x[c] - y[c]), nn += x[c] * x[c];
    return dd <= s_.max_float_distance_ratio * s_.max_float_distance_ratio * nn;
  }

  void prepare(const Descriptors& d) {
    if (prepared_) {
      if (d.kind != kind_ || d.cols != cols_)
        throw InvalidArgument("AppearanceIndex: descriptors of another kind or width than the first keyframe's");
      return;
    }
    kind_ = d.kind;
    cols_ = d.cols;
    std::mt19937_64 rng(s_.seed);
    const std::size_t n = std::size_t(s_.tables) * std::size_t(s_.bits);
    if (kind_ == Descriptors::Kind::kBinary) {
      std::uniform_int_distribution<int> bit(0, cols_ * 8 - 1);
      for (std::size_t i = 0; i < n; ++i) bits_.push_back(bit(rng));
    } else {
      std::normal_distribution<float> g(0.0f, 1.0f);
      planes_.resize(n * std::size_t(cols_));
      for (float& v : planes_) v = g(rng);
    }
    prepared_ = true;
  }

  std::uint32_t key(const Descriptors& d, int row, int table) const {
    std::uint32_t k = 0;
    const std::size_t first = std::size_t(table) * std::size_t(s_.bits);
    if (kind_ == Descriptors::Kind::kBinary) {
      const std::uint8_t* b = d.binary_row(row);
      for (int i = 0; i < s_.bits; ++i) {
        const int bit = bits_[first + std::size_t(i)];
        k = (k << 1) | std::uint32_t((b[bit >> 3] >> (bit & 7)) & 1);
      }
    } else {
      const float* f = d.float_row(row);
      for (int i = 0; i < s_.bits; ++i) {
        const float* p = planes_.data() + (first + std::size_t(i)) * std::size_t(cols_);
        float dot = 0.0f;
        for (int c = 0; c < cols_; ++c) dot += p[c] * f[c];
        k = (k << 1) | std::uint32_t(dot > 0.0f);
      }
    }
    return k;
  }

  AppearanceSettings s_;
  std::vector<std::unordered_map<std::uint32_t, std::vector<Entry>>> tables_;
  std::vector<Stored> stored_;
  std::vector<int> bits_;
  std::vector<float> planes_;
  Descriptors::Kind kind_ = Descriptors::Kind::kBinary;
  int cols_ = 0;
  bool prepared_ = false;
};

}  // namespace ifs
