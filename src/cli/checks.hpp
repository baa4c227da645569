// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Validators for the CLI's numeric options, with readable messages. CLI11's own accept an
// infinite value (1e400) for a positive number and write the range's bound in full (a
// 309-digit number); a negative value given to an unsigned option wraps to 2^64 - 1 unless the
// text is checked before it is converted. Each check runs on the option's text and says what
// it expected, the bounds written as %g.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace ifs::cli {

/// A finite number in [lo, hi].
CLI::Validator in_range(double lo, double hi);
/// A finite number above 0 (at most `hi`).
CLI::Validator positive(double hi = 1e300);
/// A finite number at or above 0 (at most `hi`).
CLI::Validator non_negative(double hi = 1e300);
/// A whole number in [lo, hi], written without a sign or fraction ("-1" is refused, not
/// wrapped): for counts and frame positions held in unsigned types.
CLI::Validator whole(double lo = 0.0, double hi = 1e18);

}  // namespace ifs::cli
