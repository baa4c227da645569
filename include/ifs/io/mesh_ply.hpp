// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Triangle meshes as binary little-endian PLY files: write_mesh_ply and read_mesh_ply.
//
// TriangleMesh is defined in <ifs/mapping/tsdf.hpp> (include it to call these); it is only
// declared here, so that the io headers stay independent of the mapping module.
#pragma once

#include <string>

namespace ifs {

struct TriangleMesh;

/// Writes `mesh` as binary little-endian PLY: element vertex (float x, y, z; uchar red, green,
/// blue when mesh.colors has one entry per vertex) and element face (list uchar int
/// vertex_indices). Throws InputError naming the file when it cannot be opened or a write fails,
/// InvalidArgument when colors is neither empty nor one per vertex or a triangle's index is out
/// of range.
void write_mesh_ply(const std::string& path, const TriangleMesh& mesh);

/// Reads a binary little-endian PLY with a vertex element (float x, y, z first, optionally uchar
/// red, green, blue; further scalar properties are skipped) and an optional face element of
/// triangles (list uchar int|uint vertex_indices). Throws InputError naming the file for a file
/// that cannot be opened, an unsupported or malformed header, a truncated body, a face that is
/// not a triangle or an index out of range.
TriangleMesh read_mesh_ply(const std::string& path);

}  // namespace ifs
