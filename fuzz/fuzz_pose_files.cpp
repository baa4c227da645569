// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// 4x4 pose files (7-Scenes frame-N.pose.txt), Redwood .log trajectories and keyframe lists.
#include <sstream>

#include <ifs/io/keyframe_list.hpp>
#include <ifs/io/redwood_log.hpp>

#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ifs::fuzz::as_file(data, size, ".txt");
  ifs::fuzz::expect_clean([&] { ifs::read_pose_matrix(path); });
  ifs::fuzz::expect_clean([&] {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    ifs::read_redwood_log(in, "fuzz.log");
  });
  ifs::fuzz::expect_clean([&] { ifs::read_keyframe_list(path); });
  return 0;
}
