// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Internal to ifs::openni2: the sidecar PATH.oni.json that write_oni writes beside an .oni file
// and open_oni reads back, for what the ONI container cannot hold (exact depth intrinsics, the
// color registration). Its JSON is documented at write_oni (ifs/openni2/oni.hpp).
#pragma once

#include <optional>
#include <string>

#include <ifs/core/camera.hpp>
#include <ifs/opencv/folder_sources.hpp>

namespace ifs::oni_detail {

struct OniSidecar {
  PinholeIntrinsics depth_intrinsics;
  ColorRegistration color;  ///< registered, color_intrinsics (when not), how
};

/// PATH + ".json".
std::string sidecar_path(const std::string& oni_path);

/// Writes `s` as JSON to `file`, naming `shown` in errors; every write and the close are
/// checked (std::runtime_error "cannot write 'shown': ...").
void write_sidecar(const std::string& file, const std::string& shown, const OniSidecar& s);

/// The sidecar of `oni_path`, nullopt when there is none. Throws InputError naming the sidecar
/// when it cannot be read or is malformed.
std::optional<OniSidecar> read_sidecar(const std::string& oni_path);

}  // namespace ifs::oni_detail
