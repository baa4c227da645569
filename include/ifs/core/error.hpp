// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The exceptions ifs throws: InputError (bad data in a file), OutputError (a file that could not
// be written) and InvalidArgument.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace ifs {

/// Bad data read from a file: the message names the file (and the line when there is one).
/// what() reads "PATH:LINE: MESSAGE" or "PATH: MESSAGE".
class InputError : public std::runtime_error {
 public:
  InputError(std::string path, std::string message, std::size_t line = 0)
      : std::runtime_error(format(path, message, line)),
        path_(std::move(path)),
        message_(std::move(message)),
        line_(line) {}

  const std::string& path() const noexcept { return path_; }
  const std::string& message() const noexcept { return message_; }
  /// 1-based line number, 0 when the error is not tied to a line.
  std::size_t line() const noexcept { return line_; }

 private:
  static std::string format(const std::string& path, const std::string& message,
                            std::size_t line) {
    std::string s = path;
    if (line > 0) s += ":" + std::to_string(line);
    return s + ": " + message;
  }
  std::string path_;
  std::string message_;
  std::size_t line_;
};

/// A file or folder that could not be written (no space, no permission, a path that is not a
/// folder): what() reads "PATH: MESSAGE". Not InputError: nothing was wrong with the input (the
/// CLI exits 1 for it, 2 for bad input).
class OutputError : public std::runtime_error {
 public:
  OutputError(std::string path, std::string message)
      : std::runtime_error(path + ": " + message), path_(std::move(path)), message_(std::move(message)) {}
  const std::string& path() const noexcept { return path_; }
  const std::string& message() const noexcept { return message_; }

 private:
  std::string path_;
  std::string message_;
};

/// `text` as an error message quotes it: whole when short, else its first `max` characters and
/// its length (a corrupt file's 10 MB field is not echoed back).
inline std::string excerpt(const std::string& text, std::size_t max = 60) {
  if (text.size() <= max) return text;
  return text.substr(0, max) + "... (" + std::to_string(text.size()) + " characters)";
}

/// An argument outside its documented domain (a negative window, an empty list, ...).
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace ifs
