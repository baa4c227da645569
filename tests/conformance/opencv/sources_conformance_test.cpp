// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The folder sources on the real data, and the decorators and gait blur over them, enrolled in FrameSourceConformance.
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include <ifs/opencv/folder_sources.hpp>
#include <ifs/pipeline/decorators.hpp>
#include <ifs/sim/gait_blur.hpp>
#include <ifs/testing/frame_source.hpp>

#include "test_data.hpp"

namespace {

/// The first 40 frames of 7scenes-seq, linked (not copied) into a scratch folder of this process
/// (ctest runs each test in its own process, in parallel).
std::string seven_scenes_40() {
  static const std::string folder = [] {
    namespace fs = std::filesystem;
    const fs::path src = ifs::test::data("7scenes-seq"), dst = ifs::test::scratch("conformance-7scenes-40-" + std::to_string(::getpid()));
    fs::create_symlink(src / "camera-intrinsics.txt", dst / "camera-intrinsics.txt");
    for (int i = 0; i < 40; ++i) {
      char stem[32];
      std::snprintf(stem, sizeof stem, "frame-%06d", i);
      for (const char* ext : {".color.jpg", ".depth.png", ".pose.txt"})
        fs::create_symlink(src / (std::string(stem) + ext), dst / (std::string(stem) + ext));
    }
    return dst.string();
  }();
  return folder;
}

using SourcePtr = std::unique_ptr<ifs::FrameSource>;

struct SevenScenes {
  using policy_type = SourcePtr;
  static SourcePtr make() { return ifs::open_7scenes(seven_scenes_40()); }
};
struct PoseListKinectWide {
  using policy_type = SourcePtr;
  static SourcePtr make() { return ifs::open_pose_list(ifs::test::data("kinect-5-wide").string()); }
};
struct PoseListIclNuim {
  using policy_type = SourcePtr;
  static SourcePtr make() {
    ifs::FolderOptions o;
    o.depth_scale = 5000.0;
    return ifs::open_pose_list(ifs::test::data("icl-nuim-5").string(), o);
  }
};
struct FolderOpen3d {
  using policy_type = SourcePtr;
  static SourcePtr make() { return ifs::open_folder(ifs::test::data("open3d-testdata/RGBD").string()); }
};
struct RangeOverSevenScenes {
  using policy_type = ifs::RangeSource;
  static ifs::RangeSource make() { return ifs::RangeSource(ifs::open_7scenes(ifs::test::data("7scenes-seq").string()), {20, 80, 3}); }
};
struct DepthRangeOverSevenScenes {
  using policy_type = ifs::DepthRangeSource;
  static ifs::DepthRangeSource make() { return ifs::DepthRangeSource(ifs::open_7scenes(seven_scenes_40()), 0.8, 2.5); }
};
struct GaitBlurOverSevenScenes {
  using policy_type = SourcePtr;
  static SourcePtr make() {
    ifs::GaitBlurSettings s;
    s.kind = ifs::GaitBlurSettings::Kind::kRoll;
    return std::make_unique<ifs::GaitBlurSource>(std::make_unique<ifs::RangeSource>(ifs::open_7scenes(seven_scenes_40()),
                                                                                     ifs::RangeOptions{0, 3, 1}),
                                                 s);
  }
};
struct LinearGaitBlurOverPoseList {
  using policy_type = ifs::GaitBlurSource;
  static ifs::GaitBlurSource make() { return ifs::GaitBlurSource(PoseListKinectWide::make(), ifs::GaitBlurSettings{}); }
};

}  // namespace

using FolderSourceTypes = ::testing::Types<SevenScenes, PoseListKinectWide, PoseListIclNuim, FolderOpen3d>;
INSTANTIATE_TYPED_TEST_SUITE_P(Folder, FrameSourceConformance, FolderSourceTypes);
using RealDecoratorTypes =
    ::testing::Types<RangeOverSevenScenes, DepthRangeOverSevenScenes, GaitBlurOverSevenScenes, LinearGaitBlurOverPoseList>;
INSTANTIATE_TYPED_TEST_SUITE_P(Decorators, FrameSourceConformance, RealDecoratorTypes);
