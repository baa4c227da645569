// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Exact (brute-force) descriptor matching of an origin frame against a candidate frame:
// Hamming distance for binary descriptors, L2 for float descriptors, Lowe's ratio test on the
// two nearest candidates, optional mutual (cross) check and distance cap. Header only: std and,
// on x86-64, the compiler's <immintrin.h> for the AVX-512 kernel chosen at run time.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#include <immintrin.h>
#endif

#include <ifs/core/cpu_features.hpp>
#include <ifs/core/error.hpp>
#include <ifs/core/features.hpp>

namespace ifs {

/// What makes a descriptor pair a match; shared by all matchers.
struct MatcherSettings {
  /// Lowe's ratio test: origin row i matches its nearest candidate row only when the nearest
  /// distance is strictly below `ratio` times the second-nearest one. Must be > 0; a ratio
  /// >= 1 turns the test off. With a single candidate row the test passes.
  float ratio = 0.8f;
  /// Also require the origin row to be the nearest origin row of its candidate row (ties:
  /// lower index), so that every candidate row is matched at most once.
  bool mutual = false;
  /// Matches farther than this are dropped (Hamming bits, or L2 in descriptor units). >= 0.
  float max_distance = std::numeric_limits<float>::infinity();
};

namespace detail {

// The kernels are inlined into per-instruction-set entry points (see the dispatch below).
#if defined(__GNUC__) || defined(__clang__)
#define IFS_DETAIL_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define IFS_DETAIL_ALWAYS_INLINE inline
#endif

inline void check_matcher_settings(const MatcherSettings& s) {
  if (!(s.ratio > 0.0f)) throw InvalidArgument("MatcherSettings: ratio must be > 0");
  if (!(s.max_distance >= 0.0f)) throw InvalidArgument("MatcherSettings: max_distance must be >= 0");
}

/// Checks that two descriptor sets can be compared: same kind, same width, consistent sizes.
inline void check_descriptor_pair(const Descriptors& a, const Descriptors& b) {
  auto consistent = [](const Descriptors& d) {
    if (d.rows < 0 || d.cols < 0) return false;
    const std::size_t n = std::size_t(d.rows) * std::size_t(d.cols);
    return d.kind == Descriptors::Kind::kBinary ? d.bytes.size() >= n : d.floats.size() >= n;
  };
  if (a.kind != b.kind)
    throw InvalidArgument("descriptor matching: binary and float descriptors cannot be compared");
  if (!consistent(a) || !consistent(b))
    throw InvalidArgument("descriptor matching: descriptor storage smaller than rows x cols");
  if (a.rows > 0 && b.rows > 0 && a.cols != b.cols)
    throw InvalidArgument("descriptor matching: descriptor widths differ (" + std::to_string(a.cols) +
                          " vs " + std::to_string(b.cols) + ")");
}

IFS_DETAIL_ALWAYS_INLINE int popcount64(std::uint64_t x) noexcept {
#if defined(__GNUC__) || defined(__clang__)
  return __builtin_popcountll(x);
#else
  x = x - ((x >> 1) & 0x5555555555555555ULL);
  x = (x & 0x3333333333333333ULL) + ((x >> 2) & 0x3333333333333333ULL);
  x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0FULL;
  return int((x * 0x0101010101010101ULL) >> 56);
#endif
}

/// Binary descriptors repacked as zero-padded 64-bit words, `words` per row.
struct PackedBits {
  std::vector<std::uint64_t> data;
  int rows = 0;
  int words = 0;
  const std::uint64_t* row(int i) const noexcept { return data.data() + std::size_t(i) * words; }
};

inline PackedBits pack_bits(const Descriptors& d) {
  PackedBits p;
  p.rows = d.rows;
  p.words = (d.cols + 7) / 8;
  p.data.assign(std::size_t(p.rows) * std::size_t(p.words), 0);
  for (int i = 0; i < d.rows; ++i)
    if (d.cols > 0) std::memcpy(p.data.data() + std::size_t(i) * p.words, d.binary_row(i), std::size_t(d.cols));
  return p;
}

/// Nearest and second-nearest candidate of one origin row, and (for the mutual check) the
/// nearest origin row of every candidate row. Distances are Hamming bits or squared L2.
struct Scan {
  std::vector<float> best, second;  // per origin row
  std::vector<int> best_index;      // per origin row; -1 when there is no candidate
  std::vector<float> col_best;      // per candidate row
  std::vector<int> col_best_index;  // per candidate row
  std::vector<int> col_bits;        // per candidate row: the binary scan's col_best, in bits
  void resize(int n_origin, int n_cand) {
    const float inf = std::numeric_limits<float>::infinity();
    best.assign(std::size_t(n_origin), inf);
    second.assign(std::size_t(n_origin), inf);
    best_index.assign(std::size_t(n_origin), -1);
    col_best.assign(std::size_t(n_cand), inf);
    col_best_index.assign(std::size_t(n_cand), -1);
    col_bits.assign(std::size_t(n_cand), std::numeric_limits<int>::max());
  }
};

// The binary scan with and without the POPCNT instruction: x86-64's baseline has none, and
// the library call that replaces it is about 10x slower. Chosen once at run time.
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__) && !defined(__POPCNT__)
#define IFS_DETAIL_POPCNT_DISPATCH 1
#endif

/// Hamming distance of two packed rows; `W` words, or `w` words when W == 0.
template <int W>
IFS_DETAIL_ALWAYS_INLINE int hamming_words(const std::uint64_t* x, const std::uint64_t* y, int w) noexcept {
  int d = 0;
  if constexpr (W > 0) {
    for (int k = 0; k < W; ++k) d += popcount64(x[k] ^ y[k]);
  } else {
    for (int k = 0; k < w; ++k) d += popcount64(x[k] ^ y[k]);
  }
  return d;
}

/// Origin rows i0 .. i0+R-1 against all candidate rows: R rows per pass over the candidates,
/// so that each candidate row is loaded once per R origin rows.
template <int R, int W, bool Cols>
IFS_DETAIL_ALWAYS_INLINE void scan_binary_block(const PackedBits& a, const PackedBits& b, int i0, Scan& s) noexcept {
  constexpr int kMax = std::numeric_limits<int>::max();
  int b1[R], b2[R], bi[R];
  for (int r = 0; r < R; ++r) {
    b1[r] = b2[r] = kMax;
    bi[r] = -1;
  }
  const int w = a.words;
  for (int j = 0; j < b.rows; ++j) {
    const std::uint64_t* y = b.row(j);
    for (int r = 0; r < R; ++r) {  // increasing origin row: ties in col_best keep the lower one
      const int d = hamming_words<W>(a.row(i0 + r), y, w);
      if (d < b2[r]) {
        if (d < b1[r]) {
          b2[r] = b1[r];
          b1[r] = d;
          bi[r] = j;
        } else {
          b2[r] = d;
        }
      }
      if (Cols && d < s.col_bits[std::size_t(j)]) {
        s.col_bits[std::size_t(j)] = d;
        s.col_best_index[std::size_t(j)] = i0 + r;
      }
    }
  }
  for (int r = 0; r < R; ++r) {
    const std::size_t i = std::size_t(i0 + r);
    s.best_index[i] = bi[r];
    if (bi[r] >= 0) s.best[i] = float(b1[r]);
    if (b2[r] != kMax) s.second[i] = float(b2[r]);
  }
}

template <int W, bool Cols>
IFS_DETAIL_ALWAYS_INLINE void scan_binary_rows(const PackedBits& a, const PackedBits& b, Scan& s) noexcept {
  int i = 0;
  for (; i + 4 <= a.rows; i += 4) scan_binary_block<4, W, Cols>(a, b, i, s);
  for (; i < a.rows; ++i) scan_binary_block<1, W, Cols>(a, b, i, s);
}

template <bool Cols>
IFS_DETAIL_ALWAYS_INLINE void scan_binary_widths(const PackedBits& a, const PackedBits& b, Scan& s) noexcept {
  if (a.words == 4)
    scan_binary_rows<4, Cols>(a, b, s);
  else if (a.words == 8)
    scan_binary_rows<8, Cols>(a, b, s);
  else
    scan_binary_rows<0, Cols>(a, b, s);
}

/// The whole origin x candidate scan; ORB (4 words) and BRISK / AKAZE (8 words) unrolled, the
/// column minima (for the mutual check) only when asked for.
IFS_DETAIL_ALWAYS_INLINE void scan_binary_kernel(const PackedBits& a, const PackedBits& b, bool cols,
                                                 Scan& s) noexcept {
  if (cols)
    scan_binary_widths<true>(a, b, s);
  else
    scan_binary_widths<false>(a, b, s);
}

inline void scan_binary_generic(const PackedBits& a, const PackedBits& b, bool cols, Scan& s) noexcept {
  scan_binary_kernel(a, b, cols, s);
}

#ifdef IFS_DETAIL_POPCNT_DISPATCH
__attribute__((target("popcnt"))) inline void scan_binary_popcnt(const PackedBits& a, const PackedBits& b,
                                                                  bool cols, Scan& s) noexcept {
  scan_binary_kernel(a, b, cols, s);
}
#endif

// 256-bit descriptors (ORB, the default) with AVX-512's VPOPCNTQ where the CPU has it: eight
// candidate rows against four origin rows at a time (each block of candidates loaded once for
// the four), the nearest two kept per lane without branches. The distances are the same
// integers and the lanes merge into the scalar scan's nearest, second and index (ties: the
// lower index), and each candidate takes the origin rows in increasing index, so the result is
// the scalar scan's, bit for bit.
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define IFS_DETAIL_AVX512_DISPATCH 1

/// Candidate rows of 32 bytes (4 words) in blocks of 8, word-major within a block (block q,
/// word k, lane l at (q * 4 + k) * 8 + l); the lanes past the last row are zero.
struct PackedBlocks4 {
  std::vector<std::uint64_t> data;
  int blocks = 0;
};

inline PackedBlocks4 pack_blocks4(const Descriptors& d) {
  PackedBlocks4 p;
  p.blocks = (d.rows + 7) / 8;
  p.data.assign(std::size_t(p.blocks) * 32, 0);
  for (int j = 0; j < d.rows; ++j)
    for (int k = 0; k < 4; ++k)
      std::memcpy(&p.data[(std::size_t(j / 8) * 4 + std::size_t(k)) * 8 + std::size_t(j % 8)], d.binary_row(j) + 8 * k, 8);
  return p;
}

/// Origin rows i0 .. i0+R-1 against every candidate block: each block's words are loaded once
/// for the R rows. Each lane keeps the nearest and second-nearest distance of its own
/// candidates (l, l + 8, ...) and the block of its nearest, without branches; the lanes are
/// merged at the end: the nearest is the smallest lane minimum, on ties the lowest candidate
/// index, and the second-nearest the smallest of the other lanes' minima and that lane's
/// second: the two smallest of all distances, as the scalar scan keeps them.
template <int R>
__attribute__((target("avx512f,avx512vpopcntdq"))) IFS_DETAIL_ALWAYS_INLINE void scan_rows_avx512_w4(
    const PackedBits& a, const PackedBlocks4& blk, int i0, __mmask8 tail, long long* col_bits, long long* col_index,
    Scan& s) {
  constexpr int kMax = std::numeric_limits<int>::max();
  const int nb = blk.blocks;
  __m512i x[R][4], b1[R], b2[R], bq[R], row[R];
  for (int r = 0; r < R; ++r) {
    const std::uint64_t* w = a.row(i0 + r);
    for (int k = 0; k < 4; ++k) x[r][k] = _mm512_set1_epi64((long long)w[k]);
    b1[r] = b2[r] = _mm512_set1_epi64(kMax);
    bq[r] = _mm512_setzero_si512();
    row[r] = _mm512_set1_epi64(i0 + r);
  }
  for (int q = 0; q < nb; ++q) {
    const std::uint64_t* y = blk.data.data() + std::size_t(q) * 32;
    const __m512i y0 = _mm512_loadu_si512(y), y1 = _mm512_loadu_si512(y + 8);
    const __m512i y2 = _mm512_loadu_si512(y + 16), y3 = _mm512_loadu_si512(y + 24);
    const __m512i qv = _mm512_set1_epi64(q);
    const __mmask8 valid = q + 1 == nb ? tail : __mmask8(0xFF);
    for (int r = 0; r < R; ++r) {  // increasing origin row: ties in the column minima keep the lower one
      __m512i d = _mm512_popcnt_epi64(_mm512_xor_si512(x[r][0], y0));
      d = _mm512_add_epi64(d, _mm512_popcnt_epi64(_mm512_xor_si512(x[r][1], y1)));
      d = _mm512_add_epi64(d, _mm512_popcnt_epi64(_mm512_xor_si512(x[r][2], y2)));
      d = _mm512_add_epi64(d, _mm512_popcnt_epi64(_mm512_xor_si512(x[r][3], y3)));
      // A strictly nearer candidate takes the lead (the earlier one stays on ties) and the old
      // lead becomes the second; else it may become the second.
      const __mmask8 nearer = _mm512_mask_cmplt_epi64_mask(valid, d, b1[r]);
      b2[r] = _mm512_mask_mov_epi64(_mm512_mask_min_epi64(b2[r], valid, b2[r], d), nearer, b1[r]);
      b1[r] = _mm512_mask_mov_epi64(b1[r], nearer, d);
      bq[r] = _mm512_mask_mov_epi64(bq[r], nearer, qv);
      if (col_bits) {
        long long* cb = col_bits + std::size_t(q) * 8;
        const __mmask8 mc = _mm512_mask_cmplt_epi64_mask(valid, d, _mm512_loadu_si512(cb));
        _mm512_mask_storeu_epi64(cb, mc, d);
        _mm512_mask_storeu_epi64(col_index + std::size_t(q) * 8, mc, row[r]);
      }
    }
  }
  alignas(64) long long v1[8], v2[8], vq[8];
  for (int r = 0; r < R; ++r) {
    _mm512_store_si512(v1, b1[r]);
    _mm512_store_si512(v2, b2[r]);
    _mm512_store_si512(vq, bq[r]);
    int lead = -1;
    long long best = kMax, best_index = 0;
    for (int l = 0; l < 8; ++l) {
      const long long index = vq[l] * 8 + l;
      if (v1[l] < best || (v1[l] == best && v1[l] != kMax && index < best_index)) lead = l, best = v1[l], best_index = index;
    }
    long long second = kMax;
    for (int l = 0; l < 8; ++l) second = std::min(second, l == lead ? v2[l] : v1[l]);
    const std::size_t i = std::size_t(i0 + r);
    s.best_index[i] = lead < 0 ? -1 : int(best_index);
    if (lead >= 0) s.best[i] = float(best);
    if (second != kMax) s.second[i] = float(second);
  }
}

__attribute__((target("avx512f,avx512vpopcntdq"))) inline void scan_binary_avx512_w4(const PackedBits& a,
                                                                                      const Descriptors& b, bool cols,
                                                                                      Scan& s) {
  const PackedBlocks4 blk = pack_blocks4(b);
  constexpr int kMax = std::numeric_limits<int>::max();
  const __mmask8 tail = __mmask8(b.rows % 8 == 0 ? 0xFF : (1u << (b.rows % 8)) - 1u);
  std::vector<long long> col_bits, col_index;
  if (cols) {
    col_bits.assign(std::size_t(blk.blocks) * 8, kMax);
    col_index.assign(std::size_t(blk.blocks) * 8, -1);
  }
  long long* cb = cols ? col_bits.data() : nullptr;
  long long* ci = cols ? col_index.data() : nullptr;
  int i = 0;
  for (; i + 4 <= a.rows; i += 4) scan_rows_avx512_w4<4>(a, blk, i, tail, cb, ci, s);
  for (; i + 2 <= a.rows; i += 2) scan_rows_avx512_w4<2>(a, blk, i, tail, cb, ci, s);
  for (; i < a.rows; ++i) scan_rows_avx512_w4<1>(a, blk, i, tail, cb, ci, s);
  if (cols)
    for (int j = 0; j < b.rows; ++j) {
      s.col_bits[std::size_t(j)] = int(col_bits[std::size_t(j)]);
      s.col_best_index[std::size_t(j)] = int(col_index[std::size_t(j)]);
    }
}
#endif

/// Which binary scan runs: the AVX-512 one for 4-word rows where the CPU has it, the POPCNT
/// one where it has that, else the portable one. kAuto picks the first available.
enum class BinaryKernel { kAuto, kGeneric, kPopcnt, kAvx512 };

/// Whether this CPU (and build) can run `k`.
inline bool binary_kernel_available(BinaryKernel k) noexcept {
  switch (k) {
    case BinaryKernel::kAuto:
    case BinaryKernel::kGeneric:
      return true;
    case BinaryKernel::kPopcnt:
#ifdef IFS_DETAIL_POPCNT_DISPATCH
      return cpu_has_popcnt();
#elif defined(__POPCNT__)
      return true;
#else
      return false;
#endif
    case BinaryKernel::kAvx512:
#ifdef IFS_DETAIL_AVX512_DISPATCH
      return cpu_has_avx512_popcnt();
#else
      return false;
#endif
  }
  return false;
}

/// The scan with a chosen kernel (tests compare them); `k` must be available, and kAvx512
/// applies to 4-word rows only (other widths take the next kernel down).
inline void scan_binary(const Descriptors& a, const Descriptors& b, bool cols, Scan& s,
                        BinaryKernel k = BinaryKernel::kAuto) {
  const PackedBits pa = pack_bits(a);
#ifdef IFS_DETAIL_AVX512_DISPATCH
  if ((k == BinaryKernel::kAuto || k == BinaryKernel::kAvx512) && a.cols == 32 && cpu_has_avx512_popcnt())
    return scan_binary_avx512_w4(pa, b, cols, s);  // the candidates go straight into blocks
#endif
  const PackedBits pb = pack_bits(b);
#ifdef IFS_DETAIL_POPCNT_DISPATCH
  if (k != BinaryKernel::kGeneric && cpu_has_popcnt()) return scan_binary_popcnt(pa, pb, cols, s);
#endif
  scan_binary_generic(pa, pb, cols, s);
}

/// Squared L2 distance with independent partial sums (so that the compiler can vectorize it;
/// the summation order, hence the result, is the same whatever the vector width).
IFS_DETAIL_ALWAYS_INLINE float l2_squared(const float* x, const float* y, int n) noexcept {
  float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int k = 0;
  for (; k + 8 <= n; k += 8)
    for (int l = 0; l < 8; ++l) {
      const float d = x[k + l] - y[k + l];
      acc[l] += d * d;
    }
  float sum = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
  for (; k < n; ++k) {
    const float d = x[k] - y[k];
    sum += d * d;
  }
  return sum;
}

template <bool Cols>
IFS_DETAIL_ALWAYS_INLINE void scan_float_impl(const Descriptors& a, const Descriptors& b, Scan& s) noexcept {
  const float inf = std::numeric_limits<float>::infinity();
  for (int i = 0; i < a.rows; ++i) {
    const float* x = a.float_row(i);
    float b1 = inf, b2 = inf;
    int bi = -1;
    for (int j = 0; j < b.rows; ++j) {
      const float d = l2_squared(x, b.float_row(j), a.cols);
      if (d < b1 || bi < 0) {
        b2 = b1;
        b1 = d;
        bi = j;
      } else if (d < b2) {
        b2 = d;
      }
      if (Cols && (d < s.col_best[std::size_t(j)] || s.col_best_index[std::size_t(j)] < 0)) {
        s.col_best[std::size_t(j)] = d;
        s.col_best_index[std::size_t(j)] = i;
      }
    }
    s.best_index[std::size_t(i)] = bi;
    s.best[std::size_t(i)] = b1;
    s.second[std::size_t(i)] = b2;
  }
}

inline void scan_float_generic(const Descriptors& a, const Descriptors& b, bool cols, Scan& s) noexcept {
  if (cols)
    scan_float_impl<true>(a, b, s);
  else
    scan_float_impl<false>(a, b, s);
}

// The float scan with 8-wide AVX2 vectors where the CPU has them (no FMA: the same roundings,
// hence the same matches, as the baseline SSE2 code).
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__) && !defined(__AVX2__)
#define IFS_DETAIL_AVX2_DISPATCH 1
__attribute__((target("avx2"))) inline void scan_float_avx2(const Descriptors& a, const Descriptors& b, bool cols,
                                                           Scan& s) noexcept {
  if (cols)
    scan_float_impl<true>(a, b, s);
  else
    scan_float_impl<false>(a, b, s);
}
#endif

