// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Small data-set folders for the folder-source tests, built in a scratch folder from a few
// real frames (never modifying the shared data). Standard library only, so that the CLI
// tests can use it too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_data.hpp"

namespace ifs::test {

namespace fs = std::filesystem;

inline void write_text(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << text;
}

inline std::vector<char> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline void write_bytes(const fs::path& p, const std::vector<char>& b) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out.write(b.data(), std::streamsize(b.size()));
}

/// Copies a file (the copy is writable, unlike the read-only originals).
inline void copy_into(const fs::path& from, const fs::path& to) { write_bytes(to, read_bytes(from)); }

/// Replaces `p` by its first `fraction` of bytes.
inline void truncate_file(const fs::path& p, double fraction) {
  std::vector<char> b = read_bytes(p);
  b.resize(std::size_t(double(b.size()) * fraction));
  write_bytes(p, b);
}

/// A binary 16-bit PGM (big-endian, as the format says) filled with `value`.
inline void write_pgm16(const fs::path& p, int w, int h, std::uint16_t value) {
  std::string s = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n65535\n";
  std::vector<char> b(s.begin(), s.end());
  for (int i = 0; i < w * h; ++i) {
    b.push_back(char(value >> 8));
    b.push_back(char(value & 0xFF));
  }
  write_bytes(p, b);
}

inline std::string frame_name(int i, const std::string& what) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "frame-%06d.%s", i, what.c_str());
  return buf;
}

/// The first `n` frames of 7scenes-seq (color, depth, pose) and its camera-intrinsics.txt.
inline fs::path make_7scenes(const std::string& name, int n = 3) {
  const fs::path dst = scratch(name), src = data("7scenes-seq");
  for (int i = 0; i < n; ++i)
    for (const char* what : {"color.jpg", "depth.png", "pose.txt"})
      copy_into(src / frame_name(i, what), dst / frame_name(i, what));
  copy_into(src / "camera-intrinsics.txt", dst / "camera-intrinsics.txt");
  return dst;
}

/// A TUM folder from the two tum-fr2desk-pair frames: rgb/ and depth/ images, rgb.txt and
/// depth.txt with made-up timestamps (depth 5 ms after each rgb frame), in folder `sub` of
/// the scratch folder `name` (so tests can name it like a TUM download).
inline fs::path make_tum(const std::string& name, const std::string& sub = "tum") {
  const fs::path dst = scratch(name) / sub, src = data("tum-fr2desk-pair");
  copy_into(src / "1.png", dst / "rgb" / "1.000000.png");
  copy_into(src / "2.png", dst / "rgb" / "2.000000.png");
  copy_into(src / "1_depth.png", dst / "depth" / "1.005000.png");
  copy_into(src / "2_depth.png", dst / "depth" / "2.005000.png");
  write_text(dst / "rgb.txt",
             "# color images\n# file: 'made up'\ntimestamp filename\n"
             "1.000000 rgb/1.000000.png\n2.000000 rgb/2.000000.png\n");
  write_text(dst / "depth.txt",
             "# depth maps\n# file: 'made up'\n# timestamp filename\n"
             "1.005000 depth/1.005000.png\n2.005000 depth/2.005000.png\n");
  return dst;
}

/// A copy of a pose-list data set (kinect-5-wide or icl-nuim-5).
inline fs::path make_pose_list(const std::string& name, const std::string& set = "kinect-5-wide") {
  const fs::path dst = scratch(name), src = data(set);
  for (const auto& e : fs::recursive_directory_iterator(src)) {
    if (!e.is_regular_file() || e.path().filename() == "SOURCE.txt") continue;
    copy_into(e.path(), dst / fs::relative(e.path(), src));
  }
  return dst;
}

}  // namespace ifs::test
