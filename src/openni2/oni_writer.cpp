// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `write_oni`: any FrameSource to an .oni file that OpenNI2 plays back. ifs's own writer of the
// OpenNI container (see oni_format.hpp), laid out as OpenNI2's recorder lays it out: per node a
// node-added record, its properties and a state-ready record; a data-begin record per node;
// the frames; per node a node-removed record and a seek table; an end record. The counts,
// timestamps and seek-table positions are patched into the node records at the end.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#ifdef IFS_OPENNI2_WITH_OPENCV
#include <opencv2/core.hpp>
#include <ifs/opencv/image_codec.hpp>
#include <opencv2/imgproc.hpp>
#endif

#include <ifs/core/error.hpp>
#include <ifs/core/frame.hpp>
#include <ifs/openni2/oni.hpp>

#include "oni_format.hpp"
#include "oni_sidecar.hpp"

namespace ifs {

namespace {

namespace fs = std::filesystem;
using namespace oni_detail;

constexpr double kPi = 3.14159265358979323846;

/// Little-endian field bytes.
class Bytes {
 public:
  Bytes& u8(std::uint8_t v) {
    b_.push_back(v);
    return *this;
  }
  Bytes& u16(std::uint16_t v) { return u8(std::uint8_t(v)).u8(std::uint8_t(v >> 8)); }
  Bytes& u32(std::uint32_t v) { return u16(std::uint16_t(v)).u16(std::uint16_t(v >> 16)); }
  Bytes& u64(std::uint64_t v) { return u32(std::uint32_t(v)).u32(std::uint32_t(v >> 32)); }
  Bytes& f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    return u64(bits);
  }
  Bytes& raw(const void* p, std::size_t n) {
    const auto* c = static_cast<const std::uint8_t*>(p);
    b_.insert(b_.end(), c, c + n);
    return *this;
  }
  /// OpenNI's string field: u32 length (terminating NUL included), the characters, NUL.
  Bytes& str(const std::string& s) {
    u32(std::uint32_t(s.size() + 1));
    raw(s.data(), s.size());
    return u8(0);
  }
  const std::vector<std::uint8_t>& data() const noexcept { return b_; }
  std::size_t size() const noexcept { return b_.size(); }

 private:
  std::vector<std::uint8_t> b_;
};

/// The output file: records appended, earlier bytes patched in place.
class RecordFile {
 public:
  /// Writes `path`, naming `shown` in errors.
  RecordFile(const std::string& path, const std::string& shown)
      : path_(shown), out_(path, std::ios::binary | std::ios::trunc) {
    if (!out_)
      throw std::runtime_error("cannot write '" + shown + "': " + std::error_code(errno, std::generic_category()).message());
  }

  std::uint64_t pos() const noexcept { return pos_; }

  void write(const void* p, std::size_t n) {
    out_.write(static_cast<const char*>(p), std::streamsize(n));
    if (!out_) throw std::runtime_error("cannot write '" + path_ + "' (disk full?)");
    pos_ += n;
  }

  /// Appends one record; returns its position.
  std::uint64_t record(std::uint32_t type, std::uint32_t node, const Bytes& fields, const void* payload = nullptr,
                       std::size_t payload_size = 0, std::uint64_t undo = 0) {
    const std::uint64_t at = pos_;
    Bytes h;
    h.u32(kRecordMagic).u32(type).u32(node).u32(std::uint32_t(kRecordHeaderSize + fields.size()));
    h.u32(std::uint32_t(payload_size)).u64(undo);
    write(h.data().data(), h.size());
    if (fields.size()) write(fields.data().data(), fields.size());
    if (payload_size) write(payload, payload_size);
    return at;
  }

  /// A property record; returns the position of its value (for patching).
  std::uint64_t property(std::uint32_t type, std::uint32_t node, const std::string& name, const Bytes& value) {
    Bytes f;
    f.str(name).u32(std::uint32_t(value.size())).raw(value.data().data(), value.size());
    const std::uint64_t at = record(type, node, f);
    return at + kRecordHeaderSize + 4 + name.size() + 1 + 4;
  }
  std::uint64_t int_property(std::uint32_t node, const std::string& name, std::uint64_t v) {
    return property(kIntProperty, node, name, Bytes().u64(v));
  }
  std::uint64_t general_property(std::uint32_t node, const std::string& name, const Bytes& v) {
    return property(kGeneralProperty, node, name, v);
  }

