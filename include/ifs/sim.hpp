// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Everything in ifs::sim: the synthetic canine hallway and the gait blur (link ifs::sim).
// Complete: the ctest headers.umbrellas_complete fails when a header of include/ifs/sim/ is missing here.
#pragma once

#include <ifs/sim/gait_blur.hpp>
#include <ifs/sim/gait_model.hpp>
#include <ifs/sim/hallway.hpp>
#include <ifs/sim/hallway_renderer.hpp>
#include <ifs/sim/hallway_spec.hpp>
#include <ifs/sim/hash_noise.hpp>
