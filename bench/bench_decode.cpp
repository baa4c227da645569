// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// The frame decoders side by side on the same files: OpenCV's imdecode and ifs's own PNG
// decoder (libdeflate; what the folder sources use for PNG) against libturbojpeg (JPEG colour: accurate and fast DCT, and decoding to grey or at half
// scale, which is all that feature extraction needs) and libspng (16-bit PNG depth), in memory,
// so that the figures are decoding alone. Prints a markdown table of milliseconds per image.
//
//   ifs_bench_decode [SEVEN_SCENES_DIR] [FRAMES]   (default: the data folder's 7scenes-seq, 300)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <spng.h>
#include <turbojpeg.h>

#include "../src/opencv/png_decoder.hpp"

namespace {

using Bytes = std::vector<unsigned char>;

Bytes slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

// Median over `rounds` of the milliseconds per image of `decode` over every image.
double ms_per_image(const std::vector<Bytes>& images, const std::function<void(const Bytes&)>& decode, int rounds = 5) {
  std::vector<double> t;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const Bytes& b : images) decode(b);
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
                double(images.size()));
  }
  std::nth_element(t.begin(), t.begin() + rounds / 2, t.end());
  return t[std::size_t(rounds / 2)];
}

void check(bool ok, const char* what) {
  if (!ok) throw std::runtime_error(std::string("decoding failed: ") + what);
}

}  // namespace

int main(int argc, char** argv) try {
  const std::string dir = argc > 1 ? argv[1] : std::string(IFS_BENCH_DATA_DIR) + "/7scenes-seq";
  const int frames = argc > 2 ? std::stoi(argv[2]) : 300;
  std::vector<Bytes> jpg, png;
  for (int i = 0; i < frames; ++i) {
    char stem[32];
    std::snprintf(stem, sizeof stem, "/frame-%06d", i);
    jpg.push_back(slurp(dir + stem + ".color.jpg"));
    png.push_back(slurp(dir + stem + ".depth.png"));
  }
  std::vector<unsigned char> out(640 * 480 * 3);
  tjhandle tj = tjInitDecompress();
  check(tj != nullptr, "tjInitDecompress");
  auto turbo = [&](int format, int flags, int scale) {
    return [&, format, flags, scale](const Bytes& b) {
      int w = 0, h = 0, sub = 0, space = 0;
      check(tjDecompressHeader3(tj, b.data(), b.size(), &w, &h, &sub, &space) == 0, "JPEG header");
      w /= scale;
      h /= scale;
      out.resize(std::size_t(w) * std::size_t(h) * 3);
      check(tjDecompress2(tj, b.data(), b.size(), out.data(), w, 0, h, format, flags) == 0, "libturbojpeg");
    };
  };
  auto spng = [&](bool check_crc) {
    return [&, check_crc](const Bytes& b) {
      spng_ctx* ctx = spng_ctx_new(0);
      if (!check_crc) spng_set_crc_action(ctx, SPNG_CRC_USE, SPNG_CRC_USE);
      spng_set_png_buffer(ctx, b.data(), b.size());
      std::size_t n = 0;
      check(spng_decoded_image_size(ctx, SPNG_FMT_RAW, &n) == 0, "PNG header");
      out.resize(n);
      const int e = spng_decode_image(ctx, out.data(), n, SPNG_FMT_RAW, 0);
      spng_ctx_free(ctx);
      check(e == 0, "libspng");
    };
  };
  struct Row {
    const char* image;
    const char* decoder;
    double ms;
  };
  std::vector<Row> rows = {
      {"colour JPEG 640x480", "OpenCV imdecode (BGR)", ms_per_image(jpg, [](const Bytes& b) { check(!cv::imdecode(b, cv::IMREAD_COLOR).empty(), "OpenCV"); })},
      {"colour JPEG 640x480", "OpenCV imdecode (grey)", ms_per_image(jpg, [](const Bytes& b) { check(!cv::imdecode(b, cv::IMREAD_GRAYSCALE).empty(), "OpenCV"); })},
      {"colour JPEG 640x480", "libturbojpeg (BGR, accurate DCT)", ms_per_image(jpg, turbo(TJPF_BGR, 0, 1))},
      {"colour JPEG 640x480", "libturbojpeg (BGR, fast DCT)", ms_per_image(jpg, turbo(TJPF_BGR, TJFLAG_FASTDCT, 1))},
      {"colour JPEG 640x480", "libturbojpeg (grey, fast DCT)", ms_per_image(jpg, turbo(TJPF_GRAY, TJFLAG_FASTDCT, 1))},
      {"colour JPEG 640x480", "libturbojpeg (BGR, half scale)", ms_per_image(jpg, turbo(TJPF_BGR, TJFLAG_FASTDCT, 2))},
      {"depth PNG 16-bit 640x480", "OpenCV imdecode", ms_per_image(png, [](const Bytes& b) { check(!cv::imdecode(b, cv::IMREAD_UNCHANGED).empty(), "OpenCV"); })},
      {"depth PNG 16-bit 640x480", "ifs (libdeflate)", ms_per_image(png, [](const Bytes& b) { check(!ifs::detail::decode_png(b, "png").empty(), "ifs"); })},
      {"depth PNG 16-bit 640x480", "libspng", ms_per_image(png, spng(true))},
      {"depth PNG 16-bit 640x480", "libspng (no CRC check)", ms_per_image(png, spng(false))},
  };
  tjDestroy(tj);
  std::printf("%d frames of %s, in memory, median of 5 rounds\n\n| image | decoder | ms per image |\n|---|---|---|\n", frames,
              dir.c_str());
  for (const Row& r : rows) std::printf("| %s | %s | %.2f |\n", r.image, r.decoder, r.ms);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "ifs_bench_decode: %s\n", e.what());
  return 1;
}
