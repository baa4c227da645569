// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Output files that are never seen half-written: written to FILE.partial, renamed over FILE once
// complete (rename is atomic within a folder), the .partial removed when the write fails.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <string>
#include <system_error>
#include <utility>

#include <ifs/core/error.hpp>

namespace ifs {

/// Writes `file` by calling `write(path)` with the path to write to: "FILE.partial", then
/// renamed over FILE. An exception from `write` (or a failed rename) removes the .partial and
/// propagates; an OutputError about the .partial is rethrown naming FILE, the file the user
/// knows. Where FILE is a symlink, the write goes
/// through it (`write(FILE)`): the link says where the user wants the bytes (a pipe, another
/// disk), and renaming over it would replace the link instead.
template <class Write>
void write_then_rename(const std::filesystem::path& file, Write&& write) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(file, ec);
  if (fs::is_directory(st)) throw OutputError(file.string(), "is a folder, not a file");
  if (fs::is_symlink(st)) {
    std::forward<Write>(write)(file.string());
    return;
  }
  const fs::path partial = file.string() + ".partial";
  try {
    std::forward<Write>(write)(partial.string());
  } catch (const OutputError& e) {
    fs::remove(partial, ec);
    if (e.path() == partial.string()) throw OutputError(file.string(), e.message());
    throw;
  } catch (...) {
    fs::remove(partial, ec);
    throw;
  }
  fs::rename(partial, file, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw OutputError(file.string(), "cannot rename the finished " + partial.filename().string() + " into place: " +
                                         ec.message());
  }
}

/// Writes one text file through write_then_rename: opened, filled by `body`, flushed and
/// checked. A failure is an OutputError naming FILE.
inline void write_file(const std::filesystem::path& file, const std::function<void(std::ostream&)>& body) {
  write_then_rename(file, [&](const std::string& path) {
    std::ofstream out(path);
    if (!out) throw OutputError(file.string(), "cannot open for writing");
    body(out);
    out.flush();
    if (!out) throw OutputError(file.string(), "write failed");
  });
}

}  // namespace ifs
