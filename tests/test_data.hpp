// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Where the tests find the real data: $IFS_DATA_DIR, else the configure-time IFS_DATA_DIR.
#pragma once

#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace ifs::test {

inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("IFS_DATA_DIR"); env && *env) return env;
  return IFS_TEST_DATA_DIR;
}

inline std::filesystem::path data(const std::string& rel) { return data_dir() / rel; }

/// The folder of the running test under the build tree: scratch/<suite.test>, or, outside a test
/// (a suite's SetUpTestSuite), scratch/<suite>-process-<pid>. ctest runs every test in its own
/// process and two at once, so a folder named only by the caller would be shared by two tests
/// of one fixture (or two tests that chose the same name): one empties it while the other writes.
inline std::filesystem::path test_folder() {
  std::string who;
  const ::testing::UnitTest* unit = ::testing::UnitTest::GetInstance();
  if (const ::testing::TestInfo* t = unit->current_test_info())
    who = std::string(t->test_suite_name()) + "." + t->name();
  else if (const ::testing::TestSuite* s = unit->current_test_suite())
    who = std::string(s->name()) + "-process-" + std::to_string(::getpid());
  else
    who = "process-" + std::to_string(::getpid());
  for (char& c : who)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-') c = '_';
  return std::filesystem::path(IFS_TEST_BINARY_DIR) / "scratch" / who;
}

/// A scratch folder `name` of the running test (see test_folder), emptied first.
inline std::filesystem::path scratch(const std::string& name) {
  std::filesystem::path p = test_folder() / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace ifs::test
