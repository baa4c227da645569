// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Bringing OpenNI2 up once per process, quietly.
#include <mutex>
#include <stdexcept>
#include <string>

#include <OpenNI.h>

#include "oni_format.hpp"

namespace ifs::oni_detail {

std::string openni_error() {
  std::string s = openni::OpenNI::getExtendedError();
  std::string out;
  for (char c : s) {
    if (c == '\t') continue;
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  while (!out.empty() && out.front() == ' ') out.erase(out.begin());
  return out;
}

void ensure_openni() {
  // OpenNI2 counts initialize() calls; ifs holds one for the life of the process, so a caller
  // that initialises and shuts down OpenNI2 itself cannot pull it away from an open source.
  static std::once_flag once;
  static openni::Status status = openni::STATUS_ERROR;
  static std::string error;
  std::call_once(once, [] {
    openni::OpenNI::setLogConsoleOutput(false);
    openni::OpenNI::setLogFileOutput(false);
    status = openni::OpenNI::initialize();
    if (status != openni::STATUS_OK) error = openni_error();
    openni::OpenNI::setLogConsoleOutput(false);
    openni::OpenNI::setLogFileOutput(false);
  });
  if (status != openni::STATUS_OK)
    throw std::runtime_error("OpenNI2 failed to initialise" + (error.empty() ? std::string() : ": " + error));
}

}  // namespace ifs::oni_detail
