// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Where the tests find the real data: $IFS_DATA_DIR, else the configure-time IFS_DATA_DIR.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace ifs::test {

inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("IFS_DATA_DIR"); env && *env) return env;
  return IFS_TEST_DATA_DIR;
}

inline std::filesystem::path data(const std::string& rel) { return data_dir() / rel; }

/// A scratch folder for one test under the build tree, emptied first.
inline std::filesystem::path scratch(const std::string& name) {
  std::filesystem::path p = std::filesystem::path(IFS_TEST_BINARY_DIR) / "scratch" / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace ifs::test