  void patch(std::uint64_t at, const Bytes& b) {
    out_.seekp(std::streamoff(at));
    out_.write(reinterpret_cast<const char*>(b.data().data()), std::streamsize(b.size()));
    out_.seekp(std::streamoff(pos_));
    if (!out_) throw std::runtime_error("cannot write '" + path_ + "'");
  }

  void close() {
    out_.close();
    if (!out_) throw std::runtime_error("cannot write '" + path_ + "'");
  }

 private:
  std::string path_;
  std::ofstream out_;
  std::uint64_t pos_ = 0;
};

/// OpenNI's lossless "16zT" depth codec ("16z with embedded tables"): a table of the distinct
/// values of the frame, then the frame as table indices, coded as differences to the previous
/// index. Stream layout, as OpenNI2's decoder reads it:
///   u16 table size N, N x u16 table, u16 index of the first pixel, then bytes:
///   0x00-0xDF  two 4-bit codes (high first) for two pixels; code c means index -= c - 6
///              (c in 0..12 here); a low code 0xF: the next pixel follows as a "long" value;
///              a low code 0xD: no second pixel (padding at the end)
///   0xE1-0xFE  (byte - 0xE0) pairs of pixels repeating the previous value
///   0xFF       the next pixel follows as a "long" value
///   long value: one byte >= 0x80: index -= byte - 192 (differences -64..63),
///               else two bytes: index = (b0 << 8) | b1 (indices below 0x8000)
class Depth16zT {
 public:
  Depth16zT() : seen_(65536), index_of_(65536) {}

  /// Encodes `n` pixels into `out` (replacing its contents).
  void encode(const std::uint16_t* px, std::size_t n, std::vector<std::uint8_t>& out) {
    std::fill(seen_.begin(), seen_.end(), std::uint8_t(0));
    for (std::size_t i = 0; i < n; ++i) seen_[px[i]] = 1;
    table_.clear();
    for (std::uint32_t v = 0; v < 65536; ++v)
      if (seen_[v]) {
        index_of_[v] = std::uint16_t(table_.size());
        table_.push_back(std::uint16_t(v));
      }
    if (table_.size() > 0x8000)
      throw std::runtime_error("a depth frame has " + std::to_string(table_.size()) +
                               " distinct values, more than OpenNI's 16zT codec stores (32768): write it uncompressed");
    out.clear();
    out.reserve(2 * table_.size() + n + 16);
    auto put16 = [&](std::uint16_t v) {
      out.push_back(std::uint8_t(v));
      out.push_back(std::uint8_t(v >> 8));
    };
    put16(std::uint16_t(table_.size()));
    for (std::uint16_t v : table_) put16(v);
    int prev = index_of_[px[0]];
    put16(std::uint16_t(prev));
    int pending = -1;  // a high 4-bit code waiting for its partner
    std::size_t i = 1;
    while (i < n) {
      const int cur = index_of_[px[i]];
      if (pending < 0 && cur == prev) {
        std::size_t run = 1;
        while (i + run < n && index_of_[px[i + run]] == prev) ++run;
        std::size_t pairs = run / 2;
        if (pairs > 0) {
          i += 2 * pairs;
          while (pairs > 0) {
            const std::size_t k = std::min<std::size_t>(pairs, 30);
            out.push_back(std::uint8_t(0xE0 + k));
            pairs -= k;
          }
          continue;
        }
      }
      const int d = prev - cur;
      if (d >= -6 && d <= 6) {
        if (pending < 0) {
          pending = d + 6;
        } else {
          out.push_back(std::uint8_t(pending << 4 | (d + 6)));
          pending = -1;
        }
      } else {
        if (pending < 0) {
          out.push_back(0xFF);
        } else {
          out.push_back(std::uint8_t(pending << 4 | 0x0F));
          pending = -1;
        }
        if (d >= -64 && d <= 63) {
          out.push_back(std::uint8_t(192 + d));
        } else {
          out.push_back(std::uint8_t(cur >> 8));
          out.push_back(std::uint8_t(cur & 0xFF));
        }
      }
      prev = cur;
      ++i;
    }
    if (pending >= 0) out.push_back(std::uint8_t(pending << 4 | 0x0D));
  }

