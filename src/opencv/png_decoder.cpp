// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// decode_png: the PNG format (ISO/IEC 15948) for the kinds RGB-D data sets use, the zlib stream
// inflated by libdeflate in one call.
#include "png_decoder.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <libdeflate.h>

#include <ifs/core/error.hpp>

namespace ifs::detail {

namespace {

std::uint32_t be32(const unsigned char* p) {
  return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | std::uint32_t(p[3]);
}

int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

// Undoes the row filters in place: `rows` rows of 1 filter byte + `stride` bytes, `bpp` bytes
// per complete pixel; the unfiltered pixels go to out (stride bytes a row).
void unfilter(const unsigned char* in, std::size_t rows, std::size_t stride, std::size_t bpp, unsigned char* out,
              const std::string& path) {
  const unsigned char* prior = nullptr;
  for (std::size_t y = 0; y < rows; ++y, in += stride + 1) {
    unsigned char* row = out + y * stride;
    const unsigned char* src = in + 1;
    const int type = in[0];
    switch (type) {
      case 0:
        for (std::size_t i = 0; i < stride; ++i) row[i] = src[i];
        break;
      case 1:
        for (std::size_t i = 0; i < stride; ++i) row[i] = std::uint8_t(src[i] + (i >= bpp ? row[i - bpp] : 0));
        break;
      case 2:
        for (std::size_t i = 0; i < stride; ++i) row[i] = std::uint8_t(src[i] + (prior ? prior[i] : 0));
        break;
      case 3:
        for (std::size_t i = 0; i < stride; ++i) {
          const int left = i >= bpp ? row[i - bpp] : 0, up = prior ? prior[i] : 0;
          row[i] = std::uint8_t(src[i] + ((left + up) >> 1));
        }
        break;
      case 4:
        for (std::size_t i = 0; i < stride; ++i) {
          const int left = i >= bpp ? row[i - bpp] : 0, up = prior ? prior[i] : 0;
          const int up_left = (i >= bpp && prior) ? prior[i - bpp] : 0;
          row[i] = std::uint8_t(src[i] + paeth(left, up, up_left));
        }
        break;
      default:
        throw InputError(path, "corrupt PNG: row " + std::to_string(y) + " has filter type " + std::to_string(type) +
                                   " (0-4 exist)");
    }
    prior = row;
  }
}

}  // namespace

cv::Mat decode_png(const std::vector<unsigned char>& png, const std::string& path) {
  static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (png.size() < 8 || !std::equal(signature, signature + 8, png.begin()))
    throw InputError(path, "not a PNG file (no PNG signature)");
  std::uint32_t width = 0, height = 0;
  int bit_depth = 0, color_type = -1;
  std::vector<unsigned char> idat;
  bool header = false, end = false;
  for (std::size_t at = 8; !end;) {
    if (png.size() - at < 12)
      throw InputError(path, "truncated PNG: a chunk ends past the end of the file, at byte " + std::to_string(at));
    const std::uint32_t length = be32(&png[at]);
    const unsigned char* type = &png[at + 4];
    if (length > 0x7FFFFFFFu || length > png.size() - at - 12)
      throw InputError(path, "truncated PNG: a chunk of " + std::to_string(length) + " bytes at byte " +
                                 std::to_string(at) + " runs past the end of the file");
    const unsigned char* data = type + 4;
    const std::uint32_t crc = be32(data + length);
    if (std::uint32_t(libdeflate_crc32(0, type, length + 4)) != crc)
      throw InputError(path, "corrupt PNG: the CRC of the chunk at byte " + std::to_string(at) + " does not match");
    const std::string name(reinterpret_cast<const char*>(type), 4);
    if (!header && name != "IHDR") throw InputError(path, "corrupt PNG: the first chunk is not IHDR");
    if (name == "IHDR") {
      if (header || length != 13) throw InputError(path, "corrupt PNG: a malformed IHDR chunk");
      header = true;
      width = be32(data);
      height = be32(data + 4);
      bit_depth = data[8];
      color_type = data[9];
      if (width == 0 || height == 0 || width > 0x7FFFFFFFu || height > 0x7FFFFFFFu)
        throw InputError(path, "corrupt PNG: image size " + std::to_string(width) + "x" + std::to_string(height));
      if (data[10] != 0 || data[11] != 0) throw InputError(path, "corrupt PNG: unknown compression or filter method");
      const bool ours = data[12] == 0 && ((color_type == 0 && (bit_depth == 8 || bit_depth == 16)) ||
                                          (color_type == 2 && bit_depth == 8));
      if (!ours) return {};  // another kind: the caller's decoder
    } else if (name == "IDAT") {
      idat.insert(idat.end(), data, data + length);
    } else if (name == "IEND") {
      end = true;
    } else if (name == "tRNS" || name == "PLTE") {
      return {};  // transparency (or a suggested palette): the caller's decoder
    } else if (!(type[0] & 0x20)) {
      throw InputError(path, "corrupt PNG: unknown critical chunk '" + name + "'");
    }  // other ancillary chunks (gAMA, pHYs, text...): nothing the pixels need
    at += std::size_t(length) + 12;
  }
  if (idat.empty()) throw InputError(path, "corrupt PNG: no image data (IDAT)");
  const std::size_t channels = color_type == 2 ? 3 : 1, bpp = channels * std::size_t(bit_depth / 8);
  const std::size_t stride = std::size_t(width) * bpp;
  if (std::size_t(width) * height > (std::size_t(1) << 30))
    throw InputError(path, "PNG of " + std::to_string(width) + "x" + std::to_string(height) + " pixels is too large");
  const std::size_t expected = std::size_t(height) * (stride + 1);
  std::vector<unsigned char> raw(expected);
  const std::unique_ptr<libdeflate_decompressor, void (*)(libdeflate_decompressor*)> inflater(
      libdeflate_alloc_decompressor(), libdeflate_free_decompressor);
  if (!inflater) throw std::bad_alloc();
  std::size_t got = 0;
  const libdeflate_result r = libdeflate_zlib_decompress(inflater.get(), idat.data(), idat.size(), raw.data(), expected, &got);
  if (r != LIBDEFLATE_SUCCESS || got != expected)
    throw InputError(path, r == LIBDEFLATE_INSUFFICIENT_SPACE
                               ? "corrupt PNG: more pixel data than " + std::to_string(width) + "x" + std::to_string(height)
                               : r == LIBDEFLATE_SUCCESS || r == LIBDEFLATE_SHORT_OUTPUT
                                     ? "corrupt PNG: less pixel data than " + std::to_string(width) + "x" +
                                           std::to_string(height) + " needs"
                                     : "corrupt PNG: the compressed image data cannot be inflated");
  const int cv_type = bit_depth == 16 ? CV_16UC1 : channels == 3 ? CV_8UC3 : CV_8UC1;
  cv::Mat out(int(height), int(width), cv_type);
  unfilter(raw.data(), height, stride, bpp, out.data, path);  // cv::Mat rows are contiguous here
  if (bit_depth == 16) {  // PNG is big-endian
    for (int y = 0; y < out.rows; ++y) {
      auto* p = out.ptr<std::uint16_t>(y);
      for (int x = 0; x < out.cols; ++x) p[x] = std::uint16_t(p[x] >> 8 | p[x] << 8);
    }
  } else if (channels == 3) {  // RGB -> BGR, OpenCV's order
    for (int y = 0; y < out.rows; ++y) {
      unsigned char* p = out.ptr<unsigned char>(y);
      for (int x = 0; x < out.cols; ++x) std::swap(p[3 * x], p[3 * x + 2]);
    }
  }
  return out;
}

}  // namespace ifs::detail
