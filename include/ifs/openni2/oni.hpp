// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// OpenNI (.oni) recordings: playback through OpenNI2, writing, live recording. Needs
// ifs::openni2; this header itself includes no OpenNI2 header.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <ifs/core/camera.hpp>
#include <ifs/core/frame_source.hpp>

namespace ifs {

struct OniOptions {
  std::optional<PinholeIntrinsics> intrinsics;  ///< default: from the depth stream's field of view
};

/// Plays an .oni file back frame by frame through OpenNI2 (playback speed -1), pairing depth
/// and color frames by timestamp; depth in millimetres (raw, 0.001 m per unit). The end of the
/// stream comes from the recorded frame count. Throws InputError naming the file when it cannot
/// be opened, has no depth stream or no frames, or is truncated.
std::unique_ptr<FrameSource> open_oni(const std::string& path, const OniOptions& options = {});

struct OniWriteOptions {
  bool compress_depth = true;   ///< OpenNI's 16zT codec, else uncompressed
  int jpeg_quality = 95;        ///< color as JPEG; 0 writes uncompressed RGB888
};

/// Writes every frame of `source` to an .oni file that OpenNI2 plays back. Returns the number
/// of frames written. `progress(i, n)` is called after each frame when set.
std::size_t write_oni(FrameSource& source, const std::string& path, const OniWriteOptions& options = {},
                      const std::function<void(std::size_t, std::optional<std::size_t>)>& progress = {});

/// Records `frame_count` frames (0: until `stop` returns true) from the first live OpenNI2
/// device to an .oni file. Throws std::runtime_error with a clear message when no device is present.
std::size_t record_oni(const std::string& path, std::size_t frame_count,
                       const std::function<bool()>& stop = {});

}  // namespace ifs