inline void scan_float(const Descriptors& a, const Descriptors& b, bool cols, Scan& s) noexcept {
#ifdef IFS_DETAIL_AVX2_DISPATCH
  if (cpu_has_avx2()) return scan_float_avx2(a, b, cols, s);
#endif
  scan_float_generic(a, b, cols, s);
}

}  // namespace detail

/// Lowe's ratio test on two distances: true when `best` < ratio * `second` (a ratio >= 1
/// always passes; an infinite `second` passes).
inline bool passes_ratio_test(float best, float second, float ratio) noexcept {
  return ratio >= 1.0f || second == std::numeric_limits<float>::infinity() || best < ratio * second;
}

/// Exact matching by exhaustive search: every origin row against every candidate row.
/// Binary descriptors: Hamming distance on 64-bit words (AVX-512 VPOPCNTQ for 256-bit rows, else
/// POPCNT, where the CPU has them; the same matches whichever runs); float
/// descriptors: L2 distance. For each origin row, the two nearest candidate rows (ties: lower
/// index) decide the ratio test. Deterministic. Cost: origin rows x candidate rows distances.
class BruteForceMatcher {
 public:
  MatcherSettings settings;
  static constexpr bool matches_concurrently = true;  ///< match() keeps no state

  BruteForceMatcher() = default;
  explicit BruteForceMatcher(MatcherSettings s) : settings(s) {}

