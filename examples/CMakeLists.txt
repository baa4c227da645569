# SPDX-License-Identifier: BSD-3-Clause
# Examples: each is a single file that shows one way to use ifs.
