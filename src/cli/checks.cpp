// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "checks.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace ifs::cli {
namespace {

std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// The text as a finite double, or nothing (the message says why).
bool parse_finite(const std::string& text, double& v, std::string& why) {
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s, &end);
  if (end == s || *end != '\0') {
    why = "'" + text + "' is not a number";
    return false;
  }
  if (errno == ERANGE && std::isinf(v)) {
    why = "'" + text + "' is out of range";
    return false;
  }
  if (!std::isfinite(v)) {
    why = "'" + text + "' is not a finite number";
    return false;
  }
  return true;
}

CLI::Validator number_check(double lo, bool lo_open, double hi, const std::string& desc) {
  return CLI::Validator(
      [lo, lo_open, hi](std::string& text) -> std::string {
        double v = 0.0;
        std::string why;
        if (!parse_finite(text, v, why)) return why;
        const bool low = lo_open ? !(v > lo) : !(v >= lo);
        if (low || v > hi)
          return "'" + text + "' is not in " + (lo_open ? "(" : "[") + g(lo) + ", " + g(hi) + "]";
        return "";
      },
      desc, "ifs-number");
}

}  // namespace

CLI::Validator in_range(double lo, double hi) { return number_check(lo, false, hi, "[" + g(lo) + ", " + g(hi) + "]"); }
// The help's type column: the range where it is bounded above, else the sign alone.
CLI::Validator positive(double hi) { return number_check(0.0, true, hi, hi < 1e300 ? "(0, " + g(hi) + "]" : "POSITIVE"); }
CLI::Validator non_negative(double hi) {
  return number_check(0.0, false, hi, hi < 1e300 ? "[0, " + g(hi) + "]" : "NONNEGATIVE");
}

CLI::Validator whole(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
          return "'" + text + "' is not a whole number" + (lo >= 0.0 ? " (0 or more)" : "");
        const double v = std::strtod(text.c_str(), nullptr);
        if (v < lo || v > hi) return "'" + text + "' is not in [" + g(lo) + ", " + g(hi) + "]";
        return "";
      },
      "", "ifs-whole");
}

}  // namespace ifs::cli
