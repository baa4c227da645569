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
#include <ifs/pipeline/frame_source.hpp>

namespace ifs {

struct OniOptions {
  /// Default: from the depth stream's field of view (PinholeIntrinsics::from_fov; the principal
  /// point is then the image centre, as an .oni file records no more). A width or height of 0
  /// is filled in from the depth stream.
  std::optional<PinholeIntrinsics> intrinsics;
  /// The color camera's intrinsics when color is not registered to depth; an invalid value
  /// (fx = 0) declares it registered. Default: from the sidecar PATH.json that write_oni
  /// writes (see there), else registered (an .oni file records no more).
  std::optional<PinholeIntrinsics> color_intrinsics;
  /// How long a frame the recording declares may take to come before the file is called
  /// truncated or corrupt [ms]. Only ever waited out on a damaged file.
  int frame_timeout_ms = 3000;
};

/// Plays an .oni file back frame by frame through OpenNI2 (playback speed -1, no repeat).
/// One Frame per depth frame, in file order: depth in millimetres (raw, 0.001 m per unit;
/// 0.0001 for a 100-um stream), paired with the color frame nearest in time (RGB, ColorOrder::kRGB;
/// a color frame may serve two depth frames when color is sparser). A file without a color
/// stream gives frames with an empty color image. Timestamps are OpenNI's microseconds in
/// seconds; Frame::index counts depth frames from 0; size() is the recorded depth frame count,
/// which also ends the stream (OpenNI2 gives no end-of-file event). The frames own their pixels.
/// When PATH.json (the sidecar write_oni writes) exists, the depth intrinsics (unless
/// options.intrinsics is set) and the color registration (unless options.color_intrinsics is
/// set) come from it; the source implements ColorRegistrationInfo (ifs/opencv/folder_sources.hpp)
/// to say which. Throws InputError naming the sidecar when it is malformed (not JSON, fields
/// missing or of the wrong type, intrinsics without finite non-zero fx and fy, a size other
/// than the depth stream's).
/// Throws InputError naming the file when it is missing, not an OpenNI recording, holds no
/// frames or no depth stream, or is truncated; next() throws InputError for a frame that never
/// arrives or cannot be decoded.
std::unique_ptr<FrameSource> open_oni(const std::string& path, const OniOptions& options = {});

struct OniWriteOptions {
  bool compress_depth = true;   ///< OpenNI's lossless 16zT codec, else uncompressed
  /// Color as JPEG (1-100); 0 writes uncompressed RGB888. 100 by default: re-encoding 7-Scenes'
  /// JPEG frames at 95 moved its ATE (first 300 frames) from 0.028 m to 0.039 m, at 100 0.025 m.
  int jpeg_quality = 100;
  bool sidecar = true;          ///< write PATH.json (intrinsics, color registration) beside it
};

/// Writes every frame of `source` to an .oni file (the OpenNI container, version 1.0.1.0, with
/// seek tables) that OpenNI2 plays back: a depth node in millimetres (raw depth of any scale and
/// float metres are converted; beyond 65.535 m or invalid gives 0) and, when the frames have
/// color, an image node (RGB888, JPEG-compressed unless jpeg_quality is 0). Resolution, frame
/// rate (source.fps(), else from the timestamps), the field of view (from the first frame's
/// intrinsics) and the timestamps (timestamp_s in whole microseconds) are recorded. The file is
/// written next to `path` and renamed into place at the end, so a failure leaves no partial file.
/// Beside it, the sidecar `path`.json (unless options.sidecar is false) records what the ONI
/// container cannot: the first frame's exact depth intrinsics, whether color is registered to
/// depth, the color intrinsics when not, and how that was decided (the source's
/// ColorRegistration when it has one); open_oni reads it back. JSON:
/// {"format": "ifs-oni-sidecar", "version": 1, "depth_intrinsics": {"fx","fy","cx","cy",
/// "width","height"}, "color_registered": bool, "color_intrinsics": {...} (when not registered),
/// "color_registration": "how"}. Written and checked before either file is renamed into place.
/// Returns the number of frames written. `progress(i, n)` is called after each frame when set
/// (i frames written, n = source.size()). Throws std::runtime_error when the file cannot be
/// written or the frames cannot be stored (no depth, sizes that change, frames larger than
/// OpenNI2 plays), ifs::InvalidArgument for bad options; errors of the source pass through.
std::size_t write_oni(FrameSource& source, const std::string& path, const OniWriteOptions& options = {},
                      const std::function<void(std::size_t, std::optional<std::size_t>)>& progress = {});

/// Records `frame_count` depth frames (0: until `stop` returns true; `stop` is also asked after
/// each frame when frame_count > 0) from the first live OpenNI2 device to an .oni file with
/// openni::Recorder (depth 16zT, color JPEG). `on_frame(index, timestamp_s)`, when set, is
/// called after each depth frame read: its index counting from 0 (as playback's Frame::index)
/// and the device's timestamp in seconds (as playback gives it back). Returns the number of
/// depth frames recorded.
/// Throws std::runtime_error with a clear message when no device is present ("no OpenNI2
/// device found: ...") or it stops delivering frames. Runs on ifs's OpenNI2 thread (where
/// `stop` is called too); .oni playback in other threads waits meanwhile.
std::size_t record_oni(const std::string& path, std::size_t frame_count,
                       const std::function<bool()>& stop = {},
                       const std::function<void(std::size_t, double)>& on_frame = {});

}  // namespace ifs
