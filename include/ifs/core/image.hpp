// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// ImageView (non-owning, strided) and Image (owning, contiguous): interleaved images.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace ifs {

/// A non-owning view of an interleaved image: `channels` values of T per pixel, rows
/// `row_stride` elements apart (>= width * channels). Wraps an OpenCV cv::Mat, a
/// std::vector or a driver buffer without copying; the owner must outlive the view.
template <class T>
struct ImageView {
  T* data = nullptr;
  int width = 0;
  int height = 0;
  int channels = 1;
  std::ptrdiff_t row_stride = 0;  ///< elements (not bytes) from one row to the next

  ImageView() = default;
  ImageView(T* d, int w, int h, int c = 1, std::ptrdiff_t stride = 0)
      : data(d), width(w), height(h), channels(c), row_stride(stride ? stride : std::ptrdiff_t(w) * c) {}

  /// A read-only view of a mutable one.
  template <class U, class = std::enable_if_t<std::is_same_v<const U, T> && !std::is_same_v<U, T>>>
  ImageView(const ImageView<U>& o)  // NOLINT(google-explicit-constructor): like T* -> const T*
      : data(o.data), width(o.width), height(o.height), channels(o.channels), row_stride(o.row_stride) {}

  bool empty() const noexcept { return data == nullptr || width <= 0 || height <= 0; }
  std::size_t pixel_count() const noexcept { return std::size_t(width) * std::size_t(height); }
  T* row(int v) const noexcept { return data + std::ptrdiff_t(v) * row_stride; }
  T& operator()(int u, int v, int c = 0) const noexcept { return row(v)[std::ptrdiff_t(u) * channels + c]; }
};

/// An owning, contiguous interleaved image.
template <class T>
class Image {
 public:
  Image() = default;
  Image(int width, int height, int channels = 1, T fill = T{})
      : pixels_(std::size_t(width) * height * channels, fill), width_(width), height_(height), channels_(channels) {}

  /// Copies a view (whatever its stride) into a contiguous owned image.
  static Image copy_of(ImageView<const T> v) {
    Image im(v.width, v.height, v.channels);
    for (int y = 0; y < v.height; ++y)
      for (int x = 0; x < v.width * v.channels; ++x) im.pixels_[(std::size_t(y) * v.width) * v.channels + x] = v.row(y)[x];
    return im;
  }

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  int channels() const noexcept { return channels_; }
  bool empty() const noexcept { return pixels_.empty(); }
  T* data() noexcept { return pixels_.data(); }
  const T* data() const noexcept { return pixels_.data(); }
  T& operator()(int u, int v, int c = 0) noexcept { return pixels_[(std::size_t(v) * width_ + u) * channels_ + c]; }
  const T& operator()(int u, int v, int c = 0) const noexcept {
    return pixels_[(std::size_t(v) * width_ + u) * channels_ + c];
  }

  ImageView<T> view() noexcept { return {pixels_.data(), width_, height_, channels_}; }
  ImageView<const T> view() const noexcept { return {pixels_.data(), width_, height_, channels_}; }

 private:
  std::vector<T> pixels_;
  int width_ = 0;
  int height_ = 0;
  int channels_ = 1;
};

}  // namespace ifs
