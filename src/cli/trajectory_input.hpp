// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Reading trajectories given on the command line: `ifs eval`'s ground truth and estimates, and
// `ifs mesh`'s trajectory and alignment reference.
#pragma once

#include <string>

#include <ifs/core/trajectory.hpp>

namespace ifs::cli {

/// A 7-Scenes pose folder (frame-N.pose.txt, timestamp N / fps; images are not opened), a
/// Redwood .log (frame i at i / fps) or a TUM file. Throws InputError naming the path when it
/// does not exist or cannot be parsed, InvalidArgument for fps <= 0.
Trajectory read_ground_truth(const std::string& path, double fps);

/// A TUM file. Throws InputError naming the path when it does not exist or cannot be parsed.
Trajectory read_estimate(const std::string& path);

}  // namespace ifs::cli
