// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// open_oni on the real Kinect v1 recording and on damaged or unusual files.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/core/error.hpp>
#include <ifs/openni2/oni.hpp>

#include "oni_test_util.hpp"
#include "test_data.hpp"

namespace ifs {
namespace {

namespace fs = std::filesystem;
using test::data;
using test::scratch;

std::string kinect() { return data("oni/kinect-v1-12frames.oni").string(); }

/// The message of the InputError that `f` throws ("" and a test failure when it throws none).
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no error";
  return {};
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(OniSource, PlaysTheKinectRecording) {
  auto src = open_oni(kinect());
  EXPECT_EQ(src->kind(), "oni");
  ASSERT_TRUE(src->size());
  EXPECT_EQ(*src->size(), 12u);
  EXPECT_DOUBLE_EQ(src->fps(), 30.0);
  EXPECT_EQ(src->ground_truth(), nullptr);

  std::vector<Frame> frames;
  while (auto f = src->next()) frames.push_back(*f);
  ASSERT_EQ(frames.size(), 12u);

  float min_all = std::numeric_limits<float>::max(), max_all = 0.0f, min_first = min_all, max_first = 0.0f;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    EXPECT_TRUE(f.owning());
    EXPECT_EQ(f.index, i);
    ASSERT_TRUE(f.depth.is_raw());
    EXPECT_EQ(f.depth.width(), 640);
    EXPECT_EQ(f.depth.height(), 480);
    EXPECT_DOUBLE_EQ(f.depth.metres_per_unit, 0.001);
    EXPECT_EQ(f.color.width, 640);
    EXPECT_EQ(f.color.height, 480);
    EXPECT_EQ(f.color.channels, 3);
    EXPECT_EQ(f.color_order, ColorOrder::kRGB);
    if (i > 0) {
      EXPECT_GT(f.timestamp_s, frames[i - 1].timestamp_s);
    }
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u) {
        const float d = f.depth.at_m(u, v);
        if (d <= 0.0f) continue;
        min_all = std::min(min_all, d);
        max_all = std::max(max_all, d);
        if (i == 0) {
          min_first = std::min(min_first, d);
          max_first = std::max(max_first, d);
        }
      }
  }
  // Depth in millimetres: 628-4521 mm in the first frame (the range the data notes give),
  // 626-4581 mm over all 12 frames.
  EXPECT_FLOAT_EQ(min_first, 0.628f);
  EXPECT_FLOAT_EQ(max_first, 4.521f);
  EXPECT_FLOAT_EQ(min_all, 0.626f);
  EXPECT_FLOAT_EQ(max_all, 4.581f);
  // OpenNI's microseconds: the first depth frame is at 11680 us, the last at 378742 us.
  EXPECT_NEAR(frames.front().timestamp_s, 0.011680, 1e-9);
  EXPECT_NEAR(frames.back().timestamp_s, 0.378742, 1e-9);

  // Intrinsics from the depth stream's field of view (58.1 x 45.3 deg recorded).
  const PinholeIntrinsics& k = frames[0].intrinsics;
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_NEAR(k.fx, 640 / (2 * std::tan(1.014469 / 2)), 0.01);
  EXPECT_NEAR(k.fy, 480 / (2 * std::tan(0.789809 / 2)), 0.01);
  EXPECT_DOUBLE_EQ(k.cx, 319.5);

  // The end comes from the frame count: no waiting out a timeout, however often asked.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(src->next());
  EXPECT_FALSE(src->next());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.5);
}

TEST(OniSource, FramesOwnTheirPixelsAndMatchOpenNI2) {
  const test::Played ref = test::play_with_openni(kinect());
  ASSERT_EQ(ref.depth.size(), 12u);
  ASSERT_EQ(ref.color.size(), 12u);
  std::vector<Frame> frames;
  {
    auto src = open_oni(kinect());
    while (auto f = src->next()) frames.push_back(*f);
  }  // source, device and OpenNI2's buffers gone: the frames must still hold their pixels
  ASSERT_EQ(frames.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) {
    const Frame& f = frames[i];
    EXPECT_EQ(std::uint64_t(std::llround(f.timestamp_s * 1e6)), ref.depth[i].timestamp_us);
    EXPECT_EQ(0, std::memcmp(f.depth.raw.data, ref.depth[i].bytes.data(), ref.depth[i].bytes.size())) << i;
    // Color frames come 11.7 ms before their depth frame: the nearest one is the same-numbered one.
    EXPECT_EQ(0, std::memcmp(f.color.data, ref.color[i].bytes.data(), ref.color[i].bytes.size())) << i;
  }
}

