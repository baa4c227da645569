// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Frame sources for RGB-D data sets stored as image folders. Needs ifs::opencv; this header
// itself includes no OpenCV header (see cv_adaptors.hpp for the cv::Mat side).
//
// Common to all folder sources:
//  - The folder is listed, and its lists, poses and intrinsics are read and checked, when the
//    source is opened; a bad folder throws InputError from open_*. Each next() then decodes
//    one color and one depth image (each once) and throws InputError naming the file for a
//    missing, truncated (JPEG without its FF D9 end marker, PNG without IEND, short binary
//    PNM) or undecodable image. After such an error the next call goes on with the next frame.
//    ifs never prints; a corrupt image that still ends with its end marker is decoded by
//    OpenCV, whose JPEG / PNG decoders may then write a warning to stderr themselves.
//  - Images are read into memory and decoded with cv::imdecode once per frame (as imread).
//  - Frames own their pixels: the decoded cv::Mats are kept alive through Frame::storage (no
//    pixel copy). Color is 8-bit BGR as OpenCV decodes it (Frame::color_order == kBGR); gray
//    or BGRA color images are converted to BGR, 16-bit color images are an error.
//  - Depth is raw 16-bit (Frame::depth.raw) with metres_per_unit = 1 / depth scale. 0 is
//    invalid; 65535 (7-Scenes' invalid marker) is read as 0 too. A depth image that is not
//    16-bit single-channel is an InputError naming it.
//  - Color and depth images must have the same size, and every frame the size of the first
//    (the data sets here are all 640x480; 7-Scenes' color and depth are not registered, but
//    have the same size). Otherwise next() throws InputError naming the offending file.
//  - Intrinsics with width/height 0 take the image size; intrinsics with a size that differs
//    from the depth image are an InputError naming the depth image.
//  - Frames come in increasing timestamp; Frame::index as documented per kind.
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <ifs/core/camera.hpp>
#include <ifs/pipeline/frame_source.hpp>

