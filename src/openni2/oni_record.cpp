// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `record_oni`: a live OpenNI2 device (Kinect and the like) recorded with openni::Recorder.
#include <chrono>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>

#include <OpenNI.h>

#include <ifs/openni2/oni.hpp>

#include "oni_format.hpp"

namespace ifs {

namespace {

/// How long a live device may go without a depth frame before recording gives up [ms].
constexpr int kLiveFrameTimeoutMs = 5000;

/// Closes what was opened, in order, however recording ends.
struct LiveSession {
  openni::Device device;
  openni::VideoStream depth, color;
  openni::Recorder recorder;

  ~LiveSession() {
    if (recorder.isValid()) {
      recorder.stop();
      recorder.destroy();
    }
    for (openni::VideoStream* s : {&color, &depth})
      if (s->isValid()) {
        s->stop();
        s->destroy();
      }
    if (device.isValid()) device.close();
  }
};

std::size_t record_here(const std::string& path, std::size_t frame_count, const std::function<bool()>& stop,
                        const std::function<void(std::size_t, double)>& on_frame) {
  oni_detail::ensure_openni();
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  const char* kNoDevice =
      "no OpenNI2 device found: connect a Kinect (or another OpenNI2 / PrimeSense camera), "
      "check that it has power and that this user may access it over USB";
  if (devices.getSize() == 0) throw std::runtime_error(kNoDevice);

  LiveSession s;
  if (s.device.open(openni::ANY_DEVICE) != openni::STATUS_OK) {
    const std::string e = oni_detail::openni_error();
    throw std::runtime_error(std::string(kNoDevice) + (e.empty() ? "" : " (OpenNI2: " + e + ")"));
  }
  if (s.depth.create(s.device, openni::SENSOR_DEPTH) != openni::STATUS_OK)
    throw std::runtime_error("the OpenNI2 device has no depth stream: " + oni_detail::openni_error());
  const bool has_color =
      s.device.hasSensor(openni::SENSOR_COLOR) && s.color.create(s.device, openni::SENSOR_COLOR) == openni::STATUS_OK;
  if (has_color && s.device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR))
    s.device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);

  if (s.recorder.create(path.c_str()) != openni::STATUS_OK)
    throw std::runtime_error("cannot record to '" + path + "': " + oni_detail::openni_error());
  if (s.recorder.attach(s.depth, false) != openni::STATUS_OK ||
      (has_color && s.recorder.attach(s.color, true) != openni::STATUS_OK))
    throw std::runtime_error("cannot record to '" + path + "': " + oni_detail::openni_error());
  if (s.depth.start() != openni::STATUS_OK || (has_color && s.color.start() != openni::STATUS_OK))
    throw std::runtime_error("the OpenNI2 device does not start streaming: " + oni_detail::openni_error());
  if (s.recorder.start() != openni::STATUS_OK)
    throw std::runtime_error("cannot record to '" + path + "': " + oni_detail::openni_error());
  // Recorder::start only queues a message to the recorder's thread; frames that come before it
  // is handled are not recorded. Let it start, and drop what came meanwhile.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  {
    openni::VideoFrameRef stale;
    int ready = -1;
    openni::VideoStream* first[] = {&s.depth};
    if (openni::OpenNI::waitForAnyStream(first, 1, &ready, 0) == openni::STATUS_OK) s.depth.readFrame(&stale);
  }

  std::size_t n = 0;
  openni::VideoStream* streams[] = {&s.depth};
  while (frame_count == 0 || n < frame_count) {
    if (stop && stop()) break;
    int ready = -1;
    if (openni::OpenNI::waitForAnyStream(streams, 1, &ready, kLiveFrameTimeoutMs) != openni::STATUS_OK)
      throw std::runtime_error("the OpenNI2 device sent no depth frame for " + std::to_string(kLiveFrameTimeoutMs / 1000) +
                               " s after " + std::to_string(n) + " frames");
    openni::VideoFrameRef f;
    if (s.depth.readFrame(&f) != openni::STATUS_OK) continue;
    if (on_frame) on_frame(n, double(f.getTimestamp()) * 1e-6);  // OpenNI's microseconds
    ++n;
  }
  return n;
}

}  // namespace

std::size_t record_oni(const std::string& path, std::size_t frame_count, const std::function<bool()>& stop,
                       const std::function<void(std::size_t, double)>& on_frame) {
  std::size_t n = 0;
  oni_detail::run_on_playback_thread([&] { n = record_here(path, frame_count, stop, on_frame); });
  return n;
}

}  // namespace ifs
