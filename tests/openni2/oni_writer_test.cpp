// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// write_oni: files that OpenNI2 itself plays back, checked through the OpenNI2 API.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/core/error.hpp>
#include <ifs/openni2/oni.hpp>
#include <ifs/pipeline/decorators.hpp>

#include "oni_test_util.hpp"
#include "test_data.hpp"

namespace ifs {
namespace {

namespace fs = std::filesystem;
using test::data;
using test::scratch;
using test::VectorSource;

/// Mean absolute difference and PSNR [dB] of two 8-bit images of n bytes.
std::pair<double, double> compare_8bit(const std::uint8_t* a, const std::uint8_t* b, std::size_t n) {
  double sad = 0.0, sse = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = double(a[i]) - double(b[i]);
    sad += std::abs(d);
    sse += d * d;
  }
  const double mse = sse / double(n);
  return {sad / double(n), mse > 0.0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : 1e9};
}

// The acceptance test: 7-Scenes frames 0-99 to .oni, played back by OpenNI2 itself.
TEST(OniWriter, SevenScenesRoundTripThroughOpenNI2) {
  const fs::path out = scratch("oni-7scenes") / "first100.oni";
  test::SevenScenesFrames source(100);
  std::vector<std::pair<std::size_t, std::optional<std::size_t>>> calls;
  const std::size_t n = write_oni(source, out.string(), {},
                                  [&](std::size_t i, std::optional<std::size_t> total) { calls.emplace_back(i, total); });
  EXPECT_EQ(n, 100u);
  ASSERT_EQ(calls.size(), 100u);
  EXPECT_EQ(calls.back().first, 100u);
  EXPECT_EQ(calls.back().second, std::optional<std::size_t>(100));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));

  const test::Played p = test::play_with_openni(out.string());
  EXPECT_EQ(p.depth_declared, 100);
  EXPECT_EQ(p.color_declared, 100);
  EXPECT_FALSE(p.timed_out);
  ASSERT_EQ(p.depth.size(), 100u);
  ASSERT_EQ(p.color.size(), 100u);
  EXPECT_EQ(p.depth_mode.getResolutionX(), 640);
  EXPECT_EQ(p.depth_mode.getResolutionY(), 480);
  EXPECT_EQ(p.depth_mode.getFps(), 30);
  EXPECT_EQ(p.depth_mode.getPixelFormat(), openni::PIXEL_FORMAT_DEPTH_1_MM);
  EXPECT_EQ(p.color_mode.getResolutionX(), 640);
  EXPECT_EQ(p.color_mode.getFps(), 30);
  EXPECT_EQ(p.color_mode.getPixelFormat(), openni::PIXEL_FORMAT_RGB888);
  // Field of view from fx = fy = 585 on 640 x 480.
  EXPECT_NEAR(p.hfov, 2.0 * std::atan(320.0 / 585.0), 1e-6);
  EXPECT_NEAR(p.vfov, 2.0 * std::atan(240.0 / 585.0), 1e-6);

  const fs::path dir = data("7scenes-seq");
  double worst_mad = 0.0, worst_psnr = 1e9;
  for (std::size_t i = 0; i < 100; ++i) {
    const cv::Mat depth = cv::imread((dir / test::frame_name(i, "depth.png")).string(), cv::IMREAD_ANYDEPTH);
    const cv::Mat bgr = cv::imread((dir / test::frame_name(i, "color.jpg")).string(), cv::IMREAD_COLOR);
    ASSERT_EQ(depth.type(), CV_16UC1);
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    ASSERT_TRUE(depth.isContinuous() && rgb.isContinuous());

    // Timestamps: frame i at i / 30 s, within 1 us; frames numbered from 1 per stream.
    EXPECT_LE(std::abs(double(p.depth[i].timestamp_us) - double(i) * 1e6 / 30.0), 1.0) << i;
    EXPECT_EQ(p.color[i].timestamp_us, p.depth[i].timestamp_us) << i;
    EXPECT_EQ(p.depth[i].frame_index, int(i + 1));
    EXPECT_EQ(p.color[i].frame_index, int(i + 1));

    // Depth: 16zT is lossless, so identical to the PNG.
    ASSERT_EQ(p.depth[i].bytes.size(), std::size_t(640 * 480 * 2));
    EXPECT_EQ(0, std::memcmp(p.depth[i].bytes.data(), depth.data, p.depth[i].bytes.size())) << "depth frame " << i;

    // Color: JPEG again (quality 100, the default). Tolerance: mean absolute difference < 3 gray levels and
    // PSNR > 30 dB against the decoded source JPEG, per frame.
    ASSERT_EQ(p.color[i].bytes.size(), std::size_t(640 * 480 * 3));
    const auto [mad, psnr] = compare_8bit(p.color[i].bytes.data(), rgb.data, p.color[i].bytes.size());
    EXPECT_LT(mad, 3.0) << "color frame " << i;
    EXPECT_GT(psnr, 30.0) << "color frame " << i;
    worst_mad = std::max(worst_mad, mad);
    worst_psnr = std::min(worst_psnr, psnr);
  }
  RecordProperty("worst_color_mean_abs_diff", std::to_string(worst_mad));
  RecordProperty("worst_color_psnr_db", std::to_string(worst_psnr));
}

