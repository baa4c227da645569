// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Everything in ifs::core (Eigen only).
#pragma once

#include <ifs/core/alignment.hpp>
#include <ifs/core/brute_force_matcher.hpp>
#include <ifs/core/camera.hpp>
#include <ifs/core/concepts.hpp>
#include <ifs/core/feature_store.hpp>
#include <ifs/core/features.hpp>
#include <ifs/core/gait_blur.hpp>
#include <ifs/core/pipeline.hpp>
#include <ifs/core/point_map.hpp>
#include <ifs/core/ransac.hpp>
#include <ifs/core/rigid.hpp>
#include <ifs/core/selectors.hpp>
#include <ifs/core/decorators.hpp>
#include <ifs/core/error.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/core/frame_source.hpp>
#include <ifs/core/image.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/core/trajectory.hpp>
#include <ifs/core/tum_io.hpp>
