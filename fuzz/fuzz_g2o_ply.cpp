// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The model and graph files ifs reads back: binary PLY meshes (`ifs mesh`, `ifs eval mesh`) and
// g2o pose graphs.
#include <ifs/io/g2o.hpp>
#include <ifs/io/mesh_ply.hpp>
#include <ifs/mapping/tsdf.hpp>  // TriangleMesh

#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string ply = ifs::fuzz::as_file(data, size, ".ply");
  ifs::fuzz::expect_clean([&] { ifs::read_mesh_ply(ply); });
  const std::string g2o = ifs::fuzz::as_file(data, size, ".g2o");
  ifs::fuzz::expect_clean([&] { ifs::read_g2o(g2o); });
  return 0;
}