TEST(OniSource, TwoSourcesOnOneFilePlayIndependently) {
  // OpenNI2 shares one player between two opens of the same path; each source must get all
  // 12 frames nonetheless, read interleaved.
  auto a = open_oni(kinect());
  auto b = open_oni(kinect());
  auto c = open_oni(data("oni/../oni/kinect-v1-12frames.oni").string());
  std::size_t n = 0;
  while (true) {
    const auto fa = a->next(), fb = b->next(), fc = c->next();
    ASSERT_EQ(bool(fa), bool(fb));
    ASSERT_EQ(bool(fa), bool(fc));
    if (!fa) break;
    EXPECT_EQ(fa->timestamp_s, fb->timestamp_s);
    EXPECT_EQ(fa->timestamp_s, fc->timestamp_s);
    EXPECT_EQ(0, std::memcmp(fa->depth.raw.data, fb->depth.raw.data, 640 * 480 * 2));
    EXPECT_EQ(0, std::memcmp(fa->color.data, fc->color.data, 640 * 480 * 3));
    ++n;
  }
  EXPECT_EQ(n, 12u);
  b.reset();  // a slot freed and taken again
  auto d = open_oni(kinect());
  EXPECT_TRUE(d->next());
}

TEST(OniSource, SourcesInSeveralThreadsGetEveryFrame) {
  // OpenNI2 wakes every thread that ever waited for frames on each new frame, and a wake that
  // finds no frame asks the player for one more (frames got dropped); Debian's OpenNI2 crashes
  // when a thread calls it after an earlier caller thread has exited (the test after this one
  // crashed). Threads that read their own sources at once, and end, must get every frame.
  // (Before the fix: 1 in 3 runs dropped a frame.)
  const test::Played ref = test::play_with_openni(kinect());
  ASSERT_EQ(ref.depth.size(), 12u);
  // Half the threads read a depth-only recording: there every record is a frame of one stream,
  // so an extra frame request would overwrite a frame not yet read.
  const fs::path depth_only = scratch("oni-threads") / "depth.oni";
  test::rerecord_one_stream(kinect(), depth_only.string(), openni::SENSOR_DEPTH);
  std::vector<std::string> errors(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < errors.size(); ++t)
    threads.emplace_back([&, t] {
      try {
        for (int round = 0; round < 3; ++round) {
          auto src = open_oni(t % 2 ? depth_only.string() : kinect());
          std::size_t n = 0;
          while (auto f = src->next()) {
            if (std::memcmp(f->depth.raw.data, ref.depth[n].bytes.data(), 640 * 480 * 2) != 0)
              errors[t] = "depth frame " + std::to_string(n) + " differs";
            ++n;
            std::this_thread::sleep_for(std::chrono::milliseconds(3 * int(t)));  // readers of different pace
          }
          if (n != 12) errors[t] = std::to_string(n) + " frames";
        }
      } catch (const std::exception& e) {
        errors[t] = e.what();
      }
    });
  for (std::thread& th : threads) th.join();
  for (const std::string& e : errors) EXPECT_EQ(e, "");
}

TEST(OniSource, GivenIntrinsicsTakeTheImageSizeWhenTheyHaveNone) {
  OniOptions o;
  PinholeIntrinsics k;
  k.fx = k.fy = 525.0;
  k.cx = 319.5;
  k.cy = 239.5;
  o.intrinsics = k;
  auto src = open_oni(kinect(), o);
  const auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_DOUBLE_EQ(f->intrinsics.fx, 525.0);
  EXPECT_EQ(f->intrinsics.width, 640);
  EXPECT_EQ(f->intrinsics.height, 480);
}

TEST(OniSource, MissingFileNamesIt) {
  const std::string p = (scratch("oni-missing") / "nothing-here.oni").string();
  const std::string e = input_error([&] { open_oni(p); });
  EXPECT_TRUE(contains(e, p)) << e;
  EXPECT_TRUE(contains(e, "no such file")) << e;
}

TEST(OniSource, HeaderOnlyRecordingHasNoFrames) {
  const std::string p = data("oni/header-only-0frames.oni").string();
  const std::string e = input_error([&] { open_oni(p); });
  EXPECT_TRUE(contains(e, p)) << e;
  EXPECT_TRUE(contains(e, "not a playable OpenNI recording or no frames")) << e;
}

