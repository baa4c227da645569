// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <ifs/opencv/image_codec.hpp>

#include <spng.h>
#include <turbojpeg.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "image_signature.hpp"
#include "jpeg_decoder.hpp"
#include "png_decoder.hpp"

#include <ifs/core/error.hpp>

namespace ifs {

namespace {

using Ctx = std::unique_ptr<spng_ctx, void (*)(spng_ctx*)>;

using detail::is_jpeg;
using detail::is_png;
using detail::is_pnm;

void swap_bytes_16(cv::Mat& m) {
  for (int y = 0; y < m.rows; ++y) {
    auto* p = m.ptr<std::uint16_t>(y);
    for (int x = 0; x < m.cols * m.channels(); ++x) p[x] = std::uint16_t((p[x] >> 8) | (p[x] << 8));
  }
}

/// Any PNG through libspng: the kinds ifs's own decoder leaves (palettes, alpha, 16-bit colour,
/// interlacing, bit depths below 8).
cv::Mat decode_png_spng(const std::vector<unsigned char>& b, const std::string& path) {
  Ctx ctx(spng_ctx_new(0), &spng_ctx_free);
  if (!ctx) throw InputError(path, "cannot start the PNG decoder");
  auto check = [&](int e, const char* what) {
    if (e != 0) throw InputError(path, std::string("corrupt PNG (") + what + "): " + spng_strerror(e));
  };
  check(spng_set_png_buffer(ctx.get(), b.data(), b.size()), "buffer");
  spng_ihdr ihdr{};
  check(spng_get_ihdr(ctx.get(), &ihdr), "header");
  spng_trns trns{};
  const bool has_trns = spng_get_trns(ctx.get(), &trns) == 0;
  const bool alpha = ihdr.color_type == SPNG_COLOR_TYPE_GRAYSCALE_ALPHA ||
                     ihdr.color_type == SPNG_COLOR_TYPE_TRUECOLOR_ALPHA ||
                     (ihdr.color_type == SPNG_COLOR_TYPE_INDEXED && has_trns);
  const bool grey = ihdr.color_type == SPNG_COLOR_TYPE_GRAYSCALE;
  const bool deep = ihdr.bit_depth == 16;
  int fmt, type, flags = 0;
  if (grey) {
    fmt = deep ? SPNG_FMT_RAW : SPNG_FMT_G8;
    type = deep ? CV_16UC1 : CV_8UC1;
  } else if (alpha) {
    fmt = deep ? SPNG_FMT_RGBA16 : SPNG_FMT_RGBA8;
    type = deep ? CV_16UC4 : CV_8UC4;
    flags = SPNG_DECODE_TRNS;
  } else {
    fmt = deep ? SPNG_FMT_RAW : SPNG_FMT_RGB8;
    type = deep ? CV_16UC3 : CV_8UC3;
  }
  std::size_t n = 0;
  check(spng_decoded_image_size(ctx.get(), fmt, &n), "header");
  cv::Mat m(int(ihdr.height), int(ihdr.width), type);
  if (n != m.total() * m.elemSize()) throw InputError(path, "corrupt PNG (unexpected image size)");
  check(spng_decode_image(ctx.get(), m.data, n, fmt, flags), "image data");
  if (fmt == SPNG_FMT_RAW && deep) swap_bytes_16(m);  // RAW is big-endian
  if (m.channels() == 3) cv::cvtColor(m, m, cv::COLOR_RGB2BGR);
  if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_RGBA2BGRA);
  return m;
}

/// Binary PGM (P5) or PPM (P6), 8 or 16 bits (big-endian by the format).
cv::Mat decode_pnm(const std::vector<unsigned char>& b, const std::string& path) {
  std::size_t i = 2;
  long long v[3] = {0, 0, 0};
  for (long long& x : v) {
    for (;;) {  // whitespace and comments
      while (i < b.size() && std::isspace(b[i])) ++i;
      if (i < b.size() && b[i] == '#') {
        while (i < b.size() && b[i] != '\n') ++i;
        continue;
      }
      break;
    }
    if (i >= b.size() || !std::isdigit(b[i])) throw InputError(path, "corrupt PNM header");
    while (i < b.size() && std::isdigit(b[i])) {
      x = x * 10 + (b[i++] - '0');
      if (x > (1LL << 24)) throw InputError(path, "corrupt PNM header (image too large)");
    }
  }
  if (i >= b.size() || !std::isspace(b[i]) || v[0] <= 0 || v[1] <= 0 || v[2] <= 0 || v[2] > 65535)
    throw InputError(path, "corrupt PNM header");
  ++i;  // the single whitespace byte before the pixels
  const int channels = b[1] == '6' ? 3 : 1;
  const bool deep = v[2] > 255;
  cv::Mat m(static_cast<int>(v[1]), static_cast<int>(v[0]), CV_MAKETYPE(deep ? CV_16U : CV_8U, channels));
  const std::size_t need = m.total() * m.elemSize();
  if (b.size() - i < need)
    throw InputError(path, "truncated PNM: " + std::to_string(b.size() - i) + " bytes of pixel data, the header (" +
                               std::to_string(v[0]) + "x" + std::to_string(v[1]) + ", maxval " +
                               std::to_string(v[2]) + ") needs " + std::to_string(need));
  std::copy(b.begin() + std::ptrdiff_t(i), b.begin() + std::ptrdiff_t(i + need), m.data);
  if (deep) swap_bytes_16(m);
  if (channels == 3) cv::cvtColor(m, m, cv::COLOR_RGB2BGR);
  return m;
}

}  // namespace

