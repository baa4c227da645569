// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// cv::Mat <-> ifs::Frame without copies.
#include <cstdint>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <ifs/opencv/cv_adaptors.hpp>

namespace ifs {
namespace {

PinholeIntrinsics some_k() {
  PinholeIntrinsics k;
  k.fx = k.fy = 500;
  k.cx = 31.5;
  k.cy = 23.5;
  return k;
}

TEST(CvAdaptors, WrapSharesPixelsAndKeepsThemAlive) {
  Frame f;
  const std::uint8_t* color_px = nullptr;
  const std::uint16_t* depth_px = nullptr;
  {
    cv::Mat bgr(48, 64, CV_8UC3, cv::Scalar(1, 2, 3));
    cv::Mat depth(48, 64, CV_16UC1, cv::Scalar(1500));
    color_px = bgr.ptr<std::uint8_t>();
    depth_px = depth.ptr<std::uint16_t>();
    f = wrap(bgr, depth, 0.001, some_k(), 7, 0.25);
    EXPECT_EQ(f.color.data, color_px);  // no copy
    EXPECT_EQ(f.depth.raw.data, depth_px);
    bgr.at<cv::Vec3b>(5, 6) = cv::Vec3b(9, 8, 7);  // writes show through
  }  // the caller's Mats are gone; the frame's storage still holds the pixels
  ASSERT_TRUE(f.owning());
  EXPECT_EQ(f.index, 7u);
  EXPECT_DOUBLE_EQ(f.timestamp_s, 0.25);
  EXPECT_EQ(f.color_order, ColorOrder::kBGR);
  EXPECT_EQ(f.intrinsics.width, 64);  // size from the image
  EXPECT_EQ(f.intrinsics.height, 48);
  EXPECT_EQ(f.color(6, 5, 0), 9);
  EXPECT_EQ(f.color(0, 0, 2), 3);
  EXPECT_FLOAT_EQ(f.depth.at_m(10, 10), 1.5f);

  const cv::Mat c = color_mat(f), d = depth_mat(f);
  EXPECT_EQ(c.ptr<std::uint8_t>(), color_px);  // views back, still no copy
  EXPECT_EQ(d.ptr<std::uint16_t>(), depth_px);
  EXPECT_EQ(c.type(), CV_8UC3);
  EXPECT_EQ(d.type(), CV_16UC1);
  EXPECT_EQ(c.cols, 64);
  EXPECT_EQ(d.rows, 48);
}

TEST(CvAdaptors, RoiStrideAndFloatDepth) {
  cv::Mat big(100, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat roi = big(cv::Rect(10, 20, 30, 40));
  roi.at<cv::Vec3b>(0, 0) = cv::Vec3b(4, 5, 6);
  cv::Mat depth_m(40, 30, CV_32FC1, cv::Scalar(2.5f));
  const Frame f = wrap(roi, depth_m, 1.0, some_k(), 0, 0.0);
  EXPECT_EQ(f.color.width, 30);
  EXPECT_EQ(f.color.row_stride, 300);  // the parent's row, in elements
  EXPECT_EQ(f.color(0, 0, 1), 5);
  EXPECT_FALSE(f.depth.is_raw());
  EXPECT_FLOAT_EQ(f.depth.at_m(3, 3), 2.5f);
  const cv::Mat back = color_mat(f);
  EXPECT_EQ(back.step[0], big.step[0]);
  EXPECT_EQ(cv::norm(back, roi, cv::NORM_INF), 0.0);
  EXPECT_EQ(depth_mat(f).type(), CV_32FC1);
}

TEST(CvAdaptors, RejectsWrongTypes) {
  const cv::Mat gray(4, 4, CV_8UC1), depth(4, 4, CV_16UC1), bgr(4, 4, CV_8UC3), d8(4, 4, CV_8UC1);
  EXPECT_THROW(wrap(gray, depth, 0.001, some_k(), 0, 0.0), InvalidArgument);
  EXPECT_THROW(wrap(bgr, d8, 0.001, some_k(), 0, 0.0), InvalidArgument);
  EXPECT_NO_THROW(wrap(bgr, depth, 0.001, some_k(), 0, 0.0));
  const Frame empty = wrap(cv::Mat(), cv::Mat(), 0.001, some_k(), 0, 0.0);
  EXPECT_TRUE(color_mat(empty).empty());
  EXPECT_TRUE(depth_mat(empty).empty());
}

}  // namespace
}  // namespace ifs