TEST(OniWriter, WrittenFileReadsBackThroughOpenOni) {
  const fs::path out = scratch("oni-7scenes-readback") / "first10.oni";
  test::SevenScenesFrames source(10);
  ASSERT_EQ(write_oni(source, out.string()), 10u);
  auto src = open_oni(out.string());
  EXPECT_EQ(src->size(), std::optional<std::size_t>(10));
  EXPECT_DOUBLE_EQ(src->fps(), 30.0);
  test::SevenScenesFrames again(10);
  std::size_t i = 0;
  while (auto f = src->next()) {
    const auto s = again.next();
    ASSERT_TRUE(s);
    EXPECT_NEAR(f->timestamp_s, double(i) / 30.0, 1e-6);
    EXPECT_NEAR(f->intrinsics.fx, 585.0, 1e-3);  // through a float field of view
    EXPECT_NEAR(f->intrinsics.fy, 585.0, 1e-3);
    EXPECT_EQ(0, std::memcmp(f->depth.raw.data, s->depth.raw.data, 640 * 480 * 2));
    EXPECT_EQ(f->color.width, 640);
    ++i;
  }
  EXPECT_EQ(i, 10u);
}

// A recording's JPEG colour is decoded when a frame's DeferredFrame is called: frames taken
// deferred (decoded out of order) are the frames next() gives, and a stride over the recording
// gives every k-th of them.
TEST(OniWriter, DeferredAndStridedFramesAreTheFramesPlayedInOrder) {
  const fs::path out = scratch("oni-deferred") / "first12.oni";
  test::SevenScenesFrames source(12);
  ASSERT_EQ(write_oni(source, out.string()), 12u);
  std::vector<Frame> played;
  auto a = open_oni(out.string());
  while (auto f = a->next()) played.push_back(std::move(*f));
  ASSERT_EQ(played.size(), 12u);
  auto same = [](const Frame& x, const Frame& y) {
    if (x.index != y.index || x.color.width != y.color.width || x.color.height != y.color.height) return false;
    for (int v = 0; v < x.color.height; ++v)
      if (std::memcmp(x.color.row(v), y.color.row(v), std::size_t(x.color.width) * 3) != 0) return false;
    for (int v = 0; v < x.depth.height(); ++v)
      for (int u = 0; u < x.depth.width(); ++u)
        if (x.depth.raw(u, v) != y.depth.raw(u, v)) return false;
    return true;
  };
  auto b = open_oni(out.string());
  std::vector<DeferredFrame> later;
  while (auto d = b->next_deferred()) later.push_back(std::move(*d));
  ASSERT_EQ(later.size(), 12u);
  for (std::size_t i = later.size(); i-- > 0;) EXPECT_TRUE(same(later[i](), played[i])) << "frame " << i;
  RangeSource strided(open_oni(out.string()), RangeOptions{1, std::size_t(-1), 4});
  std::vector<std::size_t> got;
  while (auto f = strided.next()) {
    EXPECT_TRUE(same(*f, played[f->index])) << "frame " << f->index;
    got.push_back(f->index);
  }
  EXPECT_EQ(got, (std::vector<std::size_t>{1, 5, 9}));
}