cv::Mat decode_image(const std::vector<unsigned char>& bytes, const std::string& path) {
  if (is_png(bytes)) {
    cv::Mat m = detail::decode_png(bytes, path);  // the kinds RGB-D data sets use, fastest
    return m.empty() ? decode_png_spng(bytes, path) : m;
  }
  if (is_jpeg(bytes)) {
    cv::Mat m = detail::decode_jpeg(bytes, path);
    if (m.empty()) throw InputError(path, "CMYK JPEG images are not supported");
    return m;
  }
  if (is_pnm(bytes)) return decode_pnm(bytes, path);
  throw InputError(path, "cannot decode image: not a PNG, JPEG, binary PGM or PPM file (the formats ifs reads)");
}

cv::Mat decode_image_grey(const std::vector<unsigned char>& bytes, const std::string& path) {
  if (is_jpeg(bytes)) {
    cv::Mat luma = detail::decode_jpeg(bytes, path, /*grey=*/true);
    if (!luma.empty()) return luma;  // else CMYK: decode_image says so
  }
  cv::Mat m = decode_image(bytes, path);
  if (m.depth() == CV_16U) {
    cv::Mat high(m.rows, m.cols, CV_MAKETYPE(CV_8U, m.channels()));
    for (int y = 0; y < m.rows; ++y) {
      const std::uint16_t* p = m.ptr<std::uint16_t>(y);
      std::uint8_t* q = high.ptr<std::uint8_t>(y);
      for (int x = 0; x < m.cols * m.channels(); ++x) q[x] = std::uint8_t(p[x] >> 8);
    }
    m = high;
  }
  if (m.channels() == 1) return m;
  cv::Mat grey;
  grey.create(m.rows, m.cols, CV_8UC1);
  const int ch = m.channels();
  if (!is_png(bytes)) {  // OpenCV's own conversion in its PNM reader: 14-bit weights, rounded
    for (int y = 0; y < m.rows; ++y) {
      const std::uint8_t* p = m.ptr<std::uint8_t>(y);  // BGR
      std::uint8_t* g = grey.ptr<std::uint8_t>(y);
      for (int x = 0; x < m.cols; ++x, p += ch) g[x] = std::uint8_t((1868u * p[0] + 9617u * p[1] + 4899u * p[2] + 8192u) >> 14);
    }
    return grey;
  }
  // libpng's png_do_rgb_to_gray as OpenCV asks for it (png_set_rgb_to_gray(1, 0.299, 0.587)):
  // 15-bit coefficients, applied to the samples made linear by an 8-bit gamma table and
  // re-encoded by another; equal samples are kept as they are.
  static const auto tables = [] {
    std::array<std::array<std::uint8_t, 256>, 2> t{};
    for (int v = 0; v < 256; ++v) {
      t[0][std::size_t(v)] = std::uint8_t(std::floor(255.0 * std::pow(v / 255.0, 2.2) + 0.5));
      t[1][std::size_t(v)] = std::uint8_t(std::floor(255.0 * std::pow(v / 255.0, 1.0 / 2.2) + 0.5));
    }
    return t;
  }();
  const auto& to_linear = tables[0];
  const auto& from_linear = tables[1];
  constexpr std::uint32_t kR = 9797, kG = 19234, kB = 32768 - kR - kG;
  for (int y = 0; y < m.rows; ++y) {
    const std::uint8_t* p = m.ptr<std::uint8_t>(y);  // BGR(A)
    std::uint8_t* g = grey.ptr<std::uint8_t>(y);
    for (int x = 0; x < m.cols; ++x, p += ch) {
      const std::uint8_t b = p[0], gr = p[1], r = p[2];
      g[x] = (r == gr && r == b) ? r
                                 : from_linear[(kR * to_linear[r] + kG * to_linear[gr] + kB * to_linear[b] + 16384) >> 15];
    }
  }
  return grey;
}

