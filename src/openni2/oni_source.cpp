// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// `open_oni`: an .oni recording played back frame by frame through OpenNI2.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <OpenNI.h>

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

using oni_detail::OniScan;
constexpr std::uint32_t kUnknownCount = 0xFFFFFFFFu;
constexpr double kPi = 3.14159265358979323846;

struct DepthImage {
  Image<std::uint16_t> pixels;
  double metres_per_unit = 0.001;
  std::uint64_t timestamp_us = 0;
};

struct ColorImage {
  Image<std::uint8_t> pixels;  // RGB
  // A JPEG frame is kept compressed until its frame is decoded (a skipped one never is); then
  // `pixels` is empty and `what` names the frame for the error of an undecodable one.
  std::shared_ptr<const std::vector<unsigned char>> jpeg;
  std::string what;
  std::uint64_t timestamp_us = 0;
};

std::string node_names(const OniScan& scan) {
  std::string s;
  for (const OniScan::Node& n : scan.nodes) {
    const char* kind = n.type == oni_detail::kNodeDepth   ? "depth"
                       : n.type == oni_detail::kNodeImage ? "color"
                       : n.type == oni_detail::kNodeIr    ? "infrared"
                       : n.type == oni_detail::kNodeDevice ? nullptr
                                                           : "other";
    if (!kind) continue;
    if (!s.empty()) s += ", ";
    s += kind;
  }
  return s.empty() ? "no streams" : s;
}

/// The frames a stream really holds: OpenNI2's count when it is a real count, else (an
/// unfinished OpenNI2 recording says 0xFFFFFFFF) the NEW_DATA records the scan found.
std::size_t usable_count(int openni_count, const OniScan::Node& node) {
  if (openni_count > 0 && std::uint32_t(openni_count) != kUnknownCount)
    return std::min<std::size_t>(std::size_t(openni_count), node.data_records);
  return node.data_records;
}

/// OpenNI2 keeps one device per URI: a second Device::open of a path that is open already
/// joins the first one's player, and the two would take each other's frames. Each open source
/// therefore plays its file under a path of its own: the k-th concurrent one of a file as
/// "dir/./.../file" with k "./" (the same file to the operating system, another URI to OpenNI2).
class PlaybackPaths {
 public:
  static std::pair<std::string, std::size_t> acquire(const std::string& path) {
    const std::string key = canonical_key(path);
    std::lock_guard<std::mutex> lock(mutex());
    std::set<std::size_t>& used = in_use()[key];
    std::size_t k = 0;
    while (used.count(k)) ++k;
    used.insert(k);
    std::string alias = path;
    if (k > 0) {
      const std::filesystem::path p(path);
      std::string dots;
      for (std::size_t i = 0; i < k; ++i) dots += "./";
      alias = (p.parent_path().empty() ? std::string() : p.parent_path().string() + "/") + dots + p.filename().string();
    }
    return {alias, k};
  }
  static void release(const std::string& path, std::size_t k) {
    const std::string key = canonical_key(path);
    std::lock_guard<std::mutex> lock(mutex());
    auto it = in_use().find(key);
    if (it == in_use().end()) return;
    it->second.erase(k);
    if (it->second.empty()) in_use().erase(it);
  }

 private:
  static std::string canonical_key(const std::string& path) {
    std::error_code ec;
    const auto c = std::filesystem::weakly_canonical(path, ec);
    return ec ? path : c.string();
  }
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static std::map<std::string, std::set<std::size_t>>& in_use() {
    static std::map<std::string, std::set<std::size_t>> m;
    return m;
  }
};