 private:
  std::vector<std::uint8_t> seen_;
  std::vector<std::uint16_t> index_of_;
  std::vector<std::uint16_t> table_;
};

/// Depth in millimetres: raw of any scale or float metres; invalid or beyond 65.535 m -> 0.
void depth_to_mm(const DepthView& d, std::vector<std::uint16_t>& mm) {
  const int w = d.width(), h = d.height();
  mm.resize(std::size_t(w) * h);
  auto clamp_mm = [](double v) -> std::uint16_t {
    if (!(v > 0.0)) return 0;
    const double r = std::floor(v + 0.5);
    return r > 65535.0 ? std::uint16_t(0) : std::uint16_t(r);
  };
  for (int y = 0; y < h; ++y) {
    std::uint16_t* o = mm.data() + std::size_t(y) * w;
    if (d.is_raw()) {
      const std::uint16_t* r = d.raw.row(y);
      if (d.metres_per_unit == 0.001 && d.raw.channels == 1) {
        std::memcpy(o, r, std::size_t(w) * 2);
      } else {
        const double scale = d.metres_per_unit * 1000.0;
        for (int x = 0; x < w; ++x) o[x] = clamp_mm(double(r[std::ptrdiff_t(x) * d.raw.channels]) * scale);
      }
    } else {
      const float* m = d.metres.row(y);
      for (int x = 0; x < w; ++x) o[x] = clamp_mm(double(m[std::ptrdiff_t(x) * d.metres.channels]) * 1000.0);
    }
  }
}

/// One stream of the file.
struct Node {
  std::uint32_t id = 0;
  std::uint32_t type = 0;
  std::string name;
  std::uint32_t codec = 0;
  int width = 0, height = 0, bytes_per_pixel = 0;
  std::uint64_t node_added_at = 0, data_begin_at = 0;
  std::vector<std::uint64_t> map_mode_at;  // value positions of the two map-output-mode properties
  std::uint64_t max_depth_at = 0;
  std::uint64_t last_data_at = 0;
  std::uint32_t frames = 0;
  std::uint64_t min_ts = 0, max_ts = 0;
  struct SeekEntry {
    std::uint64_t timestamp, position;
  };
  std::vector<SeekEntry> seek;