/// Depth patterns that exercise every code of the 16zT coder: runs, small and medium steps,
/// jumps across the whole range, 0 and 65535, an odd pixel count.
std::vector<Frame> codec_frames(int w, int h) {
  std::vector<Frame> frames;
  std::uint32_t x = 7;
  auto rnd = [&] {
    x = x * 1664525u + 1013904223u;
    return x >> 8;
  };
  for (int k = 0; k < 5; ++k) {
    FramePixels px;
    px.depth_raw = Image<std::uint16_t>(w, h);
    px.color = Image<std::uint8_t>(w, h, 3);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        std::uint16_t d = 0;
        switch (k) {
          case 0: d = 0; break;                                       // one value: runs only
          case 1: d = std::uint16_t(800 + u * 3 + v * 2); break;      // smooth ramp
          case 2: d = std::uint16_t((u / 7 + v / 5) % 2 ? 0 : 1000 + (rnd() % 40)); break;  // holes, noise
          case 3: d = std::uint16_t(rnd() % 30000 * 2 + (u == 0 ? 1 : 0)); break;           // big jumps
          case 4: d = std::uint16_t((u + v) % 3 == 0 ? 65535 : (u % 11 == 0 ? 0 : 4000 + u)); break;
        }
        px.depth_raw(u, v) = d;
        for (int c = 0; c < 3; ++c) px.color(u, v, c) = std::uint8_t(rnd());
      }
    PinholeIntrinsics kk;
    kk.fx = kk.fy = 100.0;
    kk.cx = w / 2.0;
    kk.cy = h / 2.0;
    kk.width = w;
    kk.height = h;
    frames.push_back(make_owning_frame(std::move(px), ColorOrder::kRGB, 0.001, kk, std::size_t(k), k * 0.04));
  }
  return frames;
}

void expect_lossless(const std::string& path, const std::vector<Frame>& frames) {
  const test::Played p = test::play_with_openni(path);
  ASSERT_EQ(p.depth.size(), frames.size());
  ASSERT_EQ(p.color.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    const std::size_t n = std::size_t(f.depth.width()) * f.depth.height();
    ASSERT_EQ(p.depth[i].bytes.size(), n * 2);
    EXPECT_EQ(0, std::memcmp(p.depth[i].bytes.data(), f.depth.raw.data, n * 2)) << "depth " << i;
    EXPECT_EQ(0, std::memcmp(p.color[i].bytes.data(), f.color.data, n * 3)) << "color " << i;
    EXPECT_EQ(p.depth[i].timestamp_us, std::uint64_t(i) * 40000u);
  }
}

TEST(OniWriter, DepthCodecIsLosslessOnHardPatterns) {
  for (const auto& [w, h] : {std::pair{161, 121}, std::pair{640, 480}}) {
    const auto frames = codec_frames(w, h);
    const fs::path out = scratch("oni-codec") / ("codec-" + std::to_string(w) + ".oni");
    OniWriteOptions o;
    o.jpeg_quality = 0;  // uncompressed RGB888: identical too
    VectorSource src(frames, 25.0);
    ASSERT_EQ(write_oni(src, out.string(), o), 5u);
    expect_lossless(out.string(), frames);
    const test::Played p = test::play_with_openni(out.string());
    EXPECT_EQ(p.depth_mode.getFps(), 25);
    EXPECT_EQ(p.max_depth_value, 65535);  // the largest depth written
  }
}

TEST(OniWriter, UncompressedDepthAndColor) {
  const auto frames = codec_frames(64, 48);
  const fs::path out = scratch("oni-raw") / "raw.oni";
  OniWriteOptions o;
  o.compress_depth = false;
  o.jpeg_quality = 0;
  VectorSource src(frames);
  ASSERT_EQ(write_oni(src, out.string(), o), 5u);
  expect_lossless(out.string(), frames);
  // No fps from the source: from the timestamps (0.04 s apart).
  EXPECT_EQ(test::play_with_openni(out.string()).depth_mode.getFps(), 25);
  // 5 frames of 64 x 48 x (2 + 3) bytes, stored as they are.
  EXPECT_GT(fs::file_size(out), 5u * 64 * 48 * 5);
}

