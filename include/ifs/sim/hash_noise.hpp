// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Deterministic hash-based noise for the synthetic hallway (no <random> distributions).
#pragma once

#include <cstdint>

namespace ifs::hallway {

/// splitmix64 finaliser: a good 64-bit mix of a counter.
inline std::uint64_t mix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
/// Uniform in [0, 1) from a hash.
inline double unit_from_hash(std::uint64_t h) noexcept { return double(h >> 11) * (1.0 / 9007199254740992.0); }
/// A near-Gaussian N(0, 1) draw from one hash: the sum of four 16-bit uniforms (Irwin-Hall),
/// centred and scaled to unit variance. Cheap and identical on every platform.
inline float gauss_from_hash(std::uint64_t h) noexcept {
  const float s = float(h & 0xFFFF) + float((h >> 16) & 0xFFFF) + float((h >> 32) & 0xFFFF) + float(h >> 48);
  return (s * (1.0f / 65536.0f) - 2.0f) * 1.7320508f;  // var of the sum of 4 U(0,1) = 1/3
}

}  // namespace ifs::hallway
