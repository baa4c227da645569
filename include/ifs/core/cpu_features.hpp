// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// What the CPU running the code supports, for the kernels that pick an instruction set at run
// time (descriptor matching, RANSAC's inlier count). x86-64 with GCC or Clang only: elsewhere
// the kernels are the portable ones and these functions do not exist.
#pragma once

namespace ifs::detail {

#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
/// Whether the CPU runs POPCNT, AVX2, AVX-512 with VPOPCNTQ (each asked once).
inline bool cpu_has_popcnt() noexcept {
  static const bool has = (__builtin_cpu_init(), __builtin_cpu_supports("popcnt") != 0);
  return has;
}
inline bool cpu_has_avx2() noexcept {
  static const bool has = (__builtin_cpu_init(), __builtin_cpu_supports("avx2") != 0);
  return has;
}
inline bool cpu_has_avx512_popcnt() noexcept {
  static const bool has = (__builtin_cpu_init(), __builtin_cpu_supports("avx512f") != 0 &&
                                                     __builtin_cpu_supports("avx512vpopcntdq") != 0);
  return has;
}
#endif

}  // namespace ifs::detail