std::vector<unsigned char> encode_png(const cv::Mat& image, int compression) {
  if (compression < 0 || compression > 9) throw InvalidArgument("encode_png: compression must be in 0..9");
  const int depth = image.depth(), ch = image.channels();
  if (image.empty() || (depth != CV_8U && depth != CV_16U) || !(ch == 1 || ch == 3 || (ch == 4 && depth == CV_8U)))
    throw InvalidArgument("encode_png: the image must be 8-bit with 1, 3 or 4 channels or 16-bit with 1 or 3");
  cv::Mat m;  // PNG's channel order, RGB(A); SPNG_FMT_PNG takes 16-bit samples host-endian
  if (ch == 3)
    cv::cvtColor(image, m, cv::COLOR_BGR2RGB);
  else if (ch == 4)
    cv::cvtColor(image, m, cv::COLOR_BGRA2RGBA);
  else
    m = image.isContinuous() ? image : image.clone();
  Ctx ctx(spng_ctx_new(SPNG_CTX_ENCODER), &spng_ctx_free);
  if (!ctx) throw std::runtime_error("encode_png: cannot start the PNG encoder");
  auto check = [](int e) {
    if (e != 0) throw std::runtime_error(std::string("encode_png: ") + spng_strerror(e));
  };
  check(spng_set_option(ctx.get(), SPNG_ENCODE_TO_BUFFER, 1));
  check(spng_set_option(ctx.get(), SPNG_IMG_COMPRESSION_LEVEL, compression));
  spng_ihdr ihdr{};
  ihdr.width = std::uint32_t(m.cols);
  ihdr.height = std::uint32_t(m.rows);
  ihdr.bit_depth = std::uint8_t(depth == CV_16U ? 16 : 8);
  ihdr.color_type = std::uint8_t(ch == 1 ? SPNG_COLOR_TYPE_GRAYSCALE
                                         : ch == 3 ? SPNG_COLOR_TYPE_TRUECOLOR : SPNG_COLOR_TYPE_TRUECOLOR_ALPHA);
  check(spng_set_ihdr(ctx.get(), &ihdr));
  check(spng_encode_image(ctx.get(), m.data, m.total() * m.elemSize(), SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE));
  std::size_t len = 0;
  int e = 0;
  std::unique_ptr<void, void (*)(void*)> buf(spng_get_png_buffer(ctx.get(), &len, &e), &std::free);
  check(e);
  if (!buf) throw std::runtime_error("encode_png: no output");
  const auto* p = static_cast<const unsigned char*>(buf.get());
  return std::vector<unsigned char>(p, p + len);
}

std::vector<unsigned char> encode_jpeg(const cv::Mat& image, int quality) {
  if (quality < 1 || quality > 100) throw InvalidArgument("encode_jpeg: quality must be in 1..100");
  if (image.empty() || (image.type() != CV_8UC3 && image.type() != CV_8UC1))
    throw InvalidArgument("encode_jpeg: the image must be 8-bit BGR or grey");
  std::unique_ptr<void, int (*)(tjhandle)> h(tjInitCompress(), &tjDestroy);
  if (!h) throw std::runtime_error("encode_jpeg: cannot start the JPEG encoder");
  const bool grey = image.channels() == 1;
  unsigned char* out = nullptr;
  unsigned long len = 0;
  const int e = tjCompress2(h.get(), image.data, image.cols, int(image.step), image.rows, grey ? TJPF_GRAY : TJPF_BGR,
                            &out, &len, grey ? TJSAMP_GRAY : TJSAMP_420, quality, 0);
  std::unique_ptr<unsigned char, void (*)(unsigned char*)> owned(out, &tjFree);
  if (e != 0) throw std::runtime_error(std::string("encode_jpeg: ") + tjGetErrorStr2(h.get()));
  return std::vector<unsigned char>(out, out + len);
}

}  // namespace ifs
