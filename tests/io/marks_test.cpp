// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Marks files: written and read back, and every malformed line named by file and line.
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/core/error.hpp>
#include <ifs/io/marks.hpp>

#include "test_data.hpp"

namespace ifs {
namespace {

TEST(Marks, WrittenAndReadBackInEveryLayout) {
  const std::vector<Mark> surveyed = {{0, 0.0, Eigen::Vector3d(0.0, -0.25, 0.75)},
                                      {120, 4.000033, Eigen::Vector3d(4.0, 0.031, 0.7512)}};
  std::stringstream text;
  write_marks(text, surveyed, "two marks\nframe_index timestamp x y z");
  EXPECT_EQ(text.str(),
            "# two marks\n# frame_index timestamp x y z\n0 0.000000 0.000000 -0.250000 0.750000\n"
            "120 4.000033 4.000000 0.031000 0.751200\n");
  const std::vector<Mark> back = read_marks(text, "m.txt");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].frame_index, 120u);
  EXPECT_DOUBLE_EQ(*back[1].timestamp_s, 4.000033);
  EXPECT_DOUBLE_EQ(back[1].position->z(), 0.7512);

  // A log from `ifs record --marks`: no positions.
  std::stringstream log;
  write_marks(log, {{7, 1700000000.25, std::nullopt}, {9, std::nullopt, std::nullopt}}, "logged");
  EXPECT_EQ(log.str(), "# logged\n7 1700000000.250000\n9 -\n");
  const std::vector<Mark> l = read_marks(log, "log.txt");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_DOUBLE_EQ(*l[0].timestamp_s, 1700000000.25);
  EXPECT_FALSE(l[0].position);
  EXPECT_FALSE(l[1].timestamp_s);

  // A waypoint file of before: frame_index x y z.
  std::stringstream old("# frame x y z\n30 0.3 1.0 0\n");
  const std::vector<Mark> w = read_marks(old, "wp.txt");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_FALSE(w[0].timestamp_s);
  EXPECT_DOUBLE_EQ(w[0].position->x(), 0.3);
}

// The InputError read_marks throws for `text`.
InputError error_of(const std::string& text) {
  std::stringstream in(text);
  try {
    read_marks(in, "marks.txt");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for '" << text << "'";
  return InputError("", "");
}

TEST(Marks, ErrorsNameTheFileAndTheLine) {
  struct Case {
    const char* text;
    std::size_t line;
    const char* says;
  };
  for (const Case& c : std::vector<Case>{{"# h\n1 0.1\n2 0.2 3\n", 3, "found 3 fields"},
                                         {"1 0.1\n2 0.2 0 0 0\n", 2, "5 fields where the lines before have 2"},
                                         {"\n-1 0.5\n", 2, "frame index '-1' is not a whole number"},
                                         {"2.5 0.5\n", 1, "frame index '2.5'"},
                                         {"3 zero 0 0 0\n", 1, "field 2 is not a number: 'zero'"},
                                         {"3 - 0 nan 0\n", 1, "field 4 is not a number: 'nan'"},
                                         {"3 - 0 0\n", 1, "field 2 is not a number: '-'"}}) {
    const InputError e = error_of(c.text);
    EXPECT_EQ(e.path(), "marks.txt") << c.text;
    EXPECT_EQ(e.line(), c.line) << c.text;
    EXPECT_NE(e.message().find(c.says), std::string::npos) << c.text << ": " << e.what();
  }
  const InputError empty = error_of("# only a comment\n\n");
  EXPECT_NE(empty.message().find("no marks"), std::string::npos);
  EXPECT_THROW(read_marks((test::scratch("marks") / "missing.txt").string()), InputError);
}

}  // namespace
}  // namespace ifs
