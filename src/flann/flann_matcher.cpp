// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <ifs/flann/flann_matcher.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_index.h>
#include <flann/algorithms/lsh_index.h>
#include <flann/util/matrix.h>
#include <flann/util/params.h>

#include <ifs/core/error.hpp>

// ---- Deterministic FLANN indexes ------------------------------------------------------------
// FLANN 1.9 seeds the LSH hash bits (LshTable<unsigned char>) and the KD-tree shuffles from
// std::random_device, so flann::seed_random() does not make them repeatable. The indexes below
// are instantiated for element / distance types of our own, for which we provide the two
// random pieces FLANN leaves open to specialization: the LSH table's hash (a random sample of
// descriptor bits, drawn here from a seeded generator) and the KD-tree's random choices (the
// order of the points and the split dimension among the highest-variance ones).
namespace {

/// One byte of a binary descriptor; a type of its own so that FLANN's LshTable for it is ours.
struct Byte {
  std::uint8_t v;
};

/// What the specializations below draw from while an index is built on this thread.
struct BuildContext {
  std::mt19937 rng;
  unsigned bits = 0;  ///< descriptor bits that carry information (rows are zero-padded)
};
thread_local BuildContext* t_build = nullptr;

/// Sets t_build for the lifetime of a scope.
class BuildScope {
 public:
  BuildScope(unsigned seed, unsigned bits) {
    ctx_.rng.seed(seed);
    ctx_.bits = bits;
    t_build = &ctx_;
  }
  ~BuildScope() { t_build = nullptr; }
  BuildScope(const BuildScope&) = delete;
  BuildScope& operator=(const BuildScope&) = delete;

 private:
  BuildContext ctx_;
};

/// A value in [0, n) from the build generator (mt19937's output is the same everywhere,
/// unlike std::uniform_int_distribution's mapping of it).
unsigned draw_below(unsigned n) {
  static thread_local std::mt19937 fallback(0u);
  std::mt19937& g = t_build ? t_build->rng : fallback;
  return unsigned(g() % n);
}

int popcount_words_generic(const std::uint8_t* a, const std::uint8_t* b, std::size_t n) noexcept {
  int d = 0;
  for (std::size_t k = 0; k < n; k += 8) {
    std::uint64_t x, y;
    std::memcpy(&x, a + k, 8);
    std::memcpy(&y, b + k, 8);
    d += ifs::detail::popcount64(x ^ y);
  }
  return d;
}

#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__) && !defined(__POPCNT__)
#define IFS_DETAIL_POPCNT_DISPATCH_FLANN 1
__attribute__((target("popcnt"))) int popcount_words_popcnt(const std::uint8_t* a, const std::uint8_t* b,
                                                            std::size_t n) noexcept {
  int d = 0;
  for (std::size_t k = 0; k < n; k += 8) {
    std::uint64_t x, y;
    std::memcpy(&x, a + k, 8);
    std::memcpy(&y, b + k, 8);
    d += __builtin_popcountll(x ^ y);
  }
  return d;
}
#endif

using PopcountFn = int (*)(const std::uint8_t*, const std::uint8_t*, std::size_t) noexcept;

PopcountFn best_popcount() noexcept {
#ifdef IFS_DETAIL_POPCNT_DISPATCH_FLANN
  static const PopcountFn fn = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("popcnt") ? &popcount_words_popcnt : &popcount_words_generic;
  }();
  return fn;
#else
  return &popcount_words_generic;
#endif
}

/// Hamming distance on rows of Byte whose length is a multiple of 8.
struct HammingBytes {
  typedef Byte ElementType;
  typedef unsigned int ResultType;
  PopcountFn popcount = best_popcount();

  template <typename Iterator1, typename Iterator2>
  ResultType operator()(Iterator1 a, Iterator2 b, std::size_t size, ResultType /*worst*/ = 0) const {
    return ResultType(popcount(reinterpret_cast<const std::uint8_t*>(&*a),
                               reinterpret_cast<const std::uint8_t*>(&*b), size));
  }
};

/// flann::L2<float> under a name of our own, for the seeded KD-tree below.
struct SeededL2 : flann::L2<float> {};

}  // namespace