/// Rejects what the scan says cannot be played, with the reason.
void check_scan(const std::string& path, const OniScan& scan) {
  const OniScan::Node* depth = scan.first(oni_detail::kNodeDepth);
  const bool declared = depth && depth->declared_frames != kUnknownCount && depth->declared_frames > 0;
  if (scan.cut_off) {
    const std::string where = "the record at byte " + std::to_string(scan.cut_off_at) + " runs past the end of the " +
                              std::to_string(scan.file_size) + "-byte file";
    if (declared && depth->data_records < depth->declared_frames)
      throw InputError(path, "truncated: holds " + std::to_string(depth->data_records) + " of the " +
                                 std::to_string(depth->declared_frames) + " depth frames it declares (" +
                                 where + ")");
    if (declared || !depth) throw InputError(path, "truncated: " + where);
    // An unfinished recording without a frame count: the complete frames are playable.
  }
  std::size_t frames = 0;
  for (const OniScan::Node& n : scan.nodes) frames += n.data_records;
  if (frames == 0) throw InputError(path, "not a playable OpenNI recording or no frames: it holds no frames");
  if (!depth)
    throw InputError(path, "has no depth stream (it holds " + node_names(scan) + "); ifs needs depth");
  if (depth->data_records == 0) throw InputError(path, "its depth stream holds no frames");
  if (declared && depth->data_records < depth->declared_frames)
    throw InputError(path, "truncated: declares " + std::to_string(depth->declared_frames) +
                               " depth frames but holds only " + std::to_string(depth->data_records));
}

bool supported_color_format(openni::PixelFormat f) {
  switch (f) {
    case openni::PIXEL_FORMAT_RGB888:
    case openni::PIXEL_FORMAT_GRAY8:
#ifdef IFS_OPENNI2_WITH_OPENCV
    case openni::PIXEL_FORMAT_YUV422:
    case openni::PIXEL_FORMAT_YUYV:
    case openni::PIXEL_FORMAT_JPEG:
#endif
      return true;
    default:
      return false;
  }
}

class OniSource final : public FrameSource, public ColorRegistrationInfo {
 public:
  OniSource(std::string path, const OniOptions& options);
  ~OniSource() override;
  OniSource(const OniSource&) = delete;
  OniSource& operator=(const OniSource&) = delete;

  std::optional<Frame> next() override;
  std::optional<DeferredFrame> next_deferred() override;
  std::optional<std::size_t> size() const override { return depth_count_; }
  std::string kind() const override { return "oni"; }
  double fps() const override { return fps_; }
  const ColorRegistration& color_registration() const override { return reg_; }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw InputError(path_, message); }
  void open(const OniOptions& options);
  void close() noexcept;
  void fetch();
  void fetch_here();
  void take_depth(const openni::VideoFrameRef& f);
  void take_color(const openni::VideoFrameRef& f);
  std::string progress() const;

  std::string path_;
  std::optional<std::size_t> alias_;  ///< the PlaybackPaths slot held
  openni::Device device_;
  openni::VideoStream depth_;
  openni::VideoStream color_;
  bool has_color_ = false;
  std::size_t depth_count_ = 0, color_count_ = 0;
  std::size_t depth_received_ = 0, color_received_ = 0, delivered_ = 0;
  std::deque<DepthImage> depth_queue_;
  std::deque<ColorImage> color_queue_;
  PinholeIntrinsics intrinsics_;
  ColorRegistration reg_;
  double fps_ = 0.0;
  int timeout_ms_ = 3000;
};

OniSource::OniSource(std::string path, const OniOptions& options)
    : path_(std::move(path)), timeout_ms_(options.frame_timeout_ms > 0 ? options.frame_timeout_ms : 3000) {
  oni_detail::run_on_playback_thread([&] {
    try {
      open(options);
    } catch (...) {
      close();
      throw;
    }
  });
}

