// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// write_mesh_ply / read_mesh_ply: the round trip, write failures and malformed files.
#include <ifs/io/mesh_ply.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include <ifs/core/error.hpp>
#include <ifs/mapping/tsdf.hpp>

#include "test_data.hpp"

namespace ifs {
namespace {

TriangleMesh tetrahedron() {
  TriangleMesh m;
  m.vertices = {{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, -1.5e-3f}};
  m.colors = {{{255, 0, 0}}, {{0, 255, 0}}, {{0, 0, 255}}, {{1, 2, 3}}};
  m.triangles = {{{0, 2, 1}}, {{0, 1, 3}}, {{1, 2, 3}}, {{2, 0, 3}}};
  return m;
}

void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(MeshPly, RoundTripIsExact) {
  const auto dir = test::scratch("mesh_ply_round_trip");
  const TriangleMesh m = tetrahedron();
  write_mesh_ply((dir / "t.ply").string(), m);
  const TriangleMesh r = read_mesh_ply((dir / "t.ply").string());
  EXPECT_EQ(r.vertices, m.vertices);
  EXPECT_EQ(r.colors, m.colors);
  EXPECT_EQ(r.triangles, m.triangles);
  const std::string bytes = read_bytes(dir / "t.ply");
  EXPECT_EQ(bytes.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_NE(bytes.find("property list uchar int vertex_indices\nend_header\n"), std::string::npos);
  EXPECT_EQ(bytes.size(), bytes.find("end_header\n") + 11 + 4 * 15 + 4 * 13);

  TriangleMesh plain = m;  // without colours
  plain.colors.clear();
  write_mesh_ply((dir / "p.ply").string(), plain);
  const TriangleMesh rp = read_mesh_ply((dir / "p.ply").string());
  EXPECT_TRUE(rp.colors.empty());
  EXPECT_EQ(rp.triangles, m.triangles);
  write_mesh_ply((dir / "e.ply").string(), TriangleMesh{});
  EXPECT_TRUE(read_mesh_ply((dir / "e.ply").string()).vertices.empty());
}

TEST(MeshPly, WriteFailuresNameTheFile) {
  const std::string missing = (test::scratch("mesh_ply_missing") / "no-such-dir" / "m.ply").string();
  try {
    write_mesh_ply(missing, tetrahedron());
    FAIL() << "no throw";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), missing);
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
  }
  if (std::filesystem::exists("/dev/full")) {  // opens, but every write fails (ENOSPC)
    TriangleMesh big = tetrahedron();
    big.vertices.resize(100000, Eigen::Vector3f::Zero());
    big.colors.resize(100000);
    try {
      write_mesh_ply("/dev/full", big);
      FAIL() << "no throw";
    } catch (const OutputError& e) {
      EXPECT_EQ(e.path(), "/dev/full");
    }
  }
  TriangleMesh bad = tetrahedron();
  bad.triangles.push_back({{0, 1, 9}});
  EXPECT_THROW(write_mesh_ply((test::scratch("mesh_ply_bad") / "b.ply").string(), bad), InvalidArgument);
}

TEST(MeshPly, MalformedFilesThrowInputErrorNamingTheFile) {
  const auto dir = test::scratch("mesh_ply_malformed");
  write_mesh_ply((dir / "good.ply").string(), tetrahedron());
  const std::string good = read_bytes(dir / "good.ply");
  const std::string header = good.substr(0, good.find("end_header\n") + 11);
  const std::string body = good.substr(header.size());
  std::string four = good;  // a quad face
  four[header.size() + 4 * 15] = char(4);
  std::string index = good;  // index 9 in the first face
  index[header.size() + 4 * 15 + 1] = char(9);
  const std::pair<const char*, std::string> cases[] = {
      {"magic", "plx\n" + good.substr(4)},
      {"ascii", "ply\nformat ascii 1.0\nelement vertex 0\nend_header\n"},
      {"no_end", "ply\nformat binary_little_endian 1.0\nelement vertex 0\n"},
      {"truncated", good.substr(0, good.size() - 5)},
      {"quad", four},
      {"index", index},
      {"no_vertex", "ply\nformat binary_little_endian 1.0\nend_header\n"},
      {"double_x", "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty double x\nproperty float y\n"
                   "property float z\nend_header\n" + std::string(16, '\0')},
      // Found by the fuzz targets' replay (fuzz/regressions/g2o_ply/huge-count.ply): a count the
      // file cannot hold was allocated first (std::bad_alloc), for vertices and for faces.
      {"huge_vertex_count", "ply\nformat binary_little_endian 1.0\nelement vertex 4294967295\nproperty float x\n"
                            "property float y\nproperty float z\nend_header\n" + std::string(36, '\0')},
      {"huge_face_count", header.substr(0, header.find("element face")) + "element face 4294967295\n" +
                              header.substr(header.find("property list")) + body},
  };
  for (const auto& [name, bytes] : cases) {
    const std::string path = (dir / (std::string(name) + ".ply")).string();
    write_bytes(path, bytes);
    try {
      read_mesh_ply(path);
      ADD_FAILURE() << name << ": no throw";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), path) << name;
    }
  }
  EXPECT_THROW(read_mesh_ply((dir / "absent.ply").string()), InputError);
}

}  // namespace
}  // namespace ifs
