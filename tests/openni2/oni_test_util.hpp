// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Helpers of the ONI tests: a 7-Scenes reader of their own (independent of ifs::opencv's),
// in-memory sources, playback straight through the OpenNI2 API, and byte surgery on files.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <OpenNI.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/core/frame.hpp>
#include <ifs/pipeline/frame_source.hpp>

#include "../../src/openni2/oni_format.hpp"  // ifs's OpenNI2 playback thread, for the tests too
#include "test_data.hpp"

namespace ifs::test {

inline std::string frame_name(std::size_t i, const char* what) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "frame-%06zu.%s", i, what);
  return buf;
}

/// The first `count` frames of the 7-Scenes folder, read with cv::imread: color JPEG (as RGB),
/// 16-bit millimetre depth, fx = fy = 585, cx = 320, cy = 240, timestamps i / 30 s.
class SevenScenesFrames final : public FrameSource {
 public:
  explicit SevenScenesFrames(std::size_t count) : count_(count) {}
  std::optional<Frame> next() override {
    if (i_ >= count_) return std::nullopt;
    const auto dir = data("7scenes-seq");
    const cv::Mat bgr = cv::imread((dir / frame_name(i_, "color.jpg")).string(), cv::IMREAD_COLOR);
    const cv::Mat depth = cv::imread((dir / frame_name(i_, "depth.png")).string(), cv::IMREAD_ANYDEPTH);
    if (bgr.empty() || depth.empty() || depth.type() != CV_16UC1) throw std::runtime_error("7-Scenes frame unreadable");
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    FramePixels px;
    px.color = Image<std::uint8_t>::copy_of(ImageView<const std::uint8_t>(rgb.data, rgb.cols, rgb.rows, 3));
    px.depth_raw = Image<std::uint16_t>::copy_of(
        ImageView<const std::uint16_t>(depth.ptr<std::uint16_t>(), depth.cols, depth.rows, 1));
    PinholeIntrinsics k;
    k.fx = k.fy = 585.0;
    k.cx = 320.0;
    k.cy = 240.0;
    k.width = 640;
    k.height = 480;
    const std::size_t i = i_++;
    return make_owning_frame(std::move(px), ColorOrder::kRGB, 0.001, k, i, double(i) / 30.0);
  }
  std::optional<std::size_t> size() const override { return count_; }
  std::string kind() const override { return "7scenes-test"; }
  double fps() const override { return 30.0; }

 private:
  std::size_t count_;
  std::size_t i_ = 0;
};

/// Frames held in memory.
class VectorSource final : public FrameSource {
 public:
  explicit VectorSource(std::vector<Frame> frames, double fps = 0.0) : frames_(std::move(frames)), fps_(fps) {}
  std::optional<Frame> next() override {
    if (i_ >= frames_.size()) return std::nullopt;
    return frames_[i_++];
  }
  std::optional<std::size_t> size() const override { return frames_.size(); }
  std::string kind() const override { return "memory"; }
  double fps() const override { return fps_; }

 private:
  std::vector<Frame> frames_;
  double fps_;
  std::size_t i_ = 0;
};

/// What OpenNI2 itself plays back from a file, read through its own API.
struct Played {
  struct Picture {
    std::uint64_t timestamp_us = 0;
    int frame_index = 0;
    int width = 0, height = 0;
    std::vector<std::uint8_t> bytes;  // rows packed, no stride padding
  };
  int depth_declared = -1, color_declared = -1;
  openni::VideoMode depth_mode, color_mode;
  float hfov = 0.0f, vfov = 0.0f;
  int max_depth_value = 0;
  std::vector<Picture> depth, color;
  bool timed_out = false;

  const std::uint16_t* depth_pixels(std::size_t i) const {
    return reinterpret_cast<const std::uint16_t*>(depth[i].bytes.data());
  }
};