  Bytes node_added_fields(std::uint64_t seek_table_at) const {
    Bytes f;
    f.str(name).u32(type).u32(codec).u32(frames).u64(min_ts).u64(max_ts).u64(seek_table_at);
    return f;
  }
};

Bytes map_mode(int w, int h, int fps) { return Bytes().u32(std::uint32_t(w)).u32(std::uint32_t(h)).u32(std::uint32_t(fps)); }

/// Writes a node's records up to its state-ready record: the properties OpenNI2's player turns
/// into the stream's video mode, pixel format, field of view, cropping and mirroring (the same
/// ones, in the same order, as OpenNI2's own recorder).
void write_node_header(RecordFile& f, Node& n, int fps, double hfov, double vfov) {
  n.node_added_at = f.record(kNodeAdded, n.id, n.node_added_fields(0));
  const bool depth = n.type == kNodeDepth;
  f.int_property(n.id, "oniRequiredFrameSize", std::uint64_t(n.width) * n.height * n.bytes_per_pixel);
  f.int_property(n.id, "xnIsGenerating", 1);
  if (depth) n.max_depth_at = f.int_property(n.id, "xnDeviceMaxDepth", 10000);
  f.int_property(n.id, "xnSupportedMapOutputModesCount", 1);
  n.map_mode_at.push_back(f.general_property(n.id, "xnSupportedMapOutputModes", map_mode(n.width, n.height, fps)));
  n.map_mode_at.push_back(f.general_property(n.id, "xnMapOutputMode", map_mode(n.width, n.height, fps)));
  // XnSupportedPixelFormats bits: RGB24 = bit 0, grayscale 16 = bit 3; XnPixelFormat: RGB24 = 1, gray16 = 4.
  f.general_property(n.id, "xnSupportedPixelFormats", Bytes().u32(depth ? 0x08 : 0x01));
  f.int_property(n.id, "xnPixelFormat", depth ? 4 : 1);
  f.int_property(n.id, "oniPixelFormat", depth ? 100 : 200);  // ONI_PIXEL_FORMAT_DEPTH_1_MM / _RGB888
  f.int_property(n.id, "xnBytesPerPixel", std::uint64_t(n.bytes_per_pixel));
  f.general_property(n.id, "xnFOV", Bytes().f64(hfov).f64(vfov));
  f.int_property(n.id, "Cropping", 1);
  f.general_property(n.id, "xnCropping", Bytes().u32(0).u16(0).u16(0).u16(0).u16(0));  // off
  f.int_property(n.id, "Mirror", 1);
  f.int_property(n.id, "xnMirror", 0);
  f.record(kNodeStateReady, n.id, Bytes());
}

void write_frame(RecordFile& f, Node& n, std::uint64_t ts, const void* payload, std::size_t size) {
  if (size > kMaxFrameBytes)
    throw std::runtime_error(std::string(n.type == kNodeDepth ? "a depth" : "a color") + " frame takes " +
                             std::to_string(size) + " bytes, more than OpenNI2 plays back (" +
                             std::to_string(kMaxFrameBytes) + ")" +
                             (n.type == kNodeDepth ? "" : ": lower the JPEG quality"));
  ++n.frames;
  const std::uint64_t at =
      f.record(kNewData, n.id, Bytes().u64(ts).u32(n.frames), payload, size, n.last_data_at);
  n.last_data_at = at;
  if (n.frames == 1) n.min_ts = ts;
  n.min_ts = std::min(n.min_ts, ts);
  n.max_ts = std::max(n.max_ts, ts);
  n.seek.push_back({ts, at});
}

/// Field of view from intrinsics for a w x h image; Kinect v1 (57 x 43 deg) when unknown.
void fov_of(const PinholeIntrinsics& k, int w, int h, double& hfov, double& vfov) {
  if (k.fx != 0.0 && k.fy != 0.0 && std::isfinite(k.fx) && std::isfinite(k.fy)) {
    hfov = 2.0 * std::atan(w / (2.0 * std::abs(k.fx)));
    vfov = 2.0 * std::atan(h / (2.0 * std::abs(k.fy)));
  } else {
    hfov = 57.0 * kPi / 180.0;
    vfov = 43.0 * kPi / 180.0;
  }
}

std::size_t write_oni_file(FrameSource& source, const std::string& path, const std::string& target,
                           const OniWriteOptions& o,
                           const std::function<void(std::size_t, std::optional<std::size_t>)>& progress,
                           OniSidecar& sidecar) {
  std::optional<Frame> frame = source.next();
  if (!frame) throw std::runtime_error("cannot write '" + target + "': the source has no frames");
  if (frame->depth.empty()) throw std::runtime_error("cannot write '" + target + "': the frames have no depth");
  const int dw = frame->depth.width(), dh = frame->depth.height();
  // What the sidecar records: the first frame's intrinsics and color registration.
  sidecar.depth_intrinsics = frame->intrinsics;
  if (sidecar.depth_intrinsics.width <= 0 || sidecar.depth_intrinsics.height <= 0) {
    sidecar.depth_intrinsics.width = dw;
    sidecar.depth_intrinsics.height = dh;
  }
  const ColorRegistration* known = find_color_registration(source);
  sidecar.color.registered = frame->color_registered();
  sidecar.color.color_intrinsics = sidecar.color.registered ? PinholeIntrinsics{} : frame->color_intrinsics;
  sidecar.color.how = known ? known->how : std::string("assumed (the source records nothing)");
  const bool has_color = !frame->color.empty();
  const int cw = has_color ? frame->color.width : 0, ch = has_color ? frame->color.height : 0;
  if (std::size_t(dw) * dh * 2 > kMaxFrameBytes || std::size_t(cw) * ch * 3 > kMaxFrameBytes)
    throw std::runtime_error("cannot write '" + target + "': frames larger than 1600x1200 do not play back in OpenNI2");
  if (has_color && frame->color.channels != 3)
    throw std::runtime_error("cannot write '" + target + "': the color images do not have 3 channels");

  int fps = source.fps() > 0.0 ? int(std::lround(source.fps())) : 0;
  double hfov = 0.0, vfov = 0.0;
  fov_of(frame->intrinsics, dw, dh, hfov, vfov);

  RecordFile f(path, target);
  Bytes header;
  header.raw("NI10", 4).u8(1).u8(0).u16(1).u32(0);  // version 1.0.1.0
  header.u64(0).u32(has_color ? 2 : 1);             // max timestamp (patched), max node id
  f.write(header.data().data(), header.size());

  std::vector<Node> nodes;
  Node depth;
  depth.id = 1;
  depth.type = kNodeDepth;
  depth.name = "Depth";
  depth.codec = o.compress_depth ? kCodec16zEmbTables : kCodecUncompressed;
  depth.width = dw;
  depth.height = dh;
  depth.bytes_per_pixel = 2;
  nodes.push_back(depth);
  if (has_color) {
    Node color;
    color.id = 2;
    color.type = kNodeImage;
    color.name = "Image";
    color.codec = o.jpeg_quality > 0 ? kCodecJpeg : kCodecUncompressed;
    color.width = cw;
    color.height = ch;
    color.bytes_per_pixel = 3;
    nodes.push_back(color);
  }
  for (Node& n : nodes) write_node_header(f, n, fps > 0 ? fps : 30, hfov, vfov);
  for (Node& n : nodes) n.data_begin_at = f.record(kNodeDataBegin, n.id, Bytes().u32(0).u64(0));

  Depth16zT codec;
  std::vector<std::uint16_t> mm;
  std::vector<std::uint8_t> packed, rgb;
  std::uint16_t max_depth = 0;
  double first_t = frame->timestamp_s, last_t = first_t;
  std::size_t count = 0;
  const std::optional<std::size_t> total = source.size();
  for (; frame; frame = source.next()) {
    const Frame& fr = *frame;
    const std::string which = "frame " + std::to_string(count) + " (index " + std::to_string(fr.index) + ")";
    if (fr.depth.empty() || fr.depth.width() != dw || fr.depth.height() != dh)
      throw std::runtime_error("cannot write '" + target + "': " + which + " has no depth or a depth size other than " +
                               std::to_string(dw) + "x" + std::to_string(dh));
    if (fr.color.empty() == has_color || (has_color && (fr.color.width != cw || fr.color.height != ch)))
      throw std::runtime_error("cannot write '" + target + "': " + which +
                               (has_color ? " has no color image or one of another size, unlike frame 0"
                                          : " has a color image, unlike frame 0"));
    if (!(fr.timestamp_s >= 0.0) || fr.timestamp_s > 1.8e13)
      throw std::runtime_error("cannot write '" + target + "': " + which + " has a negative or invalid timestamp");
    const std::uint64_t ts = std::uint64_t(std::llround(fr.timestamp_s * 1e6));
    last_t = fr.timestamp_s;

    depth_to_mm(fr.depth, mm);
    for (std::uint16_t v : mm) max_depth = std::max(max_depth, v);
    if (o.compress_depth) {
      codec.encode(mm.data(), mm.size(), packed);
      write_frame(f, nodes[0], ts, packed.data(), packed.size());
    } else {
      packed.resize(mm.size() * 2);
      for (std::size_t i = 0; i < mm.size(); ++i) {
        packed[2 * i] = std::uint8_t(mm[i]);
        packed[2 * i + 1] = std::uint8_t(mm[i] >> 8);
      }
      write_frame(f, nodes[0], ts, packed.data(), packed.size());
    }

    if (has_color) {
      // Contiguous RGB first (the uncompressed payload, and the JPEG encoder's input).
      rgb.resize(std::size_t(cw) * ch * 3);
      const bool swap = fr.color_order == ColorOrder::kBGR;
      for (int y = 0; y < ch; ++y) {
        const std::uint8_t* s = fr.color.row(y);
        std::uint8_t* d = rgb.data() + std::size_t(y) * cw * 3;
        if (!swap) {
          std::memcpy(d, s, std::size_t(cw) * 3);
        } else {
          for (int x = 0; x < cw; ++x) {
            d[3 * x] = s[3 * x + 2];
            d[3 * x + 1] = s[3 * x + 1];
            d[3 * x + 2] = s[3 * x];
          }
        }
      }
      if (o.jpeg_quality > 0) {
#ifdef IFS_OPENNI2_WITH_OPENCV
        const cv::Mat rgb_mat(ch, cw, CV_8UC3, rgb.data());
        cv::Mat bgr;
        cv::cvtColor(rgb_mat, bgr, cv::COLOR_RGB2BGR);
        try {
          packed = encode_jpeg(bgr, o.jpeg_quality);
        } catch (const std::exception& e) {
          throw std::runtime_error("cannot write '" + target + "': JPEG encoding of " + which + " failed: " + e.what());
        }
        write_frame(f, nodes[1], ts, packed.data(), packed.size());
#else
        throw std::runtime_error("cannot write '" + target +
                                 "': this ifs was built without OpenCV, so it writes color only uncompressed "
                                 "(JPEG quality 0)");
#endif
      } else {
        write_frame(f, nodes[1], ts, rgb.data(), rgb.size());
      }
    }
    ++count;
    if (progress) progress(count, total);
  }

  // Tail: per node, node removed + seek table (entry 0 is empty: frames count from 1); end.
  std::vector<std::uint64_t> seek_at;
  for (Node& n : nodes) {
    f.record(kNodeRemoved, n.id, Bytes(), nullptr, 0, n.node_added_at);
    Bytes table;
    table.u64(0).u32(0).u64(0);
    for (const Node::SeekEntry& e : n.seek) table.u64(e.timestamp).u32(0).u64(e.position);
    seek_at.push_back(f.record(kSeekTable, n.id, Bytes(), table.data().data(), table.size()));
  }
  f.record(kEnd, 0, Bytes());

  // Patches: counts, timestamps, seek tables, frame rate, maximum depth.
  if (fps <= 0)
    fps = count > 1 && last_t > first_t ? std::max(1, int(std::lround(double(count - 1) / (last_t - first_t)))) : 30;
  std::uint64_t max_ts = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Node& n = nodes[i];
    max_ts = std::max(max_ts, n.max_ts);
    f.patch(n.node_added_at + kRecordHeaderSize, n.node_added_fields(seek_at[i]));
    f.patch(n.data_begin_at + kRecordHeaderSize, Bytes().u32(n.frames).u64(n.max_ts));
    for (std::uint64_t at : n.map_mode_at) f.patch(at, map_mode(n.width, n.height, fps));
    if (n.max_depth_at) f.patch(n.max_depth_at, Bytes().u64(max_depth > 0 ? max_depth : 10000));
  }
  f.patch(12, Bytes().u64(max_ts));
  f.close();
  return count;
}

}  // namespace

