// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The libdeflate PNG decoder (src/opencv/png_decoder.hpp, internal): pixel for pixel what
// OpenCV decodes, on real 7-Scenes depth, on PNGs OpenCV writes with every filter choice, and a
// clear error for a corrupt file.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <ifs/core/error.hpp>

#include "../../src/opencv/png_decoder.hpp"
#include "../test_data.hpp"
#include "image_test_util.hpp"

namespace ifs {
namespace {

using test::same_pixels;
using test::bytes_of;

TEST(PngDecoder, SevenScenesDepthDecodesAsOpenCvDecodesIt) {
  for (int i : {0, 1, 250, 999}) {
    char name[40];
    std::snprintf(name, sizeof name, "frame-%06d.depth.png", i);
    const std::vector<unsigned char> png = bytes_of(test::data("7scenes-seq") / name);
    const cv::Mat ours = detail::decode_png(png, name);
    ASSERT_FALSE(ours.empty()) << name;
    EXPECT_EQ(ours.type(), CV_16UC1);
    EXPECT_TRUE(same_pixels(ours, cv::imdecode(png, cv::IMREAD_UNCHANGED))) << name;
  }
}

// Images of every kind it takes (16-bit and 8-bit grey, RGB), written by OpenCV at every
// compression strategy (each picks its row filters differently), decode to the same pixels.
TEST(PngDecoder, EveryKindAndFilterDecodesAsOpenCvDecodesIt) {
  cv::Mat depth(37, 53, CV_16UC1), grey(37, 53, CV_8UC1), bgr(37, 53, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(depth, cv::RNG::UNIFORM, 0, 65536);
  rng.fill(grey, cv::RNG::UNIFORM, 0, 256);
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
  for (int y = 0; y < 37; ++y)  // smooth parts too, where Sub, Up, Average and Paeth pay
    for (int x = 0; x < 20; ++x) {
      depth.at<std::uint16_t>(y, x) = std::uint16_t(1000 + 7 * x + 3 * y);
      grey.at<std::uint8_t>(y, x) = std::uint8_t(x + y);
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(std::uint8_t(x), std::uint8_t(y), std::uint8_t(x + y));
    }
  for (const cv::Mat* m : {&depth, &grey, &bgr})
    for (int strategy : {cv::IMWRITE_PNG_STRATEGY_DEFAULT, cv::IMWRITE_PNG_STRATEGY_FILTERED,
                         cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY, cv::IMWRITE_PNG_STRATEGY_RLE,
                         cv::IMWRITE_PNG_STRATEGY_FIXED})
      for (int level : {0, 1, 9}) {
        std::vector<unsigned char> png;
        ASSERT_TRUE(cv::imencode(".png", *m, png, {cv::IMWRITE_PNG_STRATEGY, strategy, cv::IMWRITE_PNG_COMPRESSION, level}));
        const cv::Mat ours = detail::decode_png(png, "x.png");
        ASSERT_FALSE(ours.empty());
        EXPECT_TRUE(same_pixels(ours, *m)) << "type " << m->type() << " strategy " << strategy << " level " << level;
      }
}

// Kinds it leaves to OpenCV: an empty result, not an error.
TEST(PngDecoder, OtherKindsAreLeftToTheCaller) {
  cv::Mat bgra(8, 8, CV_8UC4, cv::Scalar(1, 2, 3, 4)), rgb16(8, 8, CV_16UC3, cv::Scalar(1, 2, 3));
  for (const cv::Mat* m : {&bgra, &rgb16}) {
    std::vector<unsigned char> png;
    ASSERT_TRUE(cv::imencode(".png", *m, png));
    EXPECT_TRUE(detail::decode_png(png, "x.png").empty());
  }
}

std::string error_of(const std::vector<unsigned char>& png) {
  try {
    detail::decode_png(png, "depth/17.png");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PngDecoder, ACorruptFileIsAnErrorNamingIt) {
  const std::vector<unsigned char> good = bytes_of(test::data("7scenes-seq") / "frame-000000.depth.png");
  std::vector<unsigned char> bad = good;
  bad[good.size() / 2] ^= 0x40;  // inside the image data: the chunk's CRC no longer matches
  EXPECT_NE(error_of(bad).find("depth/17.png"), std::string::npos);
  EXPECT_NE(error_of(bad).find("CRC"), std::string::npos) << error_of(bad);
  bad.assign(good.begin(), good.begin() + std::ptrdiff_t(good.size() / 2));
  EXPECT_NE(error_of(bad).find("truncated"), std::string::npos) << error_of(bad);
  bad.assign(good.begin(), good.begin() + 7);
  EXPECT_NE(error_of(bad).find("signature"), std::string::npos) << error_of(bad);
  // A valid CRC over a corrupt compressed stream, and over a wrong row filter, are errors too.
  cv::Mat m(4, 4, CV_16UC1, cv::Scalar(300));
  std::vector<unsigned char> png;
  ASSERT_TRUE(cv::imencode(".png", m, png, {cv::IMWRITE_PNG_COMPRESSION, 0}));  // stored: bytes as they are
  auto fix_crcs = [](std::vector<unsigned char>& p) {
    for (std::size_t at = 8; at + 12 <= p.size();) {
      const std::uint32_t len = std::uint32_t(p[at]) << 24 | std::uint32_t(p[at + 1]) << 16 | std::uint32_t(p[at + 2]) << 8 | p[at + 3];
      std::uint32_t c = 0xFFFFFFFFu;  // CRC-32 of type and data
      for (std::size_t i = at + 4; i < at + 8 + len; ++i) {
        c ^= p[i];
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
      }
      c ^= 0xFFFFFFFFu;
      for (int k = 0; k < 4; ++k) p[at + 8 + len + std::size_t(k)] = std::uint8_t(c >> (24 - 8 * k));
      at += len + 12;
    }
  };
  std::size_t idat = 0;  // the first IDAT chunk's data
  for (std::size_t i = 8; i + 4 <= png.size(); ++i)
    if (std::string(png.begin() + std::ptrdiff_t(i), png.begin() + std::ptrdiff_t(i) + 4) == "IDAT") {
      idat = i + 4;
      break;
    }
  ASSERT_GT(idat, 0u);
  ASSERT_EQ(png[idat + 2] & 0x06, 0);  // a stored block: the pixel bytes follow its 5-byte header
  // The first row's filter byte: after the zlib header (2) and the stored block header (5).
  std::vector<unsigned char> filter = png;
  filter[idat + 2 + 5] = 9;
  const std::size_t stored = std::size_t(png[idat + 3]) | std::size_t(png[idat + 4]) << 8;  // LEN, little-endian
  std::uint32_t a = 1, b = 0;  // the zlib stream's Adler-32 of the stored bytes, after them
  for (std::size_t i = 0; i < stored; ++i) {
    a = (a + filter[idat + 7 + i]) % 65521u;
    b = (b + a) % 65521u;
  }
  const std::uint32_t adler = b << 16 | a;
  for (int k = 0; k < 4; ++k) filter[idat + 7 + stored + std::size_t(k)] = std::uint8_t(adler >> (24 - 8 * k));
  fix_crcs(filter);
  EXPECT_NE(error_of(filter).find("filter type 9"), std::string::npos) << error_of(filter);
  std::vector<unsigned char> stream = png;
  stream[idat] = 0x00;  // the zlib header's compression method
  fix_crcs(stream);
  EXPECT_NE(error_of(stream).find("cannot be inflated"), std::string::npos) << error_of(stream);
}

}  // namespace
}  // namespace ifs
