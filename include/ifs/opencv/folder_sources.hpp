// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Frame sources for RGB-D data sets stored as image folders. Needs ifs::opencv; this header
// itself includes no OpenCV header.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <ifs/core/camera.hpp>
#include <ifs/core/frame_source.hpp>

namespace ifs {

/// Options shared by the folder readers. Unset optionals take the data set's own value.
struct FolderOptions {
  std::optional<PinholeIntrinsics> intrinsics;  ///< overrides the intrinsics file / default
  std::optional<double> fps;                    ///< frame rate for index-based timestamps (7-Scenes: 30)
  std::optional<double> depth_scale;            ///< raw units per metre (TUM: 5000, Kinect mm: 1000)
  std::string intrinsics_name;                  ///< "fr1", "fr2", "fr3" (TUM) or a file with fx fy cx cy
};

/// 7-Scenes / 3DMatch folder: frame-NNNNNN.color.(jpg|png), frame-NNNNNN.depth.png (16-bit mm),
/// frame-NNNNNN.pose.txt (4x4 T_world_camera, optional), camera-intrinsics.txt or intrinsics.K.txt
/// (3x3 K). Frames in order of their number; timestamp = number / fps.
std::unique_ptr<FrameSource> open_7scenes(const std::string& folder, const FolderOptions& options = {});

/// TUM RGB-D folder: rgb.txt, depth.txt (optional groundtruth.txt), depth scale 5000; RGB and
/// depth associated greedily one-to-one by smallest time difference below 0.02 s.
std::unique_ptr<FrameSource> open_tum(const std::string& folder, const FolderOptions& options = {});

/// A "pose list" folder (the slambook / ICL-NUIM layout): color/N.png, depth/N.(png|pgm),
/// optional pose.txt ("tx ty tz qx qy qz qw" per frame, T_world_camera); intrinsics from the
/// options or intrinsics.json / camera.json. 16-bit PGM is big-endian as the format says.
std::unique_ptr<FrameSource> open_pose_list(const std::string& folder, const FolderOptions& options = {});

/// Recognises the folder kind by its contents and opens it. Throws InputError naming the
/// folder when it does not exist or is of no known kind.
std::unique_ptr<FrameSource> open_folder(const std::string& folder, const FolderOptions& options = {});

/// TUM's default intrinsics by name ("fr1", "fr2", "fr3"); nullopt for an unknown name.
std::optional<PinholeIntrinsics> tum_intrinsics(const std::string& name);

}  // namespace ifs