/// Lets OpenNI2's player thread come to rest after the last frame request, then closes.
/// (The player walks its stream list without a lock between records; destroying a stream
/// while it does so crashes. Playback with repeat on ends blocked on the next frame request.)
inline void close_playback(openni::Device& dev, std::vector<openni::VideoStream*> streams) {
  for (openni::VideoStream* s : streams) s->stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  for (openni::VideoStream* s : streams) s->destroy();
  dev.close();
}

/// Plays `path` through the OpenNI2 API (manual stepping) and keeps every frame. The counts
/// come from PlaybackControl::getNumberOfFrames; a wait that times out ends it (a truncated
/// file: its device and streams are then left open, see below).
inline Played play_with_openni_here(const std::string& path, int timeout_ms) {
  using namespace openni;
  if (OpenNI::initialize() != STATUS_OK) throw std::runtime_error("OpenNI2 does not initialise");
  // No OpenNI::shutdown(): ifs holds OpenNI2 for the process.
  Played p;
  // On the heap: a truncated file leaves OpenNI2's player thread spinning on read errors, and
  // no stream can be destroyed safely under it; it is then stopped and left alone.
  auto* devp = new Device;
  Device& dev = *devp;
  if (dev.open(path.c_str()) != STATUS_OK) throw std::runtime_error("OpenNI2 cannot open " + path);
  PlaybackControl* pc = dev.getPlaybackControl();
  pc->setSpeed(-1.0f);
  pc->setRepeatEnabled(true);  // the counts end the playback; see close_playback
  auto* dp = new VideoStream;
  auto* cp = new VideoStream;
  VideoStream &d = *dp, &c = *cp;
  std::vector<VideoStream*> streams;
  if (dev.hasSensor(SENSOR_DEPTH) && d.create(dev, SENSOR_DEPTH) == STATUS_OK) {
    streams.push_back(&d);
    p.depth_declared = pc->getNumberOfFrames(d);
    p.depth_mode = d.getVideoMode();
    p.hfov = d.getHorizontalFieldOfView();
    p.vfov = d.getVerticalFieldOfView();
    p.max_depth_value = d.getMaxPixelValue();
  }
  if (dev.hasSensor(SENSOR_COLOR) && c.create(dev, SENSOR_COLOR) == STATUS_OK) {
    streams.push_back(&c);
    p.color_declared = pc->getNumberOfFrames(c);
    p.color_mode = c.getVideoMode();
  }
  for (VideoStream* s : streams) s->start();
  // Until each stream has played its declared frames: the playback repeats, and one stream can
  // run ahead of the other under load (its repeats are dropped here), so the counts end it.
  const int want_depth = std::max(0, p.depth_declared), want_color = std::max(0, p.color_declared);
  const int total = want_depth + want_color;
  for (int k = 0; k < 4 * total && (int(p.depth.size()) < want_depth || int(p.color.size()) < want_color); ++k) {
    int ready = -1;
    if (OpenNI::waitForAnyStream(streams.data(), int(streams.size()), &ready, timeout_ms) != STATUS_OK) {
      p.timed_out = true;
      break;
    }
    VideoFrameRef f;
    streams[std::size_t(ready)]->readFrame(&f);
    const bool is_depth = f.getSensorType() == SENSOR_DEPTH;
    if (int((is_depth ? p.depth : p.color).size()) >= (is_depth ? want_depth : want_color)) continue;
    Played::Picture pic;
    pic.timestamp_us = f.getTimestamp();
    pic.frame_index = f.getFrameIndex();
    pic.width = f.getWidth();
    pic.height = f.getHeight();
    const int bpp = is_depth ? 2 : 3;
    pic.bytes.resize(std::size_t(pic.width) * pic.height * bpp);
    for (int y = 0; y < pic.height; ++y)
      std::memcpy(pic.bytes.data() + std::size_t(y) * pic.width * bpp,
                  static_cast<const std::uint8_t*>(f.getData()) + std::size_t(y) * f.getStrideInBytes(),
                  std::size_t(pic.width) * bpp);
    (is_depth ? p.depth : p.color).push_back(std::move(pic));
  }
  if (p.timed_out) {
    for (VideoStream* s : streams) s->stop();  // the player thread then idles; never freed,
    // but kept reachable (so LeakSanitizer does not count them as leaks)
    struct Abandoned {
      Device* device;
      VideoStream *depth, *color;
    };
    static auto* abandoned = new std::vector<Abandoned>;
    abandoned->push_back({devp, dp, cp});
    return p;
  }
  close_playback(dev, streams);
  delete dp;
  delete cp;
  delete devp;
  return p;
}

