// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Everything in the registration module: matching, RANSAC, rigid fits, point clouds, KD-tree, ICP (Eigen only).
// Complete: the ctest headers.umbrellas_complete fails when a header of include/ifs/registration/ is missing here.
#pragma once

#include <ifs/registration/brute_force_matcher.hpp>
#include <ifs/registration/dense.hpp>
#include <ifs/registration/guided_matching.hpp>
#include <ifs/registration/icp.hpp>
#include <ifs/registration/icp_settings.hpp>
#include <ifs/registration/icp_solver.hpp>
#include <ifs/registration/kdtree.hpp>
#include <ifs/registration/point_cloud.hpp>
#include <ifs/registration/ransac.hpp>
#include <ifs/registration/rigid.hpp>
#include <ifs/registration/rigid_result.hpp>
#include <ifs/registration/uncertainty.hpp>