namespace ifs {

/// Options shared by the folder readers. Unset optionals take the data set's own value.
struct FolderOptions {
  /// Overrides any intrinsics file or default. Width/height 0: take the image size.
  std::optional<PinholeIntrinsics> intrinsics;
  /// Intrinsics of the color camera when its images are not registered to depth; an invalid
  /// value (fx = 0) declares color registered to depth. Unset: measured (see
  /// detect_color_registration).
  std::optional<PinholeIntrinsics> color_intrinsics;
  /// Frame rate for index-based timestamps (7-Scenes, pose lists; default 30 Hz). For TUM it
  /// only sets the value fps() reports (default: measured from the timestamps).
  std::optional<double> fps;
  /// Raw depth units per metre (default: 7-Scenes and pose lists 1000 (mm), TUM 5000).
  std::optional<double> depth_scale;
  /// Used when `intrinsics` is unset: "fr1", "fr2", "fr3" (TUM) or a camera file (absolute
  /// or relative to the folder) in any of the formats listed at open_pose_list.
  std::string intrinsics_name;
};

/// How a source's color images relate to its depth images, and how that was decided.
struct ColorRegistration {
  /// True: a color pixel sees what the depth pixel of the same coordinates sees.
  bool registered = true;
  /// The color camera's intrinsics when !registered (pixels map through the rays, see
  /// Frame::depth_to_color_pixel); invalid (fx = 0) when registered.
  PinholeIntrinsics color_intrinsics;
  /// How it was decided, for people: "measured (edge agreement 0.61 unregistered vs 0.32
  /// registered)", "option (--color-intrinsics)", "assumed (...)", "recorded in FILE (...)".
  std::string how;
  /// The measurement (see detect_color_registration); NaN when none was made.
  double agreement_registered = std::numeric_limits<double>::quiet_NaN();
  double agreement_unregistered = std::numeric_limits<double>::quiet_NaN();
};

/// Implemented by sources that know their ColorRegistration (the folder sources, the ONI source).
class ColorRegistrationInfo {
 public:
  virtual ~ColorRegistrationInfo() = default;
  virtual const ColorRegistration& color_registration() const = 0;
};

/// The ColorRegistration of `source` or of the source it decorates (through SourceDecorator
/// layers); nullptr when none of them knows one.
inline const ColorRegistration* find_color_registration(const FrameSource& source) {
  for (const FrameSource* s = &source; s != nullptr;) {
    if (const auto* info = dynamic_cast<const ColorRegistrationInfo*>(s)) return &info->color_registration();
    const auto* d = dynamic_cast<const SourceDecorator*>(s);
    s = d ? &d->inner() : nullptr;
  }
  return nullptr;
}

/// The candidate color camera of the measurement: the Kinect v1 color camera as 7-Scenes
/// approximates it, fx = fy = 525, cx = 320, cy = 240 at 640x480 (scaled to other sizes).
PinholeIntrinsics kinect_v1_color_intrinsics(int width = 640, int height = 480);

/// Margins of the decision: unregistered only when its edge agreement is at least
/// kColorRegistrationMinGain higher (absolute) and kColorRegistrationMinRatio times the
/// registered one; anything else is "registered".
constexpr double kColorRegistrationMinGain = 0.05;
constexpr double kColorRegistrationMinRatio = 1.25;

/// Measures whether color is registered to depth on up to 5 frames spread over the sequence
/// (pairs of color, depth image files; `metres_per_unit` of the depth, `depth_k` its
/// intrinsics, width/height 0: the image size). The edge agreement of a hypothesis is the
/// fraction of depth discontinuities (the nearer pixel of a jump of more than 3 cm and 4% of
/// the depth) whose color pixel under that hypothesis lies within 2 px of a strong color edge
/// (the strongest 10% of the image's Sobel gradients); "registered" looks at the same pixel,
/// "unregistered" maps the depth pixel along its ray into kinect_v1_color_intrinsics. The
/// unregistered hypothesis is chosen only with the margins above; too few discontinuities
/// (< 500) or no readable frame: "assumed" registered. Images that cannot be read are skipped
/// (next() reports them). Used by the folder sources when FolderOptions::color_intrinsics is
/// unset.
ColorRegistration detect_color_registration(const std::vector<std::pair<std::string, std::string>>& color_depth_files,
                                            const PinholeIntrinsics& depth_k, double metres_per_unit);

/// 7-Scenes / 3DMatch folder: frame-NNNNNN.color.(jpg|png), frame-NNNNNN.depth.png (16-bit mm),
/// frame-NNNNNN.pose.txt (4x4 T_world_camera, row-major ASCII, optional; the rotation part is
/// re-orthonormalised). Frames in order of their number; Frame::index = the number and
/// timestamp = number / fps, so gaps in the numbering keep real time. Ground truth holds the
/// poses of the frames that have a pose file (null when none has). Intrinsics: the options,
/// else camera-intrinsics.txt or intrinsics.K.txt (3x3 K) in the folder or in the folder
/// above it (3DMatch keeps it per scene, the frames in seq-NN/), else the 7-Scenes default
/// fx = fy = 585, cx = 320, cy = 240. kind() "7scenes".
/// Color registration (all folder kinds): FolderOptions::color_intrinsics when set, else
/// measured by detect_color_registration (7-Scenes itself measures unregistered; the source
/// implements ColorRegistrationInfo, find_color_registration finds it).
/// Throws InputError for a folder without frames, a color image without its depth image (or
/// the reverse), two files for one frame, and a malformed pose or intrinsics file.
std::unique_ptr<FrameSource> open_7scenes(const std::string& folder, const FolderOptions& options = {});

/// TUM RGB-D folder: rgb.txt, depth.txt (see parse_tum_list in ifs/io/tum_lists.hpp),
/// optional groundtruth.txt (TUM trajectory, read_tum), depth scale 5000. RGB and depth are
/// associated exactly as TUM's associate.py does (associate_tum: pairs below 0.02 s, greedy
/// one-to-one by difference, in rgb time order). Frame::index = position in that order,
/// timestamp = the rgb timestamp. Intrinsics: the options, else intrinsics.json / camera.json /
/// camera.yaml / intrinsics.txt in the folder, else the TUM defaults (tum_intrinsics) when the
/// folder name contains freiburg1/2/3 (as rgbd_dataset_freiburg1_xyz does), else the generic
/// Kinect v1 values fx = fy = 525, cx = 319.5, cy = 239.5. kind() "tum".
/// Throws InputError for a missing or empty list, a malformed list line (file:line), a list
/// naming a missing image (file:line), no pair within 0.02 s, or a malformed groundtruth.txt.
std::unique_ptr<FrameSource> open_tum(const std::string& folder, const FolderOptions& options = {});

/// A "pose list" folder (the slambook / ICL-NUIM layout): color/N.(png|jpg|ppm|...),
/// depth/N.(png|pgm|tif), optional pose.txt ("tx ty tz qx qy qz qw" per line, T_world_camera,
/// one line per frame in order of N; '#' comments). Frames in order of N; Frame::index = N,
/// timestamp = N / fps. 16-bit PGM is big-endian as the format says (OpenCV's decoder swaps
/// the bytes; a test checks it against the raw file). Depth scale: the option, else 1000 (mm)
/// for every depth format (ICL-NUIM needs depth_scale = 5000). Intrinsics: the options, else
/// intrinsics.json / camera.json / camera.yaml / intrinsics.txt in the folder, else the generic
/// Kinect v1 values (525, 525, 319.5, 239.5). Camera files hold "fx fy cx cy", a 3x3 K, or
/// JSON/YAML keys fx fy cx cy [width height], Open3D's "intrinsic_matrix" or ROS's
/// "camera_matrix: data". A negative fy (ICL-NUIM's convention) is kept. kind() "pose-list".
/// Throws InputError for missing color/ or depth/, an image without its partner, a pose.txt
/// with a malformed line or another number of poses than frames.
std::unique_ptr<FrameSource> open_pose_list(const std::string& folder, const FolderOptions& options = {});

/// Recognises the folder kind by its contents and opens it: frame-*.color.* files: 7-Scenes;
/// rgb.txt and depth.txt: TUM; color/ and depth/ folders: pose list. Throws InputError naming
/// the folder when it does not exist, is empty or is of no known kind.
std::unique_ptr<FrameSource> open_folder(const std::string& folder, const FolderOptions& options = {});

/// TUM's intrinsics by camera name ("fr1", "fr2", "fr3", or "freiburg1".."freiburg3"), for
/// 640x480: fr1 517.3, 516.5, 318.6, 255.3; fr2 520.9, 521.0, 325.1, 249.7; fr3 535.4, 539.2,
/// 320.1, 247.6. Distortion is left at zero (the images are used as they are, as most TUM
/// evaluations do). nullopt for an unknown name.
std::optional<PinholeIntrinsics> tum_intrinsics(const std::string& name);

}  // namespace ifs