/// Plays `path` through the OpenNI2 API (see play_with_openni_here), on ifs's OpenNI2 playback
/// thread: OpenNI2 wakes every thread that ever waited for frames on each new frame, and a
/// wait woken so asks for one frame more than it reads (frames then get overwritten). All the
/// waiting in this test process happens on that one thread, as ifs does it.
inline Played play_with_openni(const std::string& path, int timeout_ms = 5000) {
  Played p;
  oni_detail::run_on_playback_thread([&] { p = play_with_openni_here(path, timeout_ms); });
  return p;
}

inline void rerecord_one_stream_here(const std::string& from, const std::string& to, openni::SensorType sensor) {
  using namespace openni;
  if (OpenNI::initialize() != STATUS_OK) throw std::runtime_error("OpenNI2 does not initialise");
  Device dev;
  if (dev.open(from.c_str()) != STATUS_OK) throw std::runtime_error("OpenNI2 cannot open " + from);
  PlaybackControl* pc = dev.getPlaybackControl();
  pc->setSpeed(-1.0f);
  pc->setRepeatEnabled(true);
  VideoStream s;
  if (s.create(dev, sensor) != STATUS_OK) throw std::runtime_error("no such stream");
  const int n = pc->getNumberOfFrames(s);
  {
    Recorder r;
    if (r.create(to.c_str()) != STATUS_OK || r.attach(s, true) != STATUS_OK) throw std::runtime_error("no recorder");
    s.start();
    r.start();
    // Recorder::start only queues a message to its own thread: frames that come before that
    // thread has handled it are not recorded.
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    VideoStream* streams[] = {&s};
    for (int k = 0; k < n; ++k) {
      int ready = -1;
      if (OpenNI::waitForAnyStream(streams, 1, &ready, 5000) != STATUS_OK) throw std::runtime_error("no frame");
      VideoFrameRef f;
      s.readFrame(&f);
    }
    r.stop();
    r.destroy();  // writes the seek table and the end record
  }
  close_playback(dev, {&s});
}

/// Records one stream of an .oni file to a new .oni file with OpenNI2's own Recorder
/// (a depth-only or color-only recording as OpenNI2 writes it), on the playback thread.
inline void rerecord_one_stream(const std::string& from, const std::string& to, openni::SensorType sensor) {
  oni_detail::run_on_playback_thread([&] { rerecord_one_stream_here(from, to, sensor); });
}

inline std::vector<char> read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void write_bytes(const std::filesystem::path& p, const std::vector<char>& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(b.data(), std::streamsize(b.size()));
}

inline std::uint32_t u32_at(const std::vector<char>& b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

/// One record of an .oni file (version 1.0.1.0 layout: 28-byte record headers).
struct RawRecord {
  std::size_t offset, fields_size, payload_size;
  std::uint32_t type, node;
};

/// The records of an .oni file up to its END record (or the first one cut off).
inline std::vector<RawRecord> raw_records(const std::vector<char>& b) {
  std::vector<RawRecord> out;
  std::size_t off = 24;
  while (off + 28 <= b.size() && u32_at(b, off) == 0x0052494E) {
    RawRecord r{off, u32_at(b, off + 12), u32_at(b, off + 16), u32_at(b, off + 4), u32_at(b, off + 8)};
    if (off + r.fields_size + r.payload_size > b.size()) break;
    out.push_back(r);
    off += r.fields_size + r.payload_size;
    if (r.type == 0x0B) break;
  }
  return out;
}

}  // namespace ifs::test
