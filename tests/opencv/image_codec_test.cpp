// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// ifs's own image codec (image_codec.hpp: libdeflate, libspng, TurboJPEG, PNM by hand), which
// replaced OpenCV's imgcodecs in the library and the tool: checked against imgcodecs itself,
// which this test links, on real data and on images of every supported kind.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/core/error.hpp>
#include <ifs/opencv/image_codec.hpp>

#include "../test_data.hpp"
#include "image_test_util.hpp"

namespace ifs {
namespace {

namespace fs = std::filesystem;

using test::bytes_of;
using test::same_pixels;

cv::Mat noise(int type, std::uint64_t seed) {
  cv::Mat m(37, 53, type);  // odd sizes: no row padding hides a stride error
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, m.depth() == CV_16U ? 65536 : 256);
  return m;
}

TEST(ImageCodec, RealFilesDecodeAsOpenCvDecodesThem) {
  // 7-Scenes JPEG colour and 16-bit PNG depth, Kinect 16-bit big-endian PGM depth, NYU PPM
  // colour and PGM depth: the pixels cv::imread gives, type included.
  const std::vector<fs::path> files = {
      test::data("7scenes-seq") / "frame-000000.color.jpg",
      test::data("7scenes-seq") / "frame-000000.depth.png",
      test::data("kinect-5-wide") / "depth" / "1.pgm",
      test::data("kinect-5-wide") / "color" / "1.png",
      test::data("open3d-testdata") / "RGBD" / "other_formats" / "NYU_color.ppm",
      test::data("open3d-testdata") / "RGBD" / "other_formats" / "NYU_depth.pgm",
  };
  for (const fs::path& p : files) {
    SCOPED_TRACE(p.string());
    const cv::Mat theirs = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(theirs.empty());
    EXPECT_TRUE(same_pixels(decode_image(bytes_of(p), p.string()), theirs));
  }
}

TEST(ImageCodec, GreyIsOpenCvsGrey) {
  // The colour-registration measurement reads colour as grey: the pixels
  // cv::imdecode(IMREAD_GRAYSCALE) gives, on JPEG, colour PNG and PPM data and a 16-bit PNG.
  for (const fs::path& p : {test::data("7scenes-seq") / "frame-000000.color.jpg",
                            test::data("kinect-5-wide") / "color" / "1.png",
                            test::data("kinect-5-wide") / "color" / "4.png",
                            test::data("open3d-testdata") / "RGBD" / "other_formats" / "NYU_color.ppm",
                            test::data("7scenes-seq") / "frame-000000.depth.png"}) {
    SCOPED_TRACE(p.string());
    const std::vector<unsigned char> b = bytes_of(p);
    const cv::Mat theirs = cv::imdecode(b, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(theirs.empty());
    const cv::Mat ours = decode_image_grey(b, p.string());
    ASSERT_EQ(ours.type(), CV_8UC1);
    EXPECT_TRUE(same_pixels(ours, theirs)) << cv::norm(ours, theirs, cv::NORM_INF);
  }
}

TEST(ImageCodec, PngOfEveryKindRoundTripsThroughOpenCv) {
  // Ours written, OpenCV's read back; OpenCV's written (grey+alpha, RGBA, 16-bit colour go to
  // libspng, the rest to ifs's decoder), ours read back.
  int k = 0;
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3}) {
    SCOPED_TRACE(type);
    const cv::Mat m = noise(type, std::uint64_t(++k));
    for (int level : {0, 1, 6, 9}) {
      const std::vector<unsigned char> png = encode_png(m, level);
      EXPECT_TRUE(same_pixels(cv::imdecode(png, cv::IMREAD_UNCHANGED), m)) << "level " << level;
    }
    std::vector<unsigned char> theirs;
    ASSERT_TRUE(cv::imencode(".png", m, theirs));
    EXPECT_TRUE(same_pixels(decode_image(theirs, "theirs.png"), m));
  }
  // A view into a larger image (rows not contiguous).
  const cv::Mat big = noise(CV_16UC1, 9);
  const cv::Mat view = big(cv::Rect(3, 2, 20, 30));
  EXPECT_TRUE(same_pixels(cv::imdecode(encode_png(view), cv::IMREAD_UNCHANGED), view));
}

TEST(ImageCodec, JpegIsOpenCvsJpegAtTheSameQuality) {
  // A real frame: ours encoded, decoded by OpenCV and by ifs to the same pixels, close to the
  // original at quality 95 and further at 50; the grey kind too.
  const fs::path p = test::data("7scenes-seq") / "frame-000100.color.jpg";
  const cv::Mat bgr = cv::imread(p.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty());
  double err[2];
  int i = 0;
  for (int quality : {95, 50}) {
    const std::vector<unsigned char> jpg = encode_jpeg(bgr, quality);
    const cv::Mat back = cv::imdecode(jpg, cv::IMREAD_COLOR);
    ASSERT_FALSE(back.empty());
    EXPECT_TRUE(same_pixels(decode_image(jpg, "ours.jpg"), back));
    err[i++] = cv::norm(back, bgr, cv::NORM_L1) / double(bgr.total() * 3);
  }
  EXPECT_LT(err[0], 3.0);
  EXPECT_GT(err[1], err[0]);
  cv::Mat grey;
  cv::extractChannel(bgr, grey, 1);
  const cv::Mat g = decode_image(encode_jpeg(grey, 90), "grey.jpg");
  EXPECT_EQ(g.type(), CV_8UC1);
  EXPECT_LT(cv::norm(g, grey, cv::NORM_L1) / double(grey.total()), 3.0);
}

TEST(ImageCodec, BadInputAndBadArgumentsAreClearErrors) {
  // A BMP header, a TIFF header, nothing: an InputError naming the file and the formats read.
  for (const std::vector<unsigned char>& b : {std::vector<unsigned char>{'B', 'M', 0, 0, 0, 0},
                                              std::vector<unsigned char>{'I', 'I', 42, 0, 8, 0, 0, 0},
                                              std::vector<unsigned char>{}}) {
    try {
      decode_image(b, "/data/x.img");
      ADD_FAILURE() << "decoded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "/data/x.img");
      EXPECT_NE(e.message().find("cannot decode image: not a PNG, JPEG, binary PGM or PPM"), std::string::npos)
          << e.message();
    }
  }
  // A truncated PPM.
  const std::vector<unsigned char> ppm = {'P', '6', '\n', '4', ' ', '4', '\n', '2', '5', '5', '\n', 1, 2, 3};
  EXPECT_THROW(decode_image(ppm, "t.ppm"), InputError);
  EXPECT_THROW(encode_png(cv::Mat(4, 4, CV_32FC1, cv::Scalar(0))), InvalidArgument);
  EXPECT_THROW(encode_png(cv::Mat(4, 4, CV_16UC4, cv::Scalar(0))), InvalidArgument);
  EXPECT_THROW(encode_png(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)), 10), InvalidArgument);
  EXPECT_THROW(encode_jpeg(cv::Mat(4, 4, CV_16UC1, cv::Scalar(0))), InvalidArgument);
  EXPECT_THROW(encode_jpeg(cv::Mat(4, 4, CV_8UC3, cv::Scalar(0)), 0), InvalidArgument);
  EXPECT_THROW(encode_png(cv::Mat()), InvalidArgument);
}

}  // namespace
}  // namespace ifs
