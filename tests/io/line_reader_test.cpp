// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// LineReader (blank and comment lines skipped, 1-based line numbers) and the keyframe list on it.
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <ifs/core/error.hpp>
#include <ifs/io/keyframe_list.hpp>
#include <ifs/io/line_reader.hpp>

#include "test_data.hpp"

namespace ifs {
namespace {

TEST(LineReaderIo, SkipsBlankAndCommentLinesAndNumbersTheRest) {
  std::istringstream in("a 1\n\n \t\r\n# comment\n  # indented comment\nb 2\r\n\n");
  LineReader lines(in);
  std::string line;
  ASSERT_TRUE(lines.next(line));
  EXPECT_EQ(line, "a 1");
  EXPECT_EQ(lines.line_number(), 1u);
  ASSERT_TRUE(lines.next(line));
  EXPECT_EQ(line, "b 2\r");  // the line as it is: field splitters drop the '\r'
  EXPECT_EQ(lines.line_number(), 6u);
  EXPECT_FALSE(lines.next(line));
  EXPECT_EQ(lines.line_number(), 7u);  // after the end: the stream's last line
}

TEST(LineReaderIo, KeepsCommentLinesWhenToldTo) {
  std::istringstream in("\n# one\nx\n");
  LineReader lines(in, LineReader::Comments::kKeep);
  std::string line;
  ASSERT_TRUE(lines.next(line));
  EXPECT_EQ(line, "# one");
  EXPECT_EQ(lines.line_number(), 2u);
  ASSERT_TRUE(lines.next(line));
  EXPECT_EQ(line, "x");
  EXPECT_EQ(lines.line_number(), 3u);
  EXPECT_FALSE(lines.next(line));
}

TEST(LineReaderIo, ClassifiesLines) {
  EXPECT_TRUE(is_blank_line(""));
  EXPECT_TRUE(is_blank_line(" \t\r"));
  EXPECT_FALSE(is_blank_line(" x"));
  EXPECT_TRUE(is_comment_line("#"));
  EXPECT_TRUE(is_comment_line(" \t# x"));
  EXPECT_FALSE(is_comment_line("x # y"));
  EXPECT_FALSE(is_comment_line("  "));
}

std::string write_list(const std::string& name, const std::string& text) {
  const auto p = test::scratch("keyframe_list") / name;
  std::ofstream(p) << text;
  return p.string();
}

TEST(KeyframeListIo, ReadsIndicesSkippingCommentsAndBlankLines) {
  const std::string p = write_list("good.txt", "# keyframes\n9\n\n0\n  5  \n5\n");
  EXPECT_EQ(read_keyframe_list(p), (std::set<std::size_t>{0, 5, 9}));
}

TEST(KeyframeListIo, BadInputNamesTheFileAndTheLine) {
  try {
    read_keyframe_list(write_list("bad.txt", "1\n# c\n3 x\n"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_EQ(e.message(), "expected one non-negative frame index per line, found '3 x'");
  }
  try {
    read_keyframe_list(write_list("negative.txt", "-2\n"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1u);
  }
  try {
    read_keyframe_list(write_list("empty.txt", "# nothing\n\n"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "keyframe list is empty");
    EXPECT_EQ(e.line(), 0u);
  }
  try {
    read_keyframe_list("/nonexistent/list.txt");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/list.txt: cannot open keyframe list");
  }
  try {
    read_keyframe_list("");
    FAIL() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "--selector manual needs --keyframes FILE (frame indices)");
  }
}

}  // namespace
}  // namespace ifs
