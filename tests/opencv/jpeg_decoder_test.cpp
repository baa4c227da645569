// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The JPEG decoder behind the folder sources (src/opencv/jpeg_decoder.cpp, TurboJPEG): the pixels
// OpenCV's decoder gives, and a damaged JPEG refused naming the file (the reliability issue's
// defect 11: OpenCV returned it with a libjpeg warning that named no file).
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <ifs/core/error.hpp>
#include <ifs/opencv/cv_adaptors.hpp>

#include "../../src/opencv/jpeg_decoder.hpp"
#include "../test_data.hpp"
#include "image_test_util.hpp"

namespace ifs {
namespace {

namespace fs = std::filesystem;

using test::bytes_of;
using test::same_pixels;

TEST(JpegDecoder, SevenScenesColourDecodesAsOpenCvDecodesIt) {
  for (const char* n : {"000000", "000250", "000999"}) {
    const fs::path p = test::data("7scenes-seq") / (std::string("frame-") + n + ".color.jpg");
    const std::vector<unsigned char> b = bytes_of(p);
    const cv::Mat ours = detail::decode_jpeg(b, p.string());
    const cv::Mat cv = cv::imdecode(b, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(ours.type(), CV_8UC3) << p;
    EXPECT_TRUE(same_pixels(ours, cv)) << p;
  }
  // A greyscale JPEG: one channel, as OpenCV gives it.
  cv::Mat grey(48, 64, CV_8UC1);
  cv::randu(grey, 0, 255);
  std::vector<unsigned char> g;
  ASSERT_TRUE(cv::imencode(".jpg", grey, g));
  const cv::Mat ours = detail::decode_jpeg(g, "grey.jpg");
  ASSERT_EQ(ours.type(), CV_8UC1);
  EXPECT_TRUE(same_pixels(ours, cv::imdecode(g, cv::IMREAD_UNCHANGED)));
}

TEST(JpegDecoder, AJpegDamagedMidStreamIsAnErrorNamingTheFile) {
  const fs::path src = test::data("7scenes-seq") / "frame-000000.color.jpg";
  std::vector<unsigned char> b = bytes_of(src);
  // The first third of the file, then the end-of-image marker: the header and the first rows
  // of the entropy-coded data, then nothing (check_jpeg's end marker test passes).
  b.resize(b.size() / 3);
  b.push_back(0xFF);
  b.push_back(0xD9);
  const fs::path p = test::scratch("jpeg_damaged") / "frame-000000.color.jpg";
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
  ASSERT_FALSE(cv::imdecode(b, cv::IMREAD_UNCHANGED).empty()) << "OpenCV returns the damaged image";
  try {
    read_color_mat(p.string());
    FAIL() << "a damaged JPEG decoded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), p.string());
    EXPECT_NE(std::string(e.what()).find("truncated or damaged JPEG"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ifs