namespace flann {
namespace lsh {

// The hash of one table: `key_size` distinct bits sampled from the descriptor's informative
// bits. The bit positions are kept in mask_ (one position per entry).
template <>
inline LshTable<Byte>::LshTable(unsigned int feature_size, unsigned int key_size) {
  initialize(key_size);
  unsigned bits = t_build && t_build->bits > 0 ? t_build->bits : feature_size * 8u;
  bits = std::min(bits, feature_size * 8u);
  std::vector<std::size_t> pos(bits);
  std::iota(pos.begin(), pos.end(), std::size_t(0));
  const unsigned n = std::min<unsigned>(key_size, bits);
  for (unsigned i = 0; i < n; ++i) std::swap(pos[i], pos[i + draw_below(bits - i)]);  // partial Fisher-Yates
  pos.resize(n);
  mask_ = std::move(pos);
}

template <>
inline std::size_t LshTable<Byte>::getKey(const Byte* feature) const {
  std::size_t key = 0;
  for (std::size_t b = 0; b < mask_.size(); ++b) {
    const std::size_t p = mask_[b];
    key |= std::size_t((feature[p >> 3].v >> (p & 7u)) & 1u) << b;
  }
  return key;
}

}  // namespace lsh

template <>
inline void KDTreeIndex<SeededL2>::buildIndexImpl() {
  std::vector<int> ind(size_);
  std::iota(ind.begin(), ind.end(), 0);
  mean_ = new DistanceType[veclen_];
  var_ = new DistanceType[veclen_];
  tree_roots_.resize(std::size_t(trees_));
  for (int t = 0; t < trees_; ++t) {
    for (std::size_t i = ind.size(); i > 1; --i) std::swap(ind[i - 1], ind[draw_below(unsigned(i))]);
    tree_roots_[std::size_t(t)] = divideTree(ind.data(), int(size_));
  }
  delete[] mean_;
  delete[] var_;
  mean_ = var_ = nullptr;
}

// One of the (up to) RAND_DIM dimensions of highest variance, chosen at random.
template <>
inline int KDTreeIndex<SeededL2>::selectDivision(DistanceType* v) {
  std::vector<int> dims(veclen_);
  std::iota(dims.begin(), dims.end(), 0);
  const std::size_t top = std::min<std::size_t>(std::size_t(RAND_DIM), dims.size());
  std::partial_sort(dims.begin(), dims.begin() + std::ptrdiff_t(top), dims.end(),
                    [v](int a, int b) { return v[a] > v[b] || (v[a] == v[b] && a < b); });
  return dims[draw_below(unsigned(top))];
}

}  // namespace flann

namespace ifs {
namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

/// Nearest (and second-nearest) neighbours of a set of query rows. Distances are Hamming
/// bits or L2 (not squared); infinity where none was found.
struct Neighbours {
  std::vector<int> index;
  std::vector<float> d1, d2;
};

/// A FLANN index together with the (padded) copy of the descriptors it was built on.
class Index {
 public:
  virtual ~Index() = default;
  virtual Neighbours query(const Descriptors& rows, int k) const = 0;
  /// Whether this index was built on exactly `d` (of frame `frame_index`).
  bool built_on(const Descriptors& d, std::size_t frame_index) const {
    if (frame_index != frame_index_ || d.rows != rows_ || d.cols != cols_ || d.kind != kind_) return false;
    return same_data(d);
  }

 protected:
  Index(const Descriptors& d, std::size_t frame_index)
      : frame_index_(frame_index), rows_(d.rows), cols_(d.cols), kind_(d.kind) {}
  virtual bool same_data(const Descriptors& d) const = 0;

