// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// ifs::core's types: camera, frame, image, pose, trajectory, features, errors and settings (Eigen only).
// Complete: the ctest headers.umbrellas_complete fails when a header of include/ifs/core/ is missing here.
#pragma once

#include <ifs/core/camera.hpp>
#include <ifs/core/config.hpp>
#include <ifs/core/cpu_features.hpp>
#include <ifs/core/depth_noise_model.hpp>
#include <ifs/core/error.hpp>
#include <ifs/core/feature_settings.hpp>
#include <ifs/core/features.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/core/image.hpp>
#include <ifs/core/ordered_pool.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/core/threads.hpp>
#include <ifs/core/trajectory.hpp>
