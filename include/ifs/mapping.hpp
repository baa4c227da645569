// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Everything in the mapping module's headers: the keyframe pose graph, loop candidates and
// re-joining (KeyframeGraph), the appearance index, the TSDF volume (Eigen only).
// Complete: the ctest headers.umbrellas_complete fails when a header of include/ifs/mapping/ is missing here.
#pragma once

#include <ifs/mapping/appearance_index.hpp>
#include <ifs/mapping/backend_settings.hpp>
#include <ifs/mapping/keyframe_graph.hpp>
#include <ifs/mapping/mesh_settings.hpp>
#include <ifs/mapping/pose_graph.hpp>
#include <ifs/mapping/pose_graph_error.hpp>
#include <ifs/mapping/tsdf.hpp>