 private:
  std::size_t frame_index_;
  int rows_, cols_;
  Descriptors::Kind kind_;
};

template <class Flann, class Dist>
Neighbours collect(const Flann& index, flann::Matrix<typename Dist::ElementType> q, int k, bool squared,
                   const flann::SearchParams& params) {
  using R = typename Dist::ResultType;
  std::vector<std::size_t> ind(q.rows * std::size_t(k), kNone);
  std::vector<R> dist(q.rows * std::size_t(k), R(0));
  flann::Matrix<std::size_t> mi(ind.data(), q.rows, std::size_t(k));
  flann::Matrix<R> md(dist.data(), q.rows, std::size_t(k));
  index.knnSearch(q, mi, md, std::size_t(k), params);
  Neighbours n;
  const float inf = std::numeric_limits<float>::infinity();
  n.index.assign(q.rows, -1);
  n.d1.assign(q.rows, inf);
  n.d2.assign(q.rows, inf);
  auto to_distance = [squared](R r) { return squared ? std::sqrt(float(r)) : float(r); };
  for (std::size_t i = 0; i < q.rows; ++i) {
    if (ind[i * std::size_t(k)] != kNone) {
      n.index[i] = int(ind[i * std::size_t(k)]);
      n.d1[i] = to_distance(dist[i * std::size_t(k)]);
    }
    if (k > 1 && ind[i * std::size_t(k) + 1] != kNone) n.d2[i] = to_distance(dist[i * std::size_t(k) + 1]);
  }
  return n;
}

/// Binary descriptors as rows of Byte padded with zeros to a multiple of 8 bytes.
std::vector<Byte> pad_binary(const Descriptors& d, std::size_t& stride) {
  stride = (std::size_t(d.cols) + 7u) / 8u * 8u;
  std::vector<Byte> out(std::size_t(d.rows) * stride, Byte{0});
  for (int i = 0; i < d.rows; ++i)
    std::memcpy(out.data() + std::size_t(i) * stride, d.binary_row(i), std::size_t(d.cols));
  return out;
}

class LshIndex final : public Index {
 public:
  LshIndex(const Descriptors& d, std::size_t frame_index, const FlannSettings& s)
      : Index(d, frame_index), original_(d.bytes.begin(), d.bytes.begin() + std::ptrdiff_t(d.rows) * d.cols) {
    data_ = pad_binary(d, stride_);
    const flann::Matrix<Byte> m(data_.data(), std::size_t(d.rows), stride_);
    index_ = std::make_unique<flann::LshIndex<HammingBytes>>(
        m, flann::LshIndexParams(unsigned(s.lsh_tables), unsigned(s.lsh_key_size), unsigned(s.lsh_multi_probe)));
    BuildScope scope(s.seed, unsigned(d.cols) * 8u);
    index_->buildIndex();
  }
  Neighbours query(const Descriptors& rows, int k) const override {
    std::size_t stride = 0;
    std::vector<Byte> q = pad_binary(rows, stride);
    return collect<flann::LshIndex<HammingBytes>, HammingBytes>(
        *index_, flann::Matrix<Byte>(q.data(), std::size_t(rows.rows), stride), k, false, flann::SearchParams());
  }

 private:
  bool same_data(const Descriptors& d) const override {
    return original_.empty() || std::memcmp(original_.data(), d.bytes.data(), original_.size()) == 0;
  }
  std::vector<std::uint8_t> original_;
  std::vector<Byte> data_;
  std::size_t stride_ = 0;
  std::unique_ptr<flann::LshIndex<HammingBytes>> index_;
};

class KdIndex final : public Index {
 public:
  KdIndex(const Descriptors& d, std::size_t frame_index, const FlannSettings& s)
      : Index(d, frame_index),
        data_(d.floats.begin(), d.floats.begin() + std::ptrdiff_t(d.rows) * d.cols),
        checks_(s.kd_checks) {
    const flann::Matrix<float> m(data_.data(), std::size_t(d.rows), std::size_t(d.cols));
    index_ = std::make_unique<flann::KDTreeIndex<SeededL2>>(m, flann::KDTreeIndexParams(s.kd_trees));
    BuildScope scope(s.seed, 0);
    index_->buildIndex();
  }
  Neighbours query(const Descriptors& rows, int k) const override {
    // FLANN's Matrix takes a mutable pointer; the search only reads it.
    float* q = const_cast<float*>(rows.floats.data());
    return collect<flann::KDTreeIndex<SeededL2>, SeededL2>(
        *index_, flann::Matrix<float>(q, std::size_t(rows.rows), std::size_t(rows.cols)), k, true,
        flann::SearchParams(checks_));
  }

