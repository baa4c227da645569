// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Every ifs::testing conformance suite (target ifs::testing; find_package(ifs COMPONENTS testing)); enrol a type with INSTANTIATE_TYPED_TEST_SUITE_P.
#pragma once

#include <ifs/testing/feature_store.hpp>
#include <ifs/testing/frame_selector.hpp>
#include <ifs/testing/frame_source.hpp>
#include <ifs/testing/neighbour_index.hpp>
#include <ifs/testing/rigid_estimator.hpp>
#include <ifs/testing/setup.hpp>
#include <ifs/testing/synthetic.hpp>
#include <ifs/testing/window_matcher.hpp>
