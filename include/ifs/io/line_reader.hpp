// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// LineReader: the content lines of a text file (blank and '#' comment lines skipped) with 1-based line
// numbers.
#pragma once

#include <cstddef>
#include <istream>
#include <string>

namespace ifs {

/// Whether a line holds nothing but spaces, tabs and '\r'.
inline bool is_blank_line(const std::string& line) {
  return line.find_first_not_of(" \t\r") == std::string::npos;
}

/// Whether a line is a comment: its first character that is not a space, tab or '\r' is '#'.
inline bool is_comment_line(const std::string& line) {
  const auto first = line.find_first_not_of(" \t\r");
  return first != std::string::npos && line[first] == '#';
}

/// Reads the content lines of a text stream: blank lines are skipped and, unless the reader is
/// told to keep them, so are comment lines. line_number() is the 1-based number of the last line
/// read from the stream (the one next() returned; after the end, the stream's last line), the
/// number InputError messages name.
class LineReader {
 public:
  enum class Comments { kSkip, kKeep };

  explicit LineReader(std::istream& in, Comments comments = Comments::kSkip) : in_(in), comments_(comments) {}

  /// The next content line into `line`; false at the end of the stream.
  bool next(std::string& line) {
    while (std::getline(in_, line)) {
      ++lineno_;
      if (is_blank_line(line) || (comments_ == Comments::kSkip && is_comment_line(line))) continue;
      return true;
    }
    return false;
  }

  std::size_t line_number() const noexcept { return lineno_; }

 private:
  std::istream& in_;
  Comments comments_;
  std::size_t lineno_ = 0;
};

}  // namespace ifs