 private:
  bool same_data(const Descriptors& d) const override {
    return data_.empty() || std::memcmp(data_.data(), d.floats.data(), data_.size() * sizeof(float)) == 0;
  }
  std::vector<float> data_;
  int checks_;
  std::unique_ptr<flann::KDTreeIndex<SeededL2>> index_;
};

std::unique_ptr<Index> make_index(const FrameFeatures& f, const FlannSettings& s) {
  if (f.descriptors.kind == Descriptors::Kind::kBinary)
    return std::make_unique<LshIndex>(f.descriptors, f.frame_index, s);
  return std::make_unique<KdIndex>(f.descriptors, f.frame_index, s);
}

void check_settings(const FlannSettings& s) {
  detail::check_matcher_settings(s.matching);
  if (s.lsh_tables < 1) throw InvalidArgument("FlannSettings: lsh_tables must be >= 1");
  if (s.lsh_key_size < 1 || s.lsh_key_size > 24)
    throw InvalidArgument("FlannSettings: lsh_key_size must be in [1, 24]");
  if (s.lsh_multi_probe < 0 || s.lsh_multi_probe > 4)
    throw InvalidArgument("FlannSettings: lsh_multi_probe must be in [0, 4]");
  if (s.kd_trees < 1) throw InvalidArgument("FlannSettings: kd_trees must be >= 1");
  if (s.kd_checks < 1) throw InvalidArgument("FlannSettings: kd_checks must be >= 1");
}

}  // namespace

struct FlannMatcher::Impl {
  FlannSettings settings;
  std::mutex mutex;
  std::unique_ptr<Index> origin_index;  // the last origin's index, reused while it stays the origin
};

FlannMatcher::FlannMatcher(FlannSettings settings) : impl_(std::make_unique<Impl>()) {
  check_settings(settings);
  impl_->settings = settings;
}
FlannMatcher::~FlannMatcher() = default;
FlannMatcher::FlannMatcher(FlannMatcher&&) noexcept = default;
FlannMatcher& FlannMatcher::operator=(FlannMatcher&&) noexcept = default;
FlannMatcher::FlannMatcher(const FlannMatcher& other) : FlannMatcher(other.settings()) {}
FlannMatcher& FlannMatcher::operator=(const FlannMatcher& other) {
  if (this != &other) *this = FlannMatcher(other.settings());
  return *this;
}

const FlannSettings& FlannMatcher::settings() const noexcept { return impl_->settings; }

std::vector<Match> FlannMatcher::match(const FrameFeatures& origin, const FrameFeatures& candidate) const {
  const FlannSettings& s = impl_->settings;
  const MatcherSettings& ms = s.matching;
  const Descriptors& od = origin.descriptors;
  const Descriptors& cd = candidate.descriptors;
  detail::check_descriptor_pair(od, cd);
  std::vector<Match> out;
  // An index needs two rows for the ratio test to mean anything; FLANN also rejects empty sets.
  if (od.rows == 0 || cd.rows == 0) return out;

  const bool forward = !s.cache_origin_index || ms.mutual;  // origin rows -> candidate index
  const bool reverse = s.cache_origin_index || ms.mutual;   // candidate rows -> origin index
  Neighbours fwd, rev;
  if (forward) fwd = make_index(candidate, s)->query(od, 2);
  if (reverse) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (!impl_->origin_index || !impl_->origin_index->built_on(od, origin.frame_index))
      impl_->origin_index = make_index(origin, s);
    rev = impl_->origin_index->query(cd, ms.mutual ? 1 : 2);
  }

  if (forward) {
    for (int i = 0; i < od.rows; ++i) {
      const int j = fwd.index[std::size_t(i)];
      const float d = fwd.d1[std::size_t(i)];
      if (j < 0 || !(d <= ms.max_distance)) continue;
      if (!passes_ratio_test(d, fwd.d2[std::size_t(i)], ms.ratio)) continue;
      if (ms.mutual && rev.index[std::size_t(j)] != i) continue;
      out.push_back({i, j, d});
    }
    return out;
  }
  for (int j = 0; j < cd.rows; ++j) {
    const int i = rev.index[std::size_t(j)];
    const float d = rev.d1[std::size_t(j)];
    if (i < 0 || !(d <= ms.max_distance)) continue;
    if (!passes_ratio_test(d, rev.d2[std::size_t(j)], ms.ratio)) continue;
    out.push_back({i, j, d});
  }
  std::sort(out.begin(), out.end(), [](const Match& a, const Match& b) {
    return a.query < b.query || (a.query == b.query && a.train < b.train);
  });
  return out;
}

}  // namespace ifs
