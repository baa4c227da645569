// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Everything in the pipeline module: contracts, selectors, sources and decorators, the pipeline itself (Eigen only).
// Complete: the ctest headers.umbrellas_complete fails when a header of include/ifs/pipeline/ is missing here.
#pragma once

#include <ifs/pipeline/any.hpp>
#include <ifs/pipeline/config.hpp>
#include <ifs/pipeline/contracts.hpp>
#include <ifs/pipeline/decorators.hpp>
#include <ifs/pipeline/feature_store.hpp>
#include <ifs/pipeline/frame_poses.hpp>
#include <ifs/pipeline/frame_source.hpp>
#include <ifs/pipeline/pipeline.hpp>
#include <ifs/pipeline/point_map.hpp>
#include <ifs/pipeline/records.hpp>
#include <ifs/pipeline/selectors.hpp>
#include <ifs/pipeline/window.hpp>
