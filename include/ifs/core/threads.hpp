// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The one rule for a thread-count option: 0 means every core the hardware reports.
#pragma once

#include <algorithm>
#include <thread>

namespace ifs {

/// The threads to use for `requested`: itself when positive, else every hardware thread (at
/// least 1, where the hardware does not say).
inline unsigned resolve_threads(long long requested) noexcept {
  if (requested > 0) return unsigned(std::min<long long>(requested, 1 << 16));
  return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace ifs