  /// Matches of origin rows to candidate rows, ordered by origin row (`Match::query`); each
  /// origin row appears at most once. Throws InvalidArgument when one set is binary and the
  /// other float, the widths differ, or the settings are out of their domain.
  std::vector<Match> match(const FrameFeatures& origin, const FrameFeatures& candidate) const {
    return match(origin.descriptors, candidate.descriptors);
  }

  /// The same on bare descriptor sets.
  std::vector<Match> match(const Descriptors& origin, const Descriptors& candidate) const {
    detail::check_matcher_settings(settings);
    detail::check_descriptor_pair(origin, candidate);
    std::vector<Match> out;
    if (origin.rows == 0 || candidate.rows == 0) return out;
    const bool binary = origin.kind == Descriptors::Kind::kBinary;
    detail::Scan s;
    s.resize(origin.rows, candidate.rows);
    if (binary)
      detail::scan_binary(origin, candidate, settings.mutual, s);
    else
      detail::scan_float(origin, candidate, settings.mutual, s);
    // Squared L2 distances: compare squares with the squared ratio and cap.
    const float ratio = binary || settings.ratio >= 1.0f ? settings.ratio : settings.ratio * settings.ratio;
    const float cap = binary ? settings.max_distance : settings.max_distance * settings.max_distance;
    out.reserve(std::size_t(origin.rows));
    for (int i = 0; i < origin.rows; ++i) {
      const int j = s.best_index[std::size_t(i)];
      const float d = s.best[std::size_t(i)];
      if (j < 0 || !(d <= cap)) continue;
      if (!passes_ratio_test(d, s.second[std::size_t(i)], ratio)) continue;
      if (settings.mutual && s.col_best_index[std::size_t(j)] != i) continue;
      out.push_back({i, j, binary ? d : std::sqrt(d)});
    }
    return out;
  }
};

}  // namespace ifs

#undef IFS_DETAIL_ALWAYS_INLINE
#undef IFS_DETAIL_POPCNT_DISPATCH
#undef IFS_DETAIL_AVX2_DISPATCH
#undef IFS_DETAIL_AVX512_DISPATCH