void OniSource::open(const OniOptions& options) {
  const OniScan scan = oni_detail::scan_oni(path_);
  check_scan(path_, scan);
  const std::optional<oni_detail::OniSidecar> sidecar = oni_detail::read_sidecar(path_);
  oni_detail::ensure_openni();

  const auto [uri, slot] = PlaybackPaths::acquire(path_);
  alias_ = slot;
  if (device_.open(uri.c_str()) != openni::STATUS_OK) {
    const std::string e = oni_detail::openni_error();
    fail("OpenNI2 cannot play it: " + (e.empty() ? "not a playable OpenNI recording or no frames" : e));
  }
  openni::PlaybackControl* pc = device_.getPlaybackControl();
  if (pc == nullptr) fail("OpenNI2 opened it, but not as a recording");
  // Frame by frame, each one on request. The frame count, not OpenNI2, ends the stream, so
  // nothing past the last frame is ever read; repeat is nevertheless left ON: without it
  // OpenNI2's player thread, after the last record, spins on a closed file walking its stream
  // list without a lock, and destroying a stream then is a use-after-free (it crashed this
  // way). With repeat on it rewinds and blocks, waiting for a frame request that never comes.
  if (pc->setSpeed(-1.0f) != openni::STATUS_OK || pc->setRepeatEnabled(true) != openni::STATUS_OK)
    fail("OpenNI2 cannot step through it frame by frame: " + oni_detail::openni_error());

  if (!device_.hasSensor(openni::SENSOR_DEPTH) || depth_.create(device_, openni::SENSOR_DEPTH) != openni::STATUS_OK)
    fail("OpenNI2 finds no depth stream in it: " + oni_detail::openni_error());
  const OniScan::Node* image = scan.first(oni_detail::kNodeImage);
  if (image && image->data_records > 0 && device_.hasSensor(openni::SENSOR_COLOR)) {
    if (color_.create(device_, openni::SENSOR_COLOR) != openni::STATUS_OK)
      fail("OpenNI2 cannot open its color stream: " + oni_detail::openni_error());
    has_color_ = true;
  }

  depth_count_ = usable_count(pc->getNumberOfFrames(depth_), *scan.first(oni_detail::kNodeDepth));
  if (has_color_) color_count_ = usable_count(pc->getNumberOfFrames(color_), *image);  // > 0: records found

  const openni::VideoMode dm = depth_.getVideoMode();
  if (dm.getPixelFormat() != openni::PIXEL_FORMAT_DEPTH_1_MM && dm.getPixelFormat() != openni::PIXEL_FORMAT_DEPTH_100_UM)
    fail("its depth stream is not in millimetres (OpenNI pixel format " + std::to_string(int(dm.getPixelFormat())) +
         ")");
  if (has_color_ && !supported_color_format(color_.getVideoMode().getPixelFormat()))
    fail("its color stream has an unsupported pixel format (OpenNI pixel format " +
         std::to_string(int(color_.getVideoMode().getPixelFormat())) + ")");
  fps_ = dm.getFps() > 0 ? double(dm.getFps()) : 0.0;

  const int w = dm.getResolutionX(), h = dm.getResolutionY();
  const std::string side = oni_detail::sidecar_path(path_);
  if (sidecar && (sidecar->depth_intrinsics.width != w || sidecar->depth_intrinsics.height != h))
    throw InputError(side, "malformed ifs sidecar: its depth intrinsics are for " +
                               std::to_string(sidecar->depth_intrinsics.width) + "x" +
                               std::to_string(sidecar->depth_intrinsics.height) + " but " + path_ +
                               " holds " + std::to_string(w) + "x" + std::to_string(h) + " depth");
  if (options.color_intrinsics) {
    reg_.registered = options.color_intrinsics->fx == 0.0 || options.color_intrinsics->fy == 0.0;
    if (!reg_.registered) reg_.color_intrinsics = *options.color_intrinsics;
    reg_.how = "option (--color-intrinsics)";
  } else if (sidecar) {
    reg_ = sidecar->color;
    reg_.how = "recorded in " + side + (reg_.how.empty() ? std::string() : " (" + reg_.how + ")");
  } else {
    reg_.how = "assumed (no sidecar " + side + "; an .oni file records no color registration)";
  }
  if (!reg_.registered && (reg_.color_intrinsics.width <= 0 || reg_.color_intrinsics.height <= 0) && has_color_) {
    reg_.color_intrinsics.width = color_.getVideoMode().getResolutionX();
    reg_.color_intrinsics.height = color_.getVideoMode().getResolutionY();
  }
  if (options.intrinsics) {
    intrinsics_ = *options.intrinsics;
    if (intrinsics_.width <= 0 || intrinsics_.height <= 0) {
      intrinsics_.width = w;
      intrinsics_.height = h;
    }
  } else {
    double hfov = depth_.getHorizontalFieldOfView(), vfov = depth_.getVerticalFieldOfView();
    if (!(hfov > 0.0 && hfov < kPi && vfov > 0.0 && vfov < kPi)) {  // none recorded: Kinect v1
      hfov = 57.0 * kPi / 180.0;
      vfov = 43.0 * kPi / 180.0;
    }
    intrinsics_ = PinholeIntrinsics::from_fov(w, h, hfov, vfov);
    if (sidecar) intrinsics_ = sidecar->depth_intrinsics;  // exact, where the field of view loses cx, cy
  }

  if (depth_.start() != openni::STATUS_OK) fail("OpenNI2 cannot start its depth stream: " + oni_detail::openni_error());
  if (has_color_ && color_.start() != openni::STATUS_OK)
    fail("OpenNI2 cannot start its color stream: " + oni_detail::openni_error());
}