TEST(OniSource, TruncatedRecordingIsReportedAsTruncated) {
  const auto all = test::read_bytes(kinect());
  const fs::path p = scratch("oni-truncated") / "first-40-percent.oni";
  test::write_bytes(p, std::vector<char>(all.begin(), all.begin() + std::ptrdiff_t(all.size() * 4 / 10)));
  const std::string e = input_error([&] { open_oni(p.string()); });
  EXPECT_TRUE(contains(e, p.string())) << e;
  EXPECT_TRUE(contains(e, "truncated")) << e;
  EXPECT_TRUE(contains(e, "of the 12 depth frames it declares (the record at byte")) << e;
}

TEST(OniSource, TruncatedRecordingWithoutSeekTablesIsTruncatedToo) {
  // With its seek tables gone (they sit at the end) OpenNI2 opens the 40 % copy and declares
  // 12 frames that it cannot deliver; open_oni says so before any frame is asked for.
  auto all = test::read_bytes(kinect());
  all.resize(all.size() * 4 / 10);
  for (const test::RawRecord& r : test::raw_records(all))
    if (r.type == 0x0D) std::memset(all.data() + r.offset + r.fields_size - 8, 0, 8);  // seek table position
  // A new name each run: OpenNI2 keeps the device of a file it could not finish playing.
  static int run = 0;
  const fs::path p = scratch("oni-truncated-noseek-" + std::to_string(run++)) / "cut.oni";
  test::write_bytes(p, all);
  const test::Played played = test::play_with_openni(p.string(), 1500);
  EXPECT_EQ(played.depth_declared, 12);
  EXPECT_TRUE(played.timed_out);
  EXPECT_LT(played.depth.size(), 12u);
  const std::string e = input_error([&] { open_oni(p.string()); });
  EXPECT_TRUE(contains(e, "truncated: holds " + std::to_string(played.depth.size()) + " of the 12 depth frames"))
      << e;
}

TEST(OniSource, RandomBytesAreNotAnOniFile) {
  const fs::path p = scratch("oni-random") / "noise.oni";
  std::vector<char> noise(100000);
  std::uint32_t x = 12345;
  for (char& c : noise) {
    x = x * 1664525u + 1013904223u;
    c = char(x >> 24);
  }
  test::write_bytes(p, noise);
  const std::string e = input_error([&] { open_oni(p.string()); });
  EXPECT_TRUE(contains(e, p.string())) << e;
  EXPECT_TRUE(contains(e, "not an OpenNI recording")) << e;
  test::write_bytes(p, {});
  EXPECT_TRUE(contains(input_error([&] { open_oni(p.string()); }), "not an OpenNI recording"));
}

TEST(OniSource, CorruptHeaderRecordIsCorrupt) {
  auto all = test::read_bytes(kinect());
  all[100 + 2] ^= 0x5A;  // the magic of the second record (the first is 76 bytes at 24)
  const fs::path p = scratch("oni-corrupt") / "bad-record.oni";
  test::write_bytes(p, all);
  const std::string e = input_error([&] { open_oni(p.string()); });
  EXPECT_TRUE(contains(e, "corrupt OpenNI recording: no valid record at byte 100")) << e;
}

TEST(OniSource, DepthOnlyRecordingGivesFramesWithoutColor) {
  const fs::path p = scratch("oni-depth-only") / "depth.oni";
  test::rerecord_one_stream(kinect(), p.string(), openni::SENSOR_DEPTH);
  auto src = open_oni(p.string());
  ASSERT_TRUE(src->size());
  EXPECT_EQ(*src->size(), 12u);
  std::size_t n = 0;
  float max_m = 0.0f;
  while (auto f = src->next()) {
    EXPECT_TRUE(f->color.empty());
    EXPECT_EQ(f->depth.width(), 640);
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u) max_m = std::max(max_m, f->depth.at_m(u, v));
    ++n;
  }
  EXPECT_EQ(n, 12u);
  EXPECT_FLOAT_EQ(max_m, 4.581f);
}

TEST(OniSource, ColorOnlyRecordingHasNoDepth) {
  const fs::path p = scratch("oni-color-only") / "color.oni";
  test::rerecord_one_stream(kinect(), p.string(), openni::SENSOR_COLOR);
  const std::string e = input_error([&] { open_oni(p.string()); });
  EXPECT_TRUE(contains(e, p.string())) << e;
  EXPECT_TRUE(contains(e, "has no depth stream (it holds color)")) << e;
}

}  // namespace
}  // namespace ifs
