// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Deferred decoding (FrameSource::next_deferred): a folder's frames decode when asked, on any
// thread; RangeSource skips frames without reading them; per-frame decorators defer too.
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/core/error.hpp>
#include <ifs/opencv/folder_sources.hpp>
#include <ifs/pipeline/decorators.hpp>
#include <ifs/sim/gait_blur.hpp>

#include "../test_data.hpp"

namespace ifs {
namespace {

namespace fs = std::filesystem;

// Frames 0-5 of 7scenes-seq in a scratch folder, frame 1's and frame 3's colour images replaced
// by bytes no decoder reads.
fs::path folder_with_corrupt_frames() {
  const fs::path dir = test::scratch("seq");
  const fs::path src = test::data("7scenes-seq");
  fs::copy_file(src / "camera-intrinsics.txt", dir / "camera-intrinsics.txt");
  for (int i = 0; i < 6; ++i) {
    char stem[32];
    std::snprintf(stem, sizeof stem, "frame-%06d", i);
    for (const char* what : {".color.jpg", ".depth.png", ".pose.txt"})
      fs::copy_file(src / (std::string(stem) + what), dir / (std::string(stem) + what));
  }
  for (const char* name : {"frame-000001.color.jpg", "frame-000003.color.jpg"}) {
    std::ofstream(dir / name, std::ios::binary | std::ios::trunc) << "not an image at all";
  }
  return dir;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DeferredDecoding, AStrideSkipsFramesWithoutReadingThem) {
  const fs::path dir = folder_with_corrupt_frames();
  // Every frame: the corrupt one is an error naming its file.
  auto all = open_7scenes(dir.string());
  ASSERT_TRUE(all->next());
  const std::string m = message_of([&] { all->next(); });
  EXPECT_NE(m.find("frame-000001.color.jpg"), std::string::npos) << m;
  // Every second frame: 0, 2, 4, and the corrupt 1 and 3 are never read.
  RangeSource even(open_7scenes(dir.string()), RangeOptions{0, std::size_t(-1), 2});
  std::vector<std::size_t> got;
  while (std::optional<Frame> f = even.next()) {
    EXPECT_FALSE(f->color.empty());
    got.push_back(f->index);
  }
  EXPECT_EQ(got, (std::vector<std::size_t>{0, 2, 4}));
  // --first 4: frames 0-3 (two of them corrupt) are skipped unread.
  RangeSource tail(open_7scenes(dir.string()), RangeOptions{4, std::size_t(-1), 1});
  got.clear();
  while (std::optional<Frame> f = tail.next()) got.push_back(f->index);
  EXPECT_EQ(got, (std::vector<std::size_t>{4, 5}));
}

TEST(DeferredDecoding, AFolderFrameDecodesWhenItsDeferredFrameIsCalled) {
  const fs::path dir = folder_with_corrupt_frames();
  auto src = open_7scenes(dir.string());
  std::vector<DeferredFrame> d;
  while (std::optional<DeferredFrame> f = src->next_deferred()) d.push_back(std::move(*f));
  ASSERT_EQ(d.size(), 6u);  // taking them read nothing: the corrupt ones did not throw
  // Called out of order, each is its own frame; the corrupt ones throw when called.
  EXPECT_EQ(d[4]().index, 4u);
  EXPECT_NE(message_of([&] { d[3](); }).find("frame-000003.color.jpg"), std::string::npos);
  const Frame f0 = d[0]();
  EXPECT_EQ(f0.index, 0u);
  EXPECT_EQ(f0.color.width, 640);
  EXPECT_NE(message_of([&] { d[1](); }).find("frame-000001.color.jpg"), std::string::npos);
}

bool same_color(const Frame& a, const Frame& b) {
  if (a.color.width != b.color.width || a.color.height != b.color.height || a.color.channels != b.color.channels)
    return false;
  const std::size_t row_bytes = std::size_t(a.color.width) * std::size_t(a.color.channels);
  for (int v = 0; v < a.color.height; ++v)
    if (std::memcmp(a.color.row(v), b.color.row(v), row_bytes) != 0) return false;
  return true;
}

// A decorator's deferred frames are its next() frames: the gait blur over a folder, both ways.
TEST(DeferredDecoding, ADecoratorsDeferredFramesAreItsFrames) {
  const fs::path seq = test::data("7scenes-seq");
  auto open = [&] {
    return std::make_unique<GaitBlurSource>(
        std::make_unique<RangeSource>(open_7scenes(seq.string()), RangeOptions{0, 40, 5}), GaitBlurSettings{});
  };
  auto a = open(), b = open();
  auto plain = std::make_unique<RangeSource>(open_7scenes(seq.string()), RangeOptions{0, 40, 5});
  std::size_t n = 0, blurred = 0;
  while (std::optional<Frame> fa = a->next()) {
    std::optional<DeferredFrame> db = b->next_deferred();
    ASSERT_TRUE(db);
    const Frame fb = (*db)();
    ASSERT_EQ(fa->index, fb.index);
    EXPECT_TRUE(same_color(*fa, fb)) << "frame " << fa->index;
    const std::optional<Frame> fp = plain->next();
    ASSERT_TRUE(fp);
    if (!same_color(*fa, *fp)) ++blurred;
    ++n;
  }
  EXPECT_FALSE(b->next_deferred());
  EXPECT_EQ(n, 9u);
  EXPECT_GT(blurred, 0u) << "no frame was blurred: the test compared nothing";
}

}  // namespace
}  // namespace ifs