OniSource::~OniSource() {
  try {
    oni_detail::run_on_playback_thread([this] { close(); });
  } catch (...) {  // no playback thread to be had: close here
    close();
  }
}

void OniSource::close() noexcept {
  // OpenNI2's player thread reads on after the frame it last delivered (to the next frame
  // request, or round to the first frame at the end) and walks its stream list unlocked
  // between records: give it time to come to rest before its streams go away.
  if (device_.isValid()) {
    if (color_.isValid()) color_.stop();
    if (depth_.isValid()) depth_.stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (color_.isValid()) color_.destroy();
    if (depth_.isValid()) depth_.destroy();
    device_.close();
  }
  if (alias_) PlaybackPaths::release(path_, *alias_);
  alias_.reset();
}

std::string OniSource::progress() const {
  std::string s = std::to_string(depth_received_) + " of " + std::to_string(depth_count_) + " depth";
  if (has_color_) s += " and " + std::to_string(color_received_) + " of " + std::to_string(color_count_) + " color";
  return s + " frames arrived";
}

// Asks OpenNI2 for the next frame of whichever stream still has frames to come. OpenNI2 has
// no end-of-file event for a recording (a read past the end just times out), so the counts
// decide what is still to come and the wait is bounded only to catch frames that never come.
// The wait runs on ifs's one playback thread (see oni_detail::run_on_playback_thread).
void OniSource::fetch() {
  oni_detail::run_on_playback_thread([this] { fetch_here(); });
}

void OniSource::fetch_here() {
  openni::VideoStream* streams[2];
  int n = 0;
  if (depth_received_ < depth_count_) streams[n++] = &depth_;
  if (has_color_ && color_received_ < color_count_) streams[n++] = &color_;
  if (n == 0) fail("internal: no frames left to fetch");
  int ready = -1;
  if (openni::OpenNI::waitForAnyStream(streams, n, &ready, timeout_ms_) != openni::STATUS_OK || ready < 0 ||
      ready >= n)
    fail("truncated or corrupt: " + progress() + ", and the next one did not come within " +
         std::to_string(timeout_ms_) + " ms");
  openni::VideoFrameRef f;
  if (streams[ready]->readFrame(&f) != openni::STATUS_OK || !f.isValid())
    fail("OpenNI2 cannot read a frame after " + progress() + ": " + oni_detail::openni_error());
  if (streams[ready] == &depth_)
    take_depth(f);
  else
    take_color(f);
}