TEST(OniWriter, ConvertsScaledAndMetricDepthToMillimetres) {
  std::vector<Frame> frames;
  const float metres[6] = {0.5f, 1.2345f, std::numeric_limits<float>::quiet_NaN(), -1.0f, 70.0f, 65.535f};
  const std::uint16_t tum[6] = {5000, 12345, 0, 1, 65535, 2};  // 1/5000 m per unit
  const std::uint16_t mm_metres[6] = {500, 1235, 0, 0, 0, 65535};
  const std::uint16_t mm_tum[6] = {1000, 2469, 0, 0, 13107, 0};
  for (int k = 0; k < 2; ++k) {
    FramePixels px;
    px.color = Image<std::uint8_t>(6, 1, 3, 100);
    if (k == 0) {
      px.depth_m = Image<float>(6, 1);
      for (int u = 0; u < 6; ++u) px.depth_m(u, 0) = metres[u];
    } else {
      px.depth_raw = Image<std::uint16_t>(6, 1);
      for (int u = 0; u < 6; ++u) px.depth_raw(u, 0) = tum[u];
    }
    frames.push_back(make_owning_frame(std::move(px), ColorOrder::kBGR, 1.0 / 5000.0, {}, std::size_t(k), k / 30.0));
  }
  const fs::path out = scratch("oni-units") / "units.oni";
  VectorSource src(frames, 30.0);
  ASSERT_EQ(write_oni(src, out.string()), 2u);
  const test::Played p = test::play_with_openni(out.string());
  ASSERT_EQ(p.depth.size(), 2u);
  for (int u = 0; u < 6; ++u) {
    EXPECT_EQ(p.depth_pixels(0)[u], mm_metres[u]) << u;
    EXPECT_EQ(p.depth_pixels(1)[u], mm_tum[u]) << u;
  }
  // No intrinsics: Kinect v1's 57 x 43 degrees.
  EXPECT_NEAR(p.hfov, 57.0 * 3.14159265358979323846 / 180.0, 1e-6);
}

TEST(OniWriter, RewritesTheKinectRecording) {
  const std::string kinect = data("oni/kinect-v1-12frames.oni").string();
  const fs::path out = scratch("oni-rewrite") / "kinect-again.oni";
  auto src = open_oni(kinect);
  ASSERT_EQ(write_oni(*src, out.string()), 12u);
  const test::Played a = test::play_with_openni(kinect), b = test::play_with_openni(out.string());
  ASSERT_EQ(a.depth.size(), 12u);
  ASSERT_EQ(a.color.size(), 12u);
  ASSERT_EQ(b.depth.size(), 12u);
  ASSERT_EQ(b.color.size(), 12u);
  EXPECT_NEAR(b.hfov, a.hfov, 1e-5);
  EXPECT_NEAR(b.vfov, a.vfov, 1e-5);
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(b.depth[i].timestamp_us, a.depth[i].timestamp_us);
    EXPECT_EQ(a.depth[i].bytes, b.depth[i].bytes) << i;
    const auto [mad, psnr] = compare_8bit(a.color[i].bytes.data(), b.color[i].bytes.data(), a.color[i].bytes.size());
    EXPECT_LT(mad, 3.0);
    EXPECT_GT(psnr, 30.0);
  }
}

TEST(OniWriter, CorruptColorFrameIsReportedNotSkipped) {
  // A JPEG payload overwritten with garbage: the container is intact, so the file opens, but
  // OpenNI2 cannot decode that frame and silently goes on with the next one.
  const auto frames = codec_frames(64, 48);
  const fs::path out = scratch("oni-corrupt-jpeg") / "bad-jpeg.oni";
  VectorSource src(frames, 25.0);
  ASSERT_EQ(write_oni(src, out.string()), 5u);
  auto bytes = test::read_bytes(out);
  int color_frames = 0;
  for (const test::RawRecord& r : test::raw_records(bytes))
    if (r.type == 0x0A && r.node == 2 && ++color_frames == 3)
      std::memset(bytes.data() + r.offset + r.fields_size, 0x11, r.payload_size);
  ASSERT_EQ(color_frames, 5);
  test::write_bytes(out, bytes);
  auto oni = open_oni(out.string());
  std::size_t got = 0;
  try {
    while (oni->next()) ++got;
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(out.string()), std::string::npos) << what;
    EXPECT_NE(what.find("corrupt: color frame 3 of 5 cannot be decoded (OpenNI2 went on to frame 4)"), std::string::npos)
        << what;
  }
  EXPECT_EQ(got, 2u);
}

