// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Frame sources over image folders: 7-Scenes / 3DMatch, TUM RGB-D, pose lists (slambook,
// ICL-NUIM). Listing, lists, poses and intrinsics are read when the source is opened; each
// next() decodes one color and one depth image, once, and wraps the cv::Mats without copying.
#include <ifs/opencv/folder_sources.hpp>
#include <ifs/opencv/image_codec.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <ifs/core/error.hpp>
#include <ifs/core/ordered_pool.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/core/threads.hpp>
#include <ifs/io/line_reader.hpp>
#include <ifs/io/redwood_log.hpp>
#include <ifs/io/tum_io.hpp>
#include <ifs/io/tum_lists.hpp>
#include <ifs/opencv/cv_adaptors.hpp>

namespace ifs {

namespace {

namespace fs = std::filesystem;

// ---- small helpers ---------------------------------------------------------------------

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string join(const fs::path& folder, const std::string& name) { return (folder / name).string(); }

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

void require_folder(const std::string& folder) {
  std::error_code ec;
  const auto st = fs::status(folder, ec);
  if (ec || !fs::exists(st)) throw InputError(folder, "no such folder");
  if (!fs::is_directory(st)) throw InputError(folder, "not a folder");
}

/// The names of the entries of a folder (files and folders), sorted.
std::vector<std::string> list_folder(const std::string& folder) {
  std::vector<std::string> names;
  std::error_code ec;
  fs::directory_iterator it(folder, ec), end;
  if (ec) throw InputError(folder, "cannot list folder: " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) throw InputError(folder, "cannot list folder: " + ec.message());
    names.push_back(it->path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// Why `p` is not a readable file, in words: "does not exist", "is a folder, not a file",
// "cannot be accessed: Too many levels of symbolic links", ...
std::string why_not_a_file(const fs::path& p) {
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) return "cannot be accessed: " + ec.message();
  if (!fs::exists(st)) return "does not exist";
  if (fs::is_directory(st)) return "is a folder, not a file";
  return "is not a regular file";
}

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// A file number ("000123" -> 123); false when it does not fit.
bool parse_number(const std::string& digits, std::size_t& out) {
  if (!all_digits(digits) || digits.size() > 18) return false;
  out = std::size_t(std::strtoull(digits.c_str(), nullptr, 10));
  return true;
}

double positive_option(const std::optional<double>& v, double fallback, const char* what) {
  if (!v) return fallback;
  if (!(*v > 0.0) || !std::isfinite(*v)) throw InvalidArgument(std::string(what) + " must be positive");
  return *v;
}

// ---- intrinsics ------------------------------------------------------------------------

PinholeIntrinsics make_k(double fx, double fy, double cx, double cy, int w = 0, int h = 0) {
  PinholeIntrinsics k;
  k.fx = fx;
  k.fy = fy;
  k.cx = cx;
  k.cy = cy;
  k.width = w;
  k.height = h;
  return k;
}

/// The generic Kinect v1 default used when a folder says nothing about its camera.
PinholeIntrinsics generic_kinect_intrinsics() { return make_k(525.0, 525.0, 319.5, 239.5); }

void check_k(const PinholeIntrinsics& k, const std::string& path) {
  if (!(std::isfinite(k.fx) && std::isfinite(k.fy) && std::isfinite(k.cx) && std::isfinite(k.cy)) ||
      k.fx == 0.0 || k.fy == 0.0)
    throw InputError(path, "intrinsics need finite, non-zero fx and fy");
  if (k.width < 0 || k.height < 0) throw InputError(path, "negative image size in the intrinsics");
}

/// Every number in a small text file (spaces, tabs or commas between them). Throws InputError
/// naming the file and line for a field that is not a number.
std::vector<double> read_numbers(const std::string& path) {
  const std::string text = read_text(path);
  std::istringstream in(text);
  std::vector<double> v;
  LineReader lines(in, LineReader::Comments::kKeep);
  for (std::string line; lines.next(line);) {
    for (const std::string& f : detail::split_fields(line)) {
      double x = 0.0;
      if (!detail::parse_double(f, x)) throw InputError(path, "not a number: '" + f + "'", lines.line_number());
      v.push_back(x);
    }
  }
  return v;
}

/// A 3x3 K matrix as 9 numbers (row-major), e.g. 7-Scenes' camera-intrinsics.txt.
PinholeIntrinsics read_k_matrix_file(const std::string& path) {
  const std::vector<double> v = read_numbers(path);
  if (v.size() != 9)
    throw InputError(path, "expected a 3x3 intrinsics matrix (9 numbers), found " + std::to_string(v.size()));
  if (v[1] != 0.0 || v[3] != 0.0 || v[6] != 0.0 || v[7] != 0.0 || v[8] != 1.0)
    throw InputError(path, "not an intrinsics matrix [fx 0 cx; 0 fy cy; 0 0 1]");
  PinholeIntrinsics k = make_k(v[0], v[4], v[2], v[5]);
  check_k(k, path);
  return k;
}

/// A small camera file: "fx fy cx cy" (4 numbers), a 3x3 K (9 numbers), or JSON / YAML with
/// keys fx fy cx cy [width height], Open3D's "intrinsic_matrix" (9 numbers, column-major)
/// or ROS's "camera_matrix: data: [...]" (row-major).
PinholeIntrinsics read_intrinsics_file(const std::string& path) {
  std::string text = read_text(path);
  for (char& c : text)
    if (c == '{' || c == '}' || c == '[' || c == ']' || c == '"' || c == '\'' || c == ',' || c == ':' ||
        c == '=')
      c = ' ';
  std::vector<std::string> tok;
  {
    std::istringstream in(text);
    std::string t;
    while (in >> t) {
      if (t[0] == '#') {  // YAML comment: drop the rest of the line
        std::string rest;
        std::getline(in, rest);
        continue;
      }
      tok.push_back(t);
    }
  }
  auto num = [&](std::size_t i, double& out) { return i < tok.size() && detail::parse_double(tok[i], out); };
  std::vector<double> all;
  bool all_numeric = !tok.empty();
  for (std::size_t i = 0; i < tok.size() && all_numeric; ++i) {
    double x = 0.0;
    all_numeric = num(i, x);
    all.push_back(x);
  }
  if (all_numeric && all.size() == 4) {
    PinholeIntrinsics k = make_k(all[0], all[1], all[2], all[3]);
    check_k(k, path);
    return k;
  }
  if (all_numeric && all.size() == 9) return read_k_matrix_file(path);

  std::map<std::string, double> kv;
  std::vector<double> matrix;  // 3x3 K
  bool column_major = false;
  const auto nine_after = [&](std::size_t i) {
    std::vector<double> m;
    double x = 0.0;
    for (std::size_t j = i + 1; j < tok.size() && m.size() < 9 && num(j, x); ++j) m.push_back(x);
    return m;
  };
  for (std::size_t i = 0; i < tok.size(); ++i) {
    const std::string key = lower(tok[i]);
    double x = 0.0;
    if (key == "intrinsic_matrix" && matrix.empty()) {  // Open3D
      matrix = nine_after(i);
      column_major = true;
    } else if (key == "camera_matrix" && matrix.empty()) {  // ROS / OpenCV: rows 3 cols 3 data [...]
      for (std::size_t j = i + 1; j < tok.size() && j < i + 8; ++j)
        if (lower(tok[j]) == "data") {
          matrix = nine_after(j);
          break;
        }
    } else if (double key_value = 0.0; !num(i, key_value) && num(i + 1, x)) {
      kv.emplace(key, x);
    }
  }
  if (!matrix.empty() && matrix.size() != 9) throw InputError(path, "the intrinsics matrix needs 9 numbers");
  PinholeIntrinsics k;
  if (!matrix.empty()) {
    const auto at = [&](int r, int c) {
      return column_major ? matrix[std::size_t(c * 3 + r)] : matrix[std::size_t(r * 3 + c)];
    };
    k = make_k(at(0, 0), at(1, 1), at(0, 2), at(1, 2));
  } else if (kv.count("fx") && kv.count("fy") && kv.count("cx") && kv.count("cy")) {
    k = make_k(kv["fx"], kv["fy"], kv["cx"], kv["cy"]);
  } else {
    throw InputError(
        path, "no intrinsics found: expected fx fy cx cy, a 3x3 K, \"intrinsic_matrix\" or camera_matrix");
  }
  const auto image_size = [&](const char* key, int& out) {
    if (!kv.count(key)) return;
    const double v = kv[key];
    if (!(v >= 0.0 && v <= 1e6 && v == std::floor(v)))
      throw InputError(path, std::string(key) + " is not an image size");
    out = int(v);
  };
  for (const char* w : {"width", "image_width"}) image_size(w, k.width);
  for (const char* h : {"height", "image_height"}) image_size(h, k.height);
  check_k(k, path);
  return k;
}

/// FolderOptions::intrinsics_name: a TUM camera name or a camera file (absolute, or relative
/// to the folder when it is there).
std::optional<PinholeIntrinsics> named_intrinsics(const std::string& name, const fs::path& folder) {
  if (name.empty()) return std::nullopt;
  if (auto k = tum_intrinsics(name)) return k;
  if (is_file(folder / name)) return read_intrinsics_file((folder / name).string());
  if (is_file(name)) return read_intrinsics_file(name);
  throw InvalidArgument("intrinsics '" + name + "': neither a TUM camera name (fr1, fr2, fr3) nor a file");
}

/// Intrinsics files a folder may hold, in order of preference.
std::optional<PinholeIntrinsics> folder_intrinsics_file(const fs::path& folder) {
  for (const char* f : {"intrinsics.json", "camera.json", "camera.yaml", "camera.yml", "intrinsics.txt"})
    if (is_file(folder / f)) return read_intrinsics_file((folder / f).string());
  return std::nullopt;
}

// ---- poses -----------------------------------------------------------------------------

/// pose.txt of a pose-list folder: one "tx ty tz qx qy qz qw" (T_world_camera) per frame.
std::vector<Pose> read_pose_lines(const std::string& path) {
  const std::string text = read_text(path);
  std::istringstream in(text);
  std::vector<Pose> poses;
  LineReader lines(in);
  for (std::string line; lines.next(line);) {
    const std::size_t lineno = lines.line_number();
    const auto f = detail::split_fields(line);
    if (f.size() != 7)
      throw InputError(path, "expected 7 fields 'tx ty tz qx qy qz qw', found " + std::to_string(f.size()),
                       lineno);
    double v[7];
    for (int i = 0; i < 7; ++i)
      if (!detail::parse_double(f[std::size_t(i)], v[i]))
        throw InputError(
            path, "field " + std::to_string(i + 1) + " is not a number: '" + f[std::size_t(i)] + "'", lineno);
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (!(q.norm() > 1e-6)) throw InputError(path, "quaternion has zero norm", lineno);
    poses.push_back(make_pose({v[0], v[1], v[2]}, q));
  }
  return poses;
}

// ---- the source ------------------------------------------------------------------------

/// 65535, the largest 16-bit value, marks invalid depth in 7-Scenes (and is no real distance
/// in the other sets): it becomes 0, the invalid value of ifs::DepthView. In place, no copy.
void invalidate_saturated(cv::Mat& depth) {
  for (int v = 0; v < depth.rows; ++v) {
    auto* row = depth.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth.cols; ++u)
      if (row[u] == 0xFFFF) row[u] = 0;
  }
}

struct FrameFiles {
  std::size_t index = 0;
  double timestamp_s = 0.0;
  std::string color;
  std::string depth;
};

// ---- color registration --------------------------------------------------------------

/// Strong color edges of a gray image, widened by 2 px: 1 where a pixel lies within 2 px
/// (a 5x5 box) of one of the strongest 10% of the Sobel gradient magnitudes |gx| + |gy|.
std::vector<std::uint8_t> near_strong_edges(const cv::Mat& gray) {
  const int w = gray.cols, h = gray.rows;
  const std::size_t n = std::size_t(w) * std::size_t(h);
  std::vector<std::uint16_t> mag(n, 0);  // at most 4 * 255 + 4 * 255 = 2040
  std::vector<std::size_t> hist(2041, 0);
  for (int y = 1; y + 1 < h; ++y) {
    const std::uint8_t* a = gray.ptr<std::uint8_t>(y - 1);
    const std::uint8_t* b = gray.ptr<std::uint8_t>(y);
    const std::uint8_t* c = gray.ptr<std::uint8_t>(y + 1);
    std::uint16_t* m = mag.data() + std::size_t(y) * std::size_t(w);
    for (int x = 1; x + 1 < w; ++x) {
      const int gx = (a[x + 1] + 2 * b[x + 1] + c[x + 1]) - (a[x - 1] + 2 * b[x - 1] + c[x - 1]);
      const int gy = (c[x - 1] + 2 * c[x] + c[x + 1]) - (a[x - 1] + 2 * a[x] + a[x + 1]);
      m[x] = std::uint16_t(std::abs(gx) + std::abs(gy));
    }
    for (int x = 1; x + 1 < w; ++x) ++hist[m[x]];
  }
  const std::size_t total = std::size_t(std::max(0, w - 2)) * std::size_t(std::max(0, h - 2));
  std::size_t above = 0;
  int threshold = 2040;
  while (threshold > 0 && (above + hist[std::size_t(threshold)]) * 10 <= total) above += hist[std::size_t(threshold--)];
  const auto strong = std::uint16_t(std::max(threshold + 1, 40));  // a flat image has no strong edges
  // The 5x5 box, as a 5-wide pass along the rows and then a 5-high one down the columns (each
  // clipped at the image's border).
  std::vector<std::uint8_t> row(n, 0), out(n, 0);
  for (int y = 0; y < h; ++y) {
    const std::uint16_t* m = mag.data() + std::size_t(y) * std::size_t(w);
    std::uint8_t* r = row.data() + std::size_t(y) * std::size_t(w);
    for (int x = 0; x < w; ++x) {
      std::uint8_t any = 0;
      for (int dx = std::max(0, x - 2), e = std::min(w - 1, x + 2); dx <= e; ++dx) any |= std::uint8_t(m[dx] >= strong);
      r[x] = any;
    }
  }
  for (int y = 0; y < h; ++y) {
    std::uint8_t* o = out.data() + std::size_t(y) * std::size_t(w);
    for (int dy = std::max(0, y - 2), e = std::min(h - 1, y + 2); dy <= e; ++dy) {
      const std::uint8_t* r = row.data() + std::size_t(dy) * std::size_t(w);
      for (int x = 0; x < w; ++x) o[x] |= r[x];
    }
  }
  return out;
}

struct EdgeAgreement {
  std::size_t edges = 0, registered = 0, unregistered = 0;
};

/// Counts, over the depth discontinuities of one frame, those that land on a strong color
/// edge under each hypothesis (only discontinuities inside the color image under both).
EdgeAgreement edge_agreement(const cv::Mat& depth, double mpu, const PinholeIntrinsics& dk, const cv::Mat& gray,
                             const PinholeIntrinsics& ck) {
  const int w = depth.cols, h = depth.rows;
  const std::vector<std::uint8_t> near = near_strong_edges(gray);
  std::vector<std::uint8_t> edge(std::size_t(w) * std::size_t(h), 0);
  auto metres = [mpu](std::uint16_t r) { return r == 0 || r == 0xFFFF ? 0.0 : double(r) * mpu; };
  auto jump = [](double d0, double d1) { return d1 > 0.0 && std::abs(d1 - d0) > std::max(0.03, 0.04 * std::min(d0, d1)); };
  for (int y = 2; y + 3 < h; ++y) {
    const std::uint16_t* r0 = depth.ptr<std::uint16_t>(y);
    const std::uint16_t* r1 = depth.ptr<std::uint16_t>(y + 1);
    std::uint8_t* e0 = edge.data() + std::size_t(y) * std::size_t(w);
    std::uint8_t* e1 = e0 + w;
    for (int x = 2; x + 3 < w; ++x) {
      const double d0 = metres(r0[x]);
      if (d0 <= 0.0) continue;
      // The nearer pixel of a jump to the right neighbour, then of one to the neighbour below.
      if (const double d1 = metres(r0[x + 1]); jump(d0, d1)) (d0 < d1 ? e0[x] : e0[x + 1]) = 1;
      if (const double d1 = metres(r1[x]); jump(d0, d1)) (d0 < d1 ? e0[x] : e1[x]) = 1;
    }
  }
  EdgeAgreement out;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* e = edge.data() + std::size_t(y) * std::size_t(w);
    for (int x = 0; x < w; ++x) {
      if (!e[x]) continue;
      const long ux = std::lround(ck.cx + ck.fx * (x - dk.cx) / dk.fx);
      const long uy = std::lround(ck.cy + ck.fy * (y - dk.cy) / dk.fy);
      if (ux < 0 || uy < 0 || ux >= gray.cols || uy >= gray.rows || x >= gray.cols || y >= gray.rows) continue;
      ++out.edges;
      out.registered += near[std::size_t(y) * gray.cols + x];
      out.unregistered += near[std::size_t(uy) * gray.cols + std::size_t(ux)];
    }
  }
  return out;
}

std::string two_decimals(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

/// Frames from a list of (color, depth) files, decoded on demand.
class ImageFolderSource final : public FrameSource, public ColorRegistrationInfo {
 public:
  ImageFolderSource(std::string kind, std::vector<FrameFiles> files, const PinholeIntrinsics& k,
                    double metres_per_unit, double fps, std::optional<Trajectory> gt)
      : kind_(std::move(kind)),
        files_(std::move(files)),
        k_(k),
        mpu_(metres_per_unit),
        fps_(fps),
        gt_(std::move(gt)) {}

  std::optional<Frame> next() override {
    if (pos_ >= files_.size()) return std::nullopt;
    return decode(files_[pos_++]);  // a frame that throws is skipped by the next call
  }

  /// The frame's files are read and decoded when the DeferredFrame is called, on any thread.
  std::optional<DeferredFrame> next_deferred() override {
    if (pos_ >= files_.size()) return std::nullopt;
    return DeferredFrame([this, i = pos_++] { return decode(files_[i]); });
  }

  void set_color_registration(ColorRegistration r) {
    reg_ = std::move(r);
    color_k_ = reg_.registered ? PinholeIntrinsics{} : reg_.color_intrinsics;
  }
  const ColorRegistration& color_registration() const override { return reg_; }
  const std::vector<FrameFiles>& files() const noexcept { return files_; }
  const PinholeIntrinsics& intrinsics() const noexcept { return k_; }
  double metres_per_unit() const noexcept { return mpu_; }

  std::optional<std::size_t> size() const override { return files_.size(); }
  const Trajectory* ground_truth() const override { return gt_ ? &*gt_ : nullptr; }
  std::string kind() const override { return kind_; }
  double fps() const override { return fps_; }
  std::vector<std::string> notes() const override { return notes_; }
  void add_note(std::string n) { notes_.push_back(std::move(n)); }

 private:
  std::vector<std::string> notes_;
  std::string kind_;
  std::vector<FrameFiles> files_;
  PinholeIntrinsics k_;
  PinholeIntrinsics color_k_;  // invalid: color registered to depth
  ColorRegistration reg_;
  double mpu_;
  double fps_;
  std::optional<Trajectory> gt_;
  std::size_t pos_ = 0;
  // The first frame decoded (in stream order when frames are decoded one at a time): every
  // other frame must have its size.
  mutable std::mutex first_mutex_;
  mutable int first_w_ = 0, first_h_ = 0;
  mutable std::string first_name_;

  Frame decode(const FrameFiles& f) const {
    cv::Mat color = read_color_mat(f.color);
    cv::Mat depth = read_depth_mat(f.depth);
    {
      std::lock_guard<std::mutex> lock(first_mutex_);
      if (first_w_ == 0) {
        first_w_ = color.cols;
        first_h_ = color.rows;
        first_name_ = fs::path(f.color).filename().string();
      } else if (color.cols != first_w_ || color.rows != first_h_) {
        throw InputError(f.color, "image is " + size_text(color.cols, color.rows) + " but the first frame's (" +
                                      first_name_ + ") is " + size_text(first_w_, first_h_));
      }
    }
    if (depth.cols != color.cols || depth.rows != color.rows)
      throw InputError(f.depth, "depth image is " + size_text(depth.cols, depth.rows) +
                                    " but its color image (" + fs::path(f.color).filename().string() +
                                    ") is " + size_text(color.cols, color.rows));
    if ((k_.width > 0 || k_.height > 0) && (k_.width != depth.cols || k_.height != depth.rows))
      throw InputError(f.depth, "depth image is " + size_text(depth.cols, depth.rows) +
                                    " but the intrinsics are for " + size_text(k_.width, k_.height));
    invalidate_saturated(depth);
    Frame frame = wrap(color, depth, mpu_, k_, f.index, f.timestamp_s, ColorOrder::kBGR);
    frame.color_intrinsics = color_k_;
    if (frame.color_intrinsics.fx != 0.0 && frame.color_intrinsics.width == 0) {
      frame.color_intrinsics.width = color.cols;
      frame.color_intrinsics.height = color.rows;
    }
    return frame;
  }
};

/// Parses "frame-DIGITS.WHAT.EXT"; false for other names.
bool parse_7scenes_name(const std::string& name, std::string& digits, std::string& what, std::string& ext) {
  if (name.compare(0, 6, "frame-") != 0) return false;
  const auto d1 = name.find('.', 6);
  if (d1 == std::string::npos) return false;
  const auto d2 = name.find('.', d1 + 1);
  if (d2 == std::string::npos || name.find('.', d2 + 1) != std::string::npos) return false;
  digits = name.substr(6, d1 - 6);
  what = name.substr(d1 + 1, d2 - d1 - 1);
  ext = lower(name.substr(d2 + 1));
  return all_digits(digits);
}

bool has_7scenes_color(const std::vector<std::string>& names) {
  std::string d, w, e;
  for (const auto& n : names)
    if (parse_7scenes_name(n, d, w, e) && w == "color") return true;
  return false;
}

/// Numbered images "N.ext" in a folder: number -> file name.
std::map<std::size_t, std::string> numbered_images(const fs::path& dir,
                                                   const std::vector<std::string>& exts) {
  std::map<std::size_t, std::string> out;
  for (const std::string& name : list_folder(dir.string())) {
    const fs::path p(name);
    const std::string ext = lower(p.extension().string());
    std::size_t n = 0;
    if (std::find(exts.begin(), exts.end(), ext) == exts.end() || !parse_number(p.stem().string(), n))
      continue;
    if (!out.emplace(n, name).second)
      throw InputError(join(dir, name),
                       "two images with number " + std::to_string(n) + " (also " + out[n] + ")");
  }
  return out;
}

/// The color registration of a folder source: the option when set, else measured.
void decide_color_registration(ImageFolderSource& src, const FolderOptions& o) {
  ColorRegistration r;
  if (o.color_intrinsics) {
    r.color_intrinsics = *o.color_intrinsics;
    r.registered = r.color_intrinsics.fx == 0.0 || r.color_intrinsics.fy == 0.0;
    if (r.registered) r.color_intrinsics = PinholeIntrinsics{};
    r.how = "option (--color-intrinsics)";
  } else {
    const std::vector<FrameFiles>& files = src.files();
    std::vector<std::pair<std::string, std::string>> sample;
    const std::size_t n = files.size(), want = std::min<std::size_t>(5, n);
    for (std::size_t i = 0; i < want; ++i) {
      const FrameFiles& f = files[want == 1 ? 0 : i * (n - 1) / (want - 1)];
      sample.emplace_back(f.color, f.depth);
    }
    r = detect_color_registration(sample, src.intrinsics(), src.metres_per_unit());
  }
  src.set_color_registration(std::move(r));
}

}  // namespace

// ---- public API ------------------------------------------------------------------------

PinholeIntrinsics kinect_v1_color_intrinsics(int width, int height) {
  const double sx = width / 640.0, sy = height / 480.0;
  return make_k(525.0 * sx, 525.0 * sy, 320.0 * sx, 240.0 * sy, width, height);
}

ColorRegistration detect_color_registration(const std::vector<std::pair<std::string, std::string>>& files,
                                            const PinholeIntrinsics& depth_k, double metres_per_unit) {
  // The frames are measured at once, one job each (the counts are sums: the same whatever the
  // order), and summed in their order.
  struct Sample {
    bool used = false;
    EdgeAgreement a;
    int width = 0, height = 0;
  };
  const unsigned threads = std::min<unsigned>(resolve_threads(0), unsigned(files.size()));
  OrderedPool<Sample> pool(threads > 1 ? threads : 0);
  for (const auto& paths : files)
    pool.submit([&paths, &depth_k, metres_per_unit] {
      const auto& [color_path, depth_path] = paths;
      Sample s;
      cv::Mat gray, depth;
      try {
        const std::string bytes = read_text(color_path);
        gray = decode_image_grey(std::vector<unsigned char>(bytes.begin(), bytes.end()), color_path);
        depth = read_depth_mat(depth_path);
      } catch (const std::exception&) {
        return s;  // next() reports it
      }
      if (gray.empty() || depth.empty() || gray.depth() != CV_8U) return s;
      PinholeIntrinsics dk = depth_k;
      if (dk.width == 0 || dk.height == 0) {
        dk.width = depth.cols;
        dk.height = depth.rows;
      }
      if (dk.width != depth.cols || dk.height != depth.rows || !(dk.fx != 0.0 && dk.fy != 0.0)) return s;
      s.used = true;
      s.width = gray.cols;
      s.height = gray.rows;
      s.a = edge_agreement(depth, metres_per_unit, dk, gray, kinect_v1_color_intrinsics(s.width, s.height));
      return s;
    });
  EdgeAgreement a;
  int cw = 0, ch = 0;
  std::size_t frames = 0;
  while (pool.in_flight() > 0) {
    const Sample s = pool.pop();
    if (!s.used) continue;
    a.edges += s.a.edges;
    a.registered += s.a.registered;
    a.unregistered += s.a.unregistered;
    cw = s.width;
    ch = s.height;
    ++frames;
  }
  ColorRegistration r;
  if (frames == 0 || a.edges < 500) {
    r.how = "assumed (" + std::string(frames == 0 ? "no frame could be read" : "too few depth edges") +
            " to measure; registered is the default)";
    return r;
  }
  r.agreement_registered = double(a.registered) / double(a.edges);
  r.agreement_unregistered = double(a.unregistered) / double(a.edges);
  const std::string figures = "edge agreement " + two_decimals(r.agreement_unregistered) +
                              " unregistered (Kinect v1 color camera) vs " + two_decimals(r.agreement_registered) +
                              " registered, " + std::to_string(frames) + " frames";
  if (r.agreement_unregistered >= r.agreement_registered + kColorRegistrationMinGain &&
      r.agreement_unregistered >= kColorRegistrationMinRatio * r.agreement_registered) {
    r.registered = false;
    r.color_intrinsics = kinect_v1_color_intrinsics(cw, ch);
    r.how = "measured (" + figures + ")";
  } else if (r.agreement_registered >= r.agreement_unregistered + kColorRegistrationMinGain) {
    r.how = "measured (" + figures + ")";
  } else {
    r.how = "measured, not clearly either (" + figures + "): registered, the default";
  }
  return r;
}

std::optional<PinholeIntrinsics> tum_intrinsics(const std::string& name) {
  const std::string n = lower(name);
  if (n == "fr1" || n == "freiburg1") return make_k(517.3, 516.5, 318.6, 255.3, 640, 480);
  if (n == "fr2" || n == "freiburg2") return make_k(520.9, 521.0, 325.1, 249.7, 640, 480);
  if (n == "fr3" || n == "freiburg3") return make_k(535.4, 539.2, 320.1, 247.6, 640, 480);
  return std::nullopt;
}

std::unique_ptr<FrameSource> open_7scenes(const std::string& folder, const FolderOptions& o) {
  require_folder(folder);
  const fs::path dir(folder);
  const double fps = positive_option(o.fps, 30.0, "fps");
  const double scale = positive_option(o.depth_scale, 1000.0, "depth scale");

  struct Entry {
    std::string digits, color, depth, pose;
  };
  std::map<std::size_t, Entry> frames;
  for (const std::string& name : list_folder(folder)) {
    std::string digits, what, ext;
    std::size_t n = 0;
    if (!parse_7scenes_name(name, digits, what, ext) || !parse_number(digits, n)) continue;
    Entry& e = frames[n];
    std::string* slot = nullptr;
    if (what == "color" && (ext == "jpg" || ext == "jpeg" || ext == "png"))
      slot = &e.color;
    else if (what == "depth" && ext == "png")
      slot = &e.depth;
    else if (what == "pose" && ext == "txt")
      slot = &e.pose;
    if (!slot) continue;
    if (!slot->empty())
      throw InputError(join(dir, name),
                       "frame " + std::to_string(n) + " has two " + what + " files (also " + *slot + ")");
    *slot = name;
    e.digits = digits;
  }

  std::vector<FrameFiles> files;
  std::optional<Trajectory> gt;
  for (const auto& [n, e] : frames) {
    if (e.color.empty() && e.depth.empty()) continue;  // a pose without images
    if (e.color.empty())
      throw InputError(join(dir, e.depth),
                       "depth image has no color image frame-" + e.digits + ".color.jpg|png");
    if (e.depth.empty())
      throw InputError(join(dir, "frame-" + e.digits + ".depth.png"),
                       "depth image does not exist (" + e.color + " has none)");
    FrameFiles f;
    f.index = n;
    f.timestamp_s = double(n) / fps;
    f.color = join(dir, e.color);
    f.depth = join(dir, e.depth);
    if (!e.pose.empty()) {
      if (!gt) gt.emplace();
      gt->push_back(f.timestamp_s, read_pose_matrix(join(dir, e.pose)));
    }
    files.push_back(std::move(f));
  }
  if (files.empty())
    throw InputError(folder, "no 7-Scenes frames (frame-NNNNNN.color.jpg|png) in the folder");

  PinholeIntrinsics k;
  bool default_k = false;
  if (o.intrinsics) {
    k = *o.intrinsics;
  } else if (auto named = named_intrinsics(o.intrinsics_name, dir)) {
    k = *named;
  } else {
    // In the folder, or (3DMatch: scene/camera-intrinsics.txt, scene/seq-01/frame-*) above it.
    const fs::path parent = dir.lexically_normal().filename().empty()
                                ? dir.lexically_normal().parent_path().parent_path()
                                : dir.lexically_normal().parent_path();
    std::string k_file;
    for (const fs::path& d : {dir, parent})
      for (const char* name : {"camera-intrinsics.txt", "intrinsics.K.txt"})
        if (k_file.empty() && !d.empty() && is_file(d / name)) k_file = (d / name).string();
    // Else the 7-Scenes / KinectFusion depth camera default.
    k = k_file.empty() ? make_k(585.0, 585.0, 320.0, 240.0) : read_k_matrix_file(k_file);
    if (k_file.empty()) default_k = true;
  }
  auto src = std::make_unique<ImageFolderSource>("7scenes", std::move(files), k, 1.0 / scale, fps, std::move(gt));
  if (default_k)
    src->add_note("no intrinsics given or found (camera-intrinsics.txt): the 7-Scenes depth camera's fx 585 fy 585 "
                  "cx 320 cy 240 are assumed; --intrinsics sets them");
  // A jump in the frame numbers is a gap in time (30 frames a second): say where.
  const auto& fl = src->files();
  for (std::size_t i = 1; i < fl.size(); ++i)
    if (fl[i].index - fl[i - 1].index > 30) {
      src->add_note("frame numbers jump from " + std::to_string(fl[i - 1].index) + " to " + std::to_string(fl[i].index) +
                    " (" + std::to_string(fl[i].index - fl[i - 1].index - 1) + " frames missing)");
      break;  // the first one; more would be noise
    }
  // 7-Scenes frames are the raw, unregistered Kinect streams (the color camera has a wider
  // field of view than the depth camera); other data in this layout are registered: measured.
  decide_color_registration(*src, o);
  return src;
}

std::unique_ptr<FrameSource> open_tum(const std::string& folder, const FolderOptions& o) {
  require_folder(folder);
  const fs::path dir(folder);
  const double scale = positive_option(o.depth_scale, 5000.0, "depth scale");
  const std::string rgb_path = join(dir, "rgb.txt"), depth_path = join(dir, "depth.txt");
  if (!is_file(rgb_path)) throw InputError(rgb_path, "TUM image list " + why_not_a_file(rgb_path));
  if (!is_file(depth_path)) throw InputError(depth_path, "TUM image list " + why_not_a_file(depth_path));
  const std::vector<TumListEntry> rgb = read_tum_list(rgb_path);
  const std::vector<TumListEntry> depth = read_tum_list(depth_path);
  for (const auto* list : {&rgb, &depth}) {
    const std::string& name = list == &rgb ? rgb_path : depth_path;
    if (list->empty()) throw InputError(name, "the list names no images");
    for (const TumListEntry& e : *list)
      if (!is_file(dir / e.path)) throw InputError(name, "image '" + excerpt(e.path) + "' " + why_not_a_file(dir / e.path), e.line);
  }
  const auto pairs = associate_tum_lists(rgb, depth, 0.02);
  if (pairs.empty())
    throw InputError(folder, "no rgb.txt / depth.txt entries are within 0.02 s of each other");

  std::vector<FrameFiles> files;
  files.reserve(pairs.size());
  for (const auto& [i, j] : pairs) {
    FrameFiles f;
    f.index = files.size();
    f.timestamp_s = rgb[i].timestamp_s;
    f.color = join(dir, rgb[i].path);
    f.depth = join(dir, depth[j].path);
    files.push_back(std::move(f));
  }
  double fps = 0.0;
  if (o.fps)
    fps = positive_option(o.fps, 30.0, "fps");
  else if (files.size() > 1 && files.back().timestamp_s > files.front().timestamp_s)
    fps = double(files.size() - 1) / (files.back().timestamp_s - files.front().timestamp_s);

  std::optional<Trajectory> gt;
  if (is_file(dir / "groundtruth.txt")) gt = read_tum(join(dir, "groundtruth.txt"));

  PinholeIntrinsics k;
  std::string k_note;
  if (o.intrinsics) {
    k = *o.intrinsics;
  } else if (auto named = named_intrinsics(o.intrinsics_name, dir)) {
    k = *named;
  } else if (auto file = folder_intrinsics_file(dir)) {
    k = *file;
  } else {
    const std::string base = lower(dir.lexically_normal().filename().empty()
                                       ? dir.lexically_normal().parent_path().filename().string()
                                       : dir.lexically_normal().filename().string());
    std::optional<PinholeIntrinsics> guess;
    const char* guessed = nullptr;
    for (const char* n : {"freiburg1", "freiburg2", "freiburg3"})
      if (base.find(n) != std::string::npos) guess = tum_intrinsics(n), guessed = n;
    k = guess ? *guess : generic_kinect_intrinsics();
    k_note = guess ? std::string("no intrinsics given or found: the TUM ") + guessed +
                         " camera's are assumed from the folder's name; --intrinsics sets them"
                   : "no intrinsics given or found: a generic Kinect's (fx 525 fy 525) are assumed; --intrinsics sets them";
  }
  auto src = std::make_unique<ImageFolderSource>("tum", std::move(files), k, 1.0 / scale, fps, std::move(gt));
  if (!k_note.empty()) src->add_note(k_note);
  if (pairs.size() < rgb.size())
    src->add_note(std::to_string(rgb.size() - pairs.size()) + " of " + std::to_string(rgb.size()) +
                  " rgb.txt frames have no depth.txt frame within 0.02 s and are left out");
  decide_color_registration(*src, o);
  return src;
}

std::unique_ptr<FrameSource> open_pose_list(const std::string& folder, const FolderOptions& o) {
  require_folder(folder);
  const fs::path dir(folder);
  const double fps = positive_option(o.fps, 30.0, "fps");
  const double scale = positive_option(o.depth_scale, 1000.0, "depth scale");
  const fs::path color_dir = dir / "color", depth_dir = dir / "depth";
  if (!is_dir(color_dir))
    throw InputError(color_dir.string(), "no such folder (a pose-list folder has color/ and depth/)");
  if (!is_dir(depth_dir))
    throw InputError(depth_dir.string(), "no such folder (a pose-list folder has color/ and depth/)");
  const auto colors = numbered_images(color_dir, {".png", ".jpg", ".jpeg", ".ppm", ".bmp", ".tif", ".tiff"});
  const auto depths = numbered_images(depth_dir, {".png", ".pgm", ".tif", ".tiff"});
  if (colors.empty()) throw InputError(color_dir.string(), "no numbered color images (N.png or N.jpg)");

  std::vector<FrameFiles> files;
  for (const auto& [n, name] : colors) {
    const auto d = depths.find(n);
    if (d == depths.end())
      throw InputError(join(color_dir, name), "has no depth image depth/" + std::to_string(n) + ".png|pgm");
    FrameFiles f;
    f.index = n;
    f.timestamp_s = double(n) / fps;
    f.color = join(color_dir, name);
    f.depth = join(depth_dir, d->second);
    files.push_back(std::move(f));
  }
  for (const auto& [n, name] : depths)
    if (!colors.count(n))
      throw InputError(join(depth_dir, name), "has no color image color/" + std::to_string(n) + ".png|jpg");

  std::optional<Trajectory> gt;
  const std::string pose_path = join(dir, "pose.txt");
  if (is_file(pose_path)) {
    const std::vector<Pose> poses = read_pose_lines(pose_path);
    if (poses.size() != files.size())
      throw InputError(pose_path, "has " + std::to_string(poses.size()) + " poses but the folder has " +
                                      std::to_string(files.size()) + " frames");
    gt.emplace();
    for (std::size_t i = 0; i < poses.size(); ++i) gt->push_back(files[i].timestamp_s, poses[i]);
  }

  PinholeIntrinsics k;
  if (o.intrinsics) {
    k = *o.intrinsics;
  } else if (auto named = named_intrinsics(o.intrinsics_name, dir)) {
    k = *named;
  } else if (auto file = folder_intrinsics_file(dir)) {
    k = *file;
  } else {
    k = generic_kinect_intrinsics();
  }
  auto src = std::make_unique<ImageFolderSource>("pose-list", std::move(files), k, 1.0 / scale, fps,
                                                 std::move(gt));
  decide_color_registration(*src, o);
  return src;
}

std::unique_ptr<FrameSource> open_folder(const std::string& folder, const FolderOptions& o) {
  require_folder(folder);
  const std::vector<std::string> names = list_folder(folder);
  const fs::path dir(folder);
  if (names.empty()) throw InputError(folder, "empty folder: no images or image lists");
  if (has_7scenes_color(names)) return open_7scenes(folder, o);
  if (is_file(dir / "rgb.txt") && is_file(dir / "depth.txt")) return open_tum(folder, o);
  if (is_dir(dir / "color") && is_dir(dir / "depth")) return open_pose_list(folder, o);
  throw InputError(
      folder,
      "not a known data-set folder: expected frame-NNNNNN.color.jpg|png files (7-Scenes), rgb.txt and "
      "depth.txt (TUM) or color/ and depth/ folders (pose list)");
}

}  // namespace ifs