void OniSource::take_depth(const openni::VideoFrameRef& f) {
  const std::size_t expected = depth_received_ + 1;
  // OpenNI2 skips a frame it cannot decode (and, repeating, wraps round to frame 1).
  if (f.getFrameIndex() > 0 && std::size_t(f.getFrameIndex()) != expected)
    fail("corrupt: depth frame " + std::to_string(expected) + " of " + std::to_string(depth_count_) +
         " cannot be decoded (OpenNI2 went on to frame " + std::to_string(f.getFrameIndex()) + ")");
  const int w = f.getWidth(), h = f.getHeight(), stride = f.getStrideInBytes();
  if (w <= 0 || h <= 0 || stride < w * 2 || f.getDataSize() < stride * (h - 1) + w * 2)
    fail("corrupt: depth frame " + std::to_string(expected) + " is smaller than its " + std::to_string(w) + "x" +
         std::to_string(h) + " size");
  DepthImage d;
  d.pixels = Image<std::uint16_t>(w, h);
  const auto* src = static_cast<const unsigned char*>(f.getData());
  for (int y = 0; y < h; ++y)
    std::memcpy(d.pixels.data() + std::size_t(y) * w, src + std::size_t(y) * stride, std::size_t(w) * 2);
  d.metres_per_unit = f.getVideoMode().getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_100_UM ? 0.0001 : 0.001;
  d.timestamp_us = f.getTimestamp();
  depth_queue_.push_back(std::move(d));
  ++depth_received_;
}

void OniSource::take_color(const openni::VideoFrameRef& f) {
  const std::size_t expected = color_received_ + 1;
  // OpenNI2 skips a frame it cannot decode (and, repeating, wraps round to frame 1).
  if (f.getFrameIndex() > 0 && std::size_t(f.getFrameIndex()) != expected)
    fail("corrupt: color frame " + std::to_string(expected) + " of " + std::to_string(color_count_) +
         " cannot be decoded (OpenNI2 went on to frame " + std::to_string(f.getFrameIndex()) + ")");
  const int w = f.getWidth(), h = f.getHeight(), stride = f.getStrideInBytes();
  const auto* src = static_cast<const unsigned char*>(f.getData());
  const openni::PixelFormat format = f.getVideoMode().getPixelFormat();
  const std::string what = "corrupt: color frame " + std::to_string(expected);
  if (w <= 0 || h <= 0) fail(what + " has no size");
  ColorImage c;
  c.timestamp_us = f.getTimestamp();
  c.pixels = Image<std::uint8_t>(w, h, 3);
  auto check = [&](int bytes_per_pixel) {
    if (stride < w * bytes_per_pixel || f.getDataSize() < stride * (h - 1) + w * bytes_per_pixel)
      fail(what + " is smaller than its " + std::to_string(w) + "x" + std::to_string(h) + " size");
  };
  if (format == openni::PIXEL_FORMAT_RGB888) {
    check(3);
    for (int y = 0; y < h; ++y)
      std::memcpy(c.pixels.data() + std::size_t(y) * w * 3, src + std::size_t(y) * stride, std::size_t(w) * 3);
  } else if (format == openni::PIXEL_FORMAT_GRAY8) {
    check(1);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int ch = 0; ch < 3; ++ch) c.pixels(x, y, ch) = src[std::size_t(y) * stride + x];
  }
#ifdef IFS_OPENNI2_WITH_OPENCV
  else if (format == openni::PIXEL_FORMAT_YUV422 || format == openni::PIXEL_FORMAT_YUYV) {
    check(2);
    const cv::Mat yuv(h, w, CV_8UC2, const_cast<unsigned char*>(src), std::size_t(stride));
    cv::Mat rgb(h, w, CV_8UC3, c.pixels.data());
    cv::cvtColor(yuv, rgb, format == openni::PIXEL_FORMAT_YUV422 ? cv::COLOR_YUV2RGB_UYVY : cv::COLOR_YUV2RGB_YUYV);
  } else if (format == openni::PIXEL_FORMAT_JPEG) {
    if (f.getDataSize() <= 0) fail(what + " is not a decodable JPEG");
    c.jpeg = std::make_shared<const std::vector<unsigned char>>(src, src + f.getDataSize());
    c.what = what;
    c.pixels = {};
  }
