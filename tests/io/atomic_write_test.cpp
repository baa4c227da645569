// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// write_then_rename (io/atomic_write.hpp): FILE is never seen half-written.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include <ifs/core/error.hpp>
#include <ifs/io/atomic_write.hpp>

#include "test_data.hpp"
#include "test_util.hpp"

namespace ifs {
namespace {

using test::slurp;

namespace fs = std::filesystem;


TEST(WriteThenRename, TheFileAppearsWholeAndThePartialGoes) {
  const fs::path dir = test::scratch("atomic_write");
  const fs::path file = dir / "out.txt";
  std::ofstream(file) << "an earlier run\n";
  write_then_rename(file, [&](const std::string& path) {
    EXPECT_EQ(path, file.string() + ".partial");
    EXPECT_EQ(slurp(file), "an earlier run\n") << "FILE is untouched until the new one is complete";
    std::ofstream(path) << "new\n";
  });
  EXPECT_EQ(slurp(file), "new\n");
  EXPECT_FALSE(fs::exists(file.string() + ".partial"));
}

TEST(WriteThenRename, AFailedWriteLeavesTheOldFileAndNoPartialAndNamesTheFile) {
  const fs::path dir = test::scratch("atomic_write_fail");
  const fs::path file = dir / "out.txt";
  std::ofstream(file) << "old\n";
  try {
    write_then_rename(file, [&](const std::string& path) {
      std::ofstream(path) << "half";
      throw OutputError(path, "write failed");
    });
    FAIL() << "no exception";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), file.string()) << "the file the user knows, not its .partial";
    EXPECT_EQ(e.message(), "write failed");
  }
  EXPECT_EQ(slurp(file), "old\n");
  EXPECT_FALSE(fs::exists(file.string() + ".partial"));
  EXPECT_THROW(write_then_rename(file, [](const std::string& path) {
                 std::ofstream(path) << "x";
                 throw std::runtime_error("other");
               }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(file.string() + ".partial"));
}

TEST(WriteThenRename, ASymlinkIsWrittenThroughNotReplaced) {
  const fs::path dir = test::scratch("atomic_write_link");
  std::ofstream(dir / "target.txt") << "old\n";
  fs::create_symlink("target.txt", dir / "link.txt");
  write_then_rename(dir / "link.txt", [&](const std::string& path) {
    EXPECT_EQ(path, (dir / "link.txt").string());
    std::ofstream(path) << "through\n";
  });
  EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
  EXPECT_EQ(slurp(dir / "target.txt"), "through\n");
}

}  // namespace
}  // namespace ifs
