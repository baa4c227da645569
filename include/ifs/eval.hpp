// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Everything in the eval module: trajectory alignment, metrics, coverage, model distances, the depth-noise study and the gait phase (Eigen only).
// Complete: the ctest headers.umbrellas_complete fails when a header of include/ifs/eval/ is missing here.
#pragma once

#include <ifs/eval/alignment.hpp>
#include <ifs/eval/coverage.hpp>
#include <ifs/eval/depth_noise.hpp>
#include <ifs/eval/gait_phase.hpp>
#include <ifs/eval/mesh_distance.hpp>
#include <ifs/eval/metrics.hpp>
#include <ifs/eval/waypoints.hpp>