#endif
  else {
    fail(what + " has an unsupported pixel format (" + std::to_string(int(format)) + ")");
  }
  color_queue_.push_back(std::move(c));
  ++color_received_;
}

std::optional<Frame> OniSource::next() {
  std::optional<DeferredFrame> d = next_deferred();
  if (!d) return std::nullopt;
  return (*d)();
}

// The RGB pixels of a JPEG colour frame (InputError naming the recording when it is not one).
Image<std::uint8_t> decode_jpeg(const std::vector<unsigned char>& bytes, const std::string& path, const std::string& what) {
#ifdef IFS_OPENNI2_WITH_OPENCV
  cv::Mat bgr;
  try {
    bgr = decode_image(bytes, path);
  } catch (const InputError& e) {
    throw InputError(path, what + " is not a decodable JPEG (" + e.message() + ")");
  }
  if (bgr.type() == CV_8UC1) cv::cvtColor(bgr, bgr, cv::COLOR_GRAY2BGR);
  if (bgr.type() != CV_8UC3) throw InputError(path, what + " is not an 8-bit colour JPEG");
  Image<std::uint8_t> out(bgr.cols, bgr.rows, 3);
  cv::Mat rgb(bgr.rows, bgr.cols, CV_8UC3, out.data());
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return out;
#else
  (void)bytes;
  throw InputError(path, what + " is JPEG, which this ifs cannot decode (built without OpenCV)");
#endif
}

// The streams are read here, in order; a JPEG colour image is decoded when the DeferredFrame is
// called (on any thread), so that frames a range skips are never decoded.
std::optional<DeferredFrame> OniSource::next_deferred() {
  if (delivered_ >= depth_count_) return std::nullopt;
  while (depth_queue_.empty()) fetch();
  DepthImage d = std::move(depth_queue_.front());
  depth_queue_.pop_front();

  FramePixels px;
  std::shared_ptr<const std::vector<unsigned char>> jpeg;
  std::string what;
  if (has_color_) {
    // Pair with the color frame nearest in time: read on until one at or after the depth
    // frame has come (or the color stream has ended), then keep that nearest one and any
    // later ones for the next depth frames.
    while ((color_queue_.empty() || color_queue_.back().timestamp_us < d.timestamp_us) &&
           color_received_ < color_count_)
      fetch();
    if (!color_queue_.empty()) {
      auto gap = [&](const ColorImage& c) {
        return c.timestamp_us > d.timestamp_us ? c.timestamp_us - d.timestamp_us : d.timestamp_us - c.timestamp_us;
      };
      std::size_t best = 0;
      for (std::size_t i = 1; i < color_queue_.size(); ++i)
        if (gap(color_queue_[i]) < gap(color_queue_[best])) best = i;
      color_queue_.erase(color_queue_.begin(), color_queue_.begin() + std::ptrdiff_t(best));
      jpeg = color_queue_.front().jpeg;
      what = color_queue_.front().what;
      if (!jpeg) px.color = color_queue_.front().pixels;  // a copy: a later depth frame may pair with it too
    }
  }
  px.depth_raw = std::move(d.pixels);
  const std::size_t index = delivered_++;
  auto pixels = std::make_shared<FramePixels>(std::move(px));
  return DeferredFrame([pixels, jpeg, what, path = path_, mpu = d.metres_per_unit, k = intrinsics_, index,
                        t = double(d.timestamp_us) * 1e-6, reg = reg_.registered, ck = reg_.color_intrinsics] {
    FramePixels p = *pixels;  // (a copy: the DeferredFrame may be called again)
    if (jpeg) p.color = decode_jpeg(*jpeg, path, what);
    Frame frame = make_owning_frame(std::move(p), ColorOrder::kRGB, mpu, k, index, t);
    if (!reg && !frame.color.empty()) frame.color_intrinsics = ck;
    return frame;
  });
}

}  // namespace

std::unique_ptr<FrameSource> open_oni(const std::string& path, const OniOptions& options) {
  return std::make_unique<OniSource>(path, options);
}

}  // namespace ifs
