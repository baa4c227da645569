// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Checked image reading: the file is read once into memory, checked for truncation (OpenCV
// decodes a truncated JPEG partially and says so only on stderr) and decoded once.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/core/error.hpp>
#include <ifs/opencv/cv_adaptors.hpp>
#include <ifs/opencv/image_codec.hpp>

#include "image_signature.hpp"

namespace ifs {

namespace {

namespace fs = std::filesystem;

std::vector<unsigned char> read_bytes(const std::string& path) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) throw InputError(path, "image file cannot be accessed: " + ec.message());
  if (ec || !fs::exists(st)) throw InputError(path, "image file does not exist");
  if (fs::is_directory(st)) throw InputError(path, "image path is a folder, not a file");
  if (!fs::is_regular_file(st)) throw InputError(path, "image path is not a regular file");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InputError(path, "cannot open image file");
  // One read straight into the buffer when the size is known; then whatever is left.
  std::vector<unsigned char> bytes;
  const auto size = fs::file_size(path, ec);
  std::size_t n = 0;
  if (!ec && size > 0) {
    bytes.resize(std::size_t(size));
    n = std::fread(bytes.data(), 1, bytes.size(), f.get());
    bytes.resize(n);
  }
  unsigned char buf[4096];
  while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) bytes.insert(bytes.end(), buf, buf + n);
  if (std::ferror(f.get())) throw InputError(path, "cannot read image file");
  if (bytes.empty()) throw InputError(path, "image file is empty");
  return bytes;
}

/// The size without the zero or whitespace padding some writers append after the end marker.
std::size_t size_without_padding(const std::vector<unsigned char>& b) {
  std::size_t n = b.size();
  while (n > 0 &&
         (b[n - 1] == 0x00 || b[n - 1] == ' ' || b[n - 1] == '\t' || b[n - 1] == '\r' || b[n - 1] == '\n'))
    --n;
  return n;
}

void check_jpeg(const std::vector<unsigned char>& b, const std::string& path) {
  const std::size_t n = size_without_padding(b);
  const bool eoi = n >= 4 && b[n - 2] == 0xFF && b[n - 1] == 0xD9;
  if (!eoi)
    throw InputError(path,
                     "truncated or corrupt JPEG: no end-of-image marker (FF D9) at the end of the file");
}

void check_png(const std::vector<unsigned char>& b, const std::string& path) {
  static const unsigned char iend[8] = {'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};  // type and CRC
  const std::size_t n = size_without_padding(b);
  bool ok = n >= 8 + 12;  // signature, IEND chunk
  for (std::size_t i = 0; ok && i < 8; ++i) ok = b[n - 8 + i] == iend[i];
  if (!ok) throw InputError(path, "truncated or corrupt PNG: no IEND chunk at the end of the file");
}

void check_complete(const std::vector<unsigned char>& b, const std::string& path) {
  if (detail::is_jpeg(b)) return check_jpeg(b, path);
  if (detail::is_png(b)) return check_png(b, path);
  // A binary PNM's pixel bytes are checked as it is decoded (decode_image); other formats:
  // decode_image names the file and the formats it reads.
}

cv::Mat decode(const std::string& path) {
  const std::vector<unsigned char> bytes = read_bytes(path);
  check_complete(bytes, path);
  return decode_image(bytes, path);
}

std::string describe(const cv::Mat& m) {
  std::string d;
  switch (m.depth()) {
    case CV_8U:
      d = "8-bit";
      break;
    case CV_8S:
      d = "signed 8-bit";
      break;
    case CV_16U:
      d = "16-bit";
      break;
    case CV_16S:
      d = "signed 16-bit";
      break;
    case CV_32S:
      d = "32-bit integer";
      break;
    case CV_32F:
      d = "32-bit float";
      break;
    case CV_64F:
      d = "64-bit float";
      break;
    default:
      d = "unusual depth";
      break;
  }
  return d + " " + std::to_string(m.channels()) + "-channel";
}

}  // namespace

cv::Mat read_color_mat(const std::string& path) {
  cv::Mat m = decode(path);
  if (m.depth() != CV_8U)
    throw InputError(path, "color image must be 8-bit, found " + describe(m) + " (a depth image?)");
  switch (m.channels()) {
    case 3:
      return m;
    case 1: {
      cv::Mat bgr;
      cv::cvtColor(m, bgr, cv::COLOR_GRAY2BGR);
      return bgr;
    }
    case 4: {
      cv::Mat bgr;
      cv::cvtColor(m, bgr, cv::COLOR_BGRA2BGR);
      return bgr;
    }
    default:
      throw InputError(path, "color image must have 1, 3 or 4 channels, found " + describe(m));
  }
}

cv::Mat read_depth_mat(const std::string& path) {
  cv::Mat m = decode(path);
  if (m.type() != CV_16UC1)
    throw InputError(path, "depth image must be 16-bit single-channel, found " + describe(m));
  return m;
}

}  // namespace ifs
