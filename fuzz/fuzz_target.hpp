// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// What the fuzz targets share: the libFuzzer entry point each defines, and a scratch file for
// the parsers that read from a path (one per process, rewritten for every input).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include <ifs/core/error.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace ifs::fuzz {

/// `data` written to this process's scratch file with the suffix `ext` (".png", ".oni", ...);
/// its path. Aborts (a finding, not a pass) when the file cannot be written.
inline std::string as_file(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  static const std::string dir = [] {
    const char* t = std::getenv("TMPDIR");
    return std::string(t && *t ? t : "/tmp");
  }();
  const std::string path = dir + "/ifs-fuzz-" + std::to_string(::getpid()) + ext;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) std::abort();
  return path;
}

/// Runs `parse`: bad input must end in ifs's errors (InputError, InvalidArgument) or a
/// std::runtime_error naming the file; anything else escapes (and libFuzzer reports it).
template <class Parse>
int expect_clean(Parse&& parse) {
  try {
    parse();
  } catch (const InputError&) {
  } catch (const InvalidArgument&) {
  } catch (const std::runtime_error&) {  // OpenCV / OpenNI-side errors the sources rethrow with the file
  }
  return 0;
}

}  // namespace ifs::fuzz