std::uint64_t u64_at(const std::vector<char>& b, std::size_t at) {
  std::uint64_t v;
  std::memcpy(&v, b.data() + at, 8);
  return v;
}

// OpenNI2 2.2's PlaybackControl::seek crashes (also on the real Kinect recording), so the seek
// tables are checked here by their structure: OpenNI2 itself only checks their size at open.
TEST(OniWriter, SeekTablesPointAtTheFrames) {
  const auto frames = codec_frames(32, 24);
  const fs::path out = scratch("oni-seek") / "seek.oni";
  VectorSource src(frames, 25.0);
  ASSERT_EQ(write_oni(src, out.string()), 5u);
  const auto b = test::read_bytes(out);
  const auto records = test::raw_records(b);
  ASSERT_FALSE(records.empty());
  EXPECT_EQ(records.back().type, 0x0Bu);  // END
  EXPECT_EQ(records.back().offset + 28, b.size());
  EXPECT_EQ(u64_at(b, 12), 4u * 40000u);  // header: the largest timestamp [us]
  EXPECT_EQ(test::u32_at(b, 20), 2u);      // header: the largest node id
  int tables = 0;
  for (const test::RawRecord& node : records) {
    if (node.type != 0x0D) continue;  // NODE_ADDED: name, type, codec, frames, min ts, max ts, seek table
    const std::size_t name_len = test::u32_at(b, node.offset + 28);
    const std::size_t f = node.offset + 28 + 4 + name_len;
    EXPECT_EQ(test::u32_at(b, f + 8), 5u) << "frames of node " << node.node;
    EXPECT_EQ(u64_at(b, f + 12), 0u);
    EXPECT_EQ(u64_at(b, f + 20), 4u * 40000u);
    const std::uint64_t table_at = u64_at(b, f + 28);
    const test::RawRecord* table = nullptr;
    for (const test::RawRecord& r : records)
      if (r.offset == table_at) table = &r;
    ASSERT_NE(table, nullptr);
    EXPECT_EQ(table->type, 0x0Eu);
    EXPECT_EQ(table->node, node.node);
    ASSERT_EQ(table->payload_size, 6u * 20u);  // an empty entry 0, then one per frame
    const std::size_t p = table->offset + table->fields_size;
    EXPECT_EQ(u64_at(b, p), 0u);
    for (std::uint32_t k = 1; k <= 5; ++k) {
      const std::size_t e = p + 20 * k;  // timestamp u64, configuration u32, position u64
      const std::uint64_t at = u64_at(b, e + 12);
      ASSERT_LT(at + 40, b.size());
      EXPECT_EQ(test::u32_at(b, at + 4), 0x0Au);  // NEW_DATA
      EXPECT_EQ(test::u32_at(b, at + 8), node.node);
      EXPECT_EQ(u64_at(b, at + 28), u64_at(b, e));          // its timestamp
      EXPECT_EQ(u64_at(b, e), std::uint64_t(k - 1) * 40000u);
      EXPECT_EQ(test::u32_at(b, at + 36), k);              // its frame number
    }
    ++tables;
  }
  EXPECT_EQ(tables, 2);
}

