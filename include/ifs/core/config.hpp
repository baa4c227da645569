// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Configuration macros of the library: IFS_HAS_CONCEPTS where the compiler has C++20 concepts.
#pragma once

#if __cplusplus >= 202002L && __has_include(<concepts>)
#include <concepts>
#define IFS_HAS_CONCEPTS 1
#endif