std::size_t write_oni(FrameSource& source, const std::string& path, const OniWriteOptions& options,
                      const std::function<void(std::size_t, std::optional<std::size_t>)>& progress) {
  if (options.jpeg_quality < 0 || options.jpeg_quality > 100)
    throw InvalidArgument("write_oni: jpeg_quality " + std::to_string(options.jpeg_quality) +
                          " is outside 0-100 (0: uncompressed color)");
  if (path.empty()) throw InvalidArgument("write_oni: empty output path");
  // Written beside the target and renamed into place, so that a failure leaves no partial file.
  // The sidecar too, checked before either is renamed; a stale sidecar of an earlier file of
  // the same name goes when none is written.
  const std::string tmp = path + ".partial";
  const std::string side = sidecar_path(path), side_tmp = side + ".partial";
  try {
    OniSidecar sidecar;
    const std::size_t n = write_oni_file(source, tmp, path, options, progress, sidecar);
    if (options.sidecar) write_sidecar(side_tmp, side, sidecar);
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw std::runtime_error("cannot write '" + path + "': " + ec.message());
    if (options.sidecar) {
      fs::rename(side_tmp, side, ec);
      if (ec) throw std::runtime_error("cannot write '" + side + "': " + ec.message());
    } else {
      fs::remove(side, ec);
    }
    return n;
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    fs::remove(side_tmp, ec);
    throw;
  }
}

}  // namespace ifs