// What a recording that was killed mid-way looks like (OpenNI2's recorder writes its counts,
// seek tables and end record only when it is closed): frames "unknown" (0xFFFFFFFF), no seek
// table, no end, the last record cut short. Its complete frames play.
TEST(OniWriter, UnfinishedRecordingPlaysItsCompleteFrames) {
  const auto frames = codec_frames(32, 24);
  const fs::path out = scratch("oni-unfinished") / "killed.oni";
  VectorSource src(frames, 25.0);
  ASSERT_EQ(write_oni(src, out.string()), 5u);
  auto b = test::read_bytes(out);
  const auto records = test::raw_records(b);
  std::size_t cut = 0;
  int depth_frames = 0;
  for (const test::RawRecord& r : records) {
    if (r.type == 0x0D) {
      const std::size_t f = r.offset + 28 + 4 + test::u32_at(b, r.offset + 28);
      std::memset(b.data() + f + 8, 0xFF, 4);    // frames: unknown
      std::memset(b.data() + f + 20, 0xFF, 8);   // max timestamp: unknown
      std::memset(b.data() + f + 28, 0x00, 8);   // no seek table
    }
    if (r.type == 0x0A && r.node == 1 && ++depth_frames == 5) cut = r.offset + r.fields_size + r.payload_size / 2;
  }
  std::memset(b.data() + 12, 0xFF, 8);  // header max timestamp: unknown
  ASSERT_GT(cut, 0u);
  b.resize(cut);
  test::write_bytes(out, b);

  auto oni = open_oni(out.string());
  EXPECT_EQ(oni->size(), std::optional<std::size_t>(4));
  std::size_t n = 0;
  while (auto f = oni->next()) {
    ASSERT_LT(n, 4u);
    EXPECT_EQ(0, std::memcmp(f->depth.raw.data, frames[n].depth.raw.data, 32 * 24 * 2)) << n;
    EXPECT_EQ(f->color.width, 32);  // JPEG of noise: not compared
    EXPECT_NEAR(f->timestamp_s, 0.04 * double(n), 1e-9);
    ++n;
  }
  EXPECT_EQ(n, 4u);
}

TEST(OniWriter, CorruptLastColorFrameIsReportedNotWaitedForeverOrWrapped) {
  const auto frames = codec_frames(64, 48);
  const fs::path out = scratch("oni-corrupt-last") / "bad-last-jpeg.oni";
  VectorSource src(frames, 25.0);
  ASSERT_EQ(write_oni(src, out.string()), 5u);
  auto bytes = test::read_bytes(out);
  int color_frames = 0;
  for (const test::RawRecord& r : test::raw_records(bytes))
    if (r.type == 0x0A && r.node == 2 && ++color_frames == 5)
      std::memset(bytes.data() + r.offset + r.fields_size, 0x22, r.payload_size);
  test::write_bytes(out, bytes);
  OniOptions o;
  o.frame_timeout_ms = 1000;
  auto oni = open_oni(out.string(), o);
  std::size_t got = 0;
  try {
    while (oni->next()) ++got;
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    // The frame never comes: the file ends (the wait runs out) or OpenNI2 starts over at frame 1.
    const std::string what = e.what();
    const bool waited = what.find("truncated or corrupt: 5 of 5 depth and 4 of 5 color frames arrived") != std::string::npos;
    const bool wrapped = what.find("corrupt: color frame 5 of 5 cannot be decoded") != std::string::npos;
    EXPECT_TRUE(waited || wrapped) << what;
  }
  EXPECT_EQ(got, 4u);
}

TEST(OniWriter, OutputIsDeterministic) {
  const fs::path dir = scratch("oni-deterministic");
  for (const char* name : {"a.oni", "b.oni"}) {
    VectorSource src(codec_frames(40, 30), 25.0);
    ASSERT_EQ(write_oni(src, (dir / name).string()), 5u);
  }
  EXPECT_EQ(test::read_bytes(dir / "a.oni"), test::read_bytes(dir / "b.oni"));
}

TEST(OniWriter, RejectsBadInputAndLeavesNoFile) {
  const fs::path dir = scratch("oni-write-errors");
  const fs::path out = dir / "x.oni";
  {
    VectorSource src(codec_frames(8, 8));
    OniWriteOptions o;
    o.jpeg_quality = 101;
    EXPECT_THROW(write_oni(src, out.string(), o), InvalidArgument);
  }
  {
    VectorSource empty(std::vector<Frame>{});
    EXPECT_THROW(write_oni(empty, out.string()), std::runtime_error);
  }
  {
    auto frames = codec_frames(8, 8);
    auto other = codec_frames(9, 8);
    frames.push_back(other[0]);  // a depth size that changes
    VectorSource src(frames);
    try {
      write_oni(src, out.string());
      ADD_FAILURE() << "no error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("frame 5 (index 0) has no depth or a depth size other than 8x8"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  VectorSource src(codec_frames(8, 8));
  EXPECT_THROW(write_oni(src, (dir / "no-such-folder" / "x.oni").string()), std::runtime_error);
}

}  // namespace
}  // namespace ifs
