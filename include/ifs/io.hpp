// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Everything in the io module's headers: TUM, Redwood and run-record files (the headers Eigen only).
// Complete: the ctest headers.umbrellas_complete fails when a header of include/ifs/io/ is missing here.
#pragma once

#include <ifs/io/atomic_write.hpp>
#include <ifs/io/g2o.hpp>
#include <ifs/io/keyframe_list.hpp>
#include <ifs/io/line_reader.hpp>
#include <ifs/io/marks.hpp>
#include <ifs/io/mesh_ply.hpp>
#include <ifs/io/redwood_log.hpp>
#include <ifs/io/run_record.hpp>
#include <ifs/io/tum_io.hpp>
#include <ifs/io/tum_lists.hpp>
