// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The pose graph in g2o's text format (VERTEX_SE3:QUAT, EDGE_SE3:QUAT), for g2o, other solvers
// and viewers, and read back for round trips and for users' graphs.
#pragma once

#include <string>

#include <ifs/mapping/pose_graph.hpp>

namespace ifs {

/// Writes `g` to `path` in g2o's text format:
///   # comment lines (g2o skips them): a header saying what follows, and the ifs fields g2o has
///   #   no place for: "# ifs_node ID FRAME_INDEX TIMESTAMP_S SEGMENT" before each vertex and
///   #   "# ifs_edge KIND" (odometry, local, loop, join) before each edge
///   VERTEX_SE3:QUAT id x y z qx qy qz qw            one per node, id = its index, T_world_camera
///   EDGE_SE3:QUAT from to x y z qx qy qz qw I11 I12 .. I16 I22 .. I66   one per ACTIVE edge
/// The edge's pose is T_from_to; then the 21 upper-triangular entries (row by row) of the
/// information in g2o's coordinates: g2o's error is e = (t, qx, qy, qz) of
/// T_from_to^-1 * T_world_from^-1 * T_world_to (a right perturbation of the measurement,
/// translation first, half-angle quaternion vector), so ifs's information I (left perturbation,
/// rotation first, pose_graph.hpp) is written as P^-T Ad^T I Ad P^-1 with Ad the adjoint of
/// T_from_to and P^-1 (t, q) = (2 q, t): the same chi2 to first order. Quaternions have
/// qw >= 0; numbers have 17 significant digits, so that reading back gives the same doubles.
/// Throws InvalidArgument for an edge to a missing node (before the file is opened) and
/// InputError naming the file when it cannot be opened or written.
void write_g2o(const std::string& path, const PoseGraph& g);

/// Reads a g2o file of VERTEX_SE3:QUAT and EDGE_SE3:QUAT lines (FIX lines are ignored; blank lines
/// and '#' comments skipped, except write_g2o's ifs_node / ifs_edge comments). Nodes come in the
/// order of their VERTEX lines (ids need not be 0..n-1; write_g2o's are); an edge's information
/// is converted back to ifs's convention (the inverse of write_g2o's). Without an ifs_edge
/// comment, an edge is kOdometry when to == from + 1 (by id) and kLoop otherwise; without an
/// ifs_node comment the node's frame_index is its id. Every edge read is active.
/// Throws InputError "path:line: cause" for a line that cannot be read (an unknown record, a
/// wrong number of fields, a field that is not a number, a zero quaternion, a duplicate vertex
/// id, an edge to a vertex the file does not have) and InputError naming the file when it
/// cannot be opened.
PoseGraph read_g2o(const std::string& path);

}  // namespace ifs
