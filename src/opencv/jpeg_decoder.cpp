// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include "jpeg_decoder.hpp"

#include <turbojpeg.h>

#include <memory>

#include <ifs/core/error.hpp>

namespace ifs::detail {

cv::Mat decode_jpeg(const std::vector<unsigned char>& jpeg, const std::string& path, bool grey_out) {
  std::unique_ptr<void, int (*)(tjhandle)> h(tjInitDecompress(), &tjDestroy);
  if (!h) throw InputError(path, "cannot start the JPEG decoder");
  int w = 0, ht = 0, subsampling = 0, colorspace = 0;
  if (tjDecompressHeader3(h.get(), jpeg.data(), static_cast<unsigned long>(jpeg.size()), &w, &ht, &subsampling,
                          &colorspace) != 0 &&
      tjGetErrorCode(h.get()) == TJERR_FATAL)
    throw InputError(path, std::string("corrupt JPEG header: ") + tjGetErrorStr2(h.get()));
  if (w <= 0 || ht <= 0) throw InputError(path, "corrupt JPEG header: no image size");
  if (colorspace == TJCS_CMYK || colorspace == TJCS_YCCK) return cv::Mat();
  const bool grey = grey_out || colorspace == TJCS_GRAY;
  cv::Mat out(ht, w, grey ? CV_8UC1 : CV_8UC3);
  if (tjDecompress2(h.get(), jpeg.data(), static_cast<unsigned long>(jpeg.size()), out.data, w, int(out.step), ht,
                    grey ? TJPF_GRAY : TJPF_BGR, 0) != 0) {
    const std::string why = tjGetErrorStr2(h.get());
    if (tjGetErrorCode(h.get()) == TJERR_FATAL) throw InputError(path, "cannot decode JPEG: " + why);
    if (why.find("Premature end") != std::string::npos || why.find("premature end") != std::string::npos)
      throw InputError(path, "truncated or damaged JPEG (" + why + ")");
  }
  return out;
}

}  // namespace ifs::detail
