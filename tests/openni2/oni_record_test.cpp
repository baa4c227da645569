// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// record_oni without a device: a clear error, promptly, and no file left behind.
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include <OpenNI.h>

#include <ifs/openni2/oni.hpp>

#include "test_data.hpp"

namespace ifs {
namespace {

TEST(OniRecord, NoDeviceIsAClearErrorNotAHang) {
  ASSERT_EQ(openni::OpenNI::initialize(), openni::STATUS_OK);
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  if (devices.getSize() > 0) GTEST_SKIP() << "a live OpenNI2 device is connected";

  const auto out = test::scratch("oni-record") / "live.oni";
  const auto t0 = std::chrono::steady_clock::now();
  try {
    record_oni(out.string(), 10);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("no OpenNI2 device found: connect a Kinect", 0), 0u) << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace ifs
