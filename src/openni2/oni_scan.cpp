// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// A structural walk over an .oni file: which nodes it declares and how many frames it holds.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include <ifs/core/error.hpp>

#include "oni_format.hpp"

namespace ifs::oni_detail {

namespace {

namespace fs = std::filesystem;

std::uint16_t get_u16(const unsigned char* p) { return std::uint16_t(p[0] | p[1] << 8); }
std::uint32_t get_u32(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

struct Version {
  int major, minor, maintenance;
  long build;
  long key() const { return ((long(major) * 256 + minor) * 65536 + maintenance) * 65536 + build; }
};

OniScan::Node* find_node(OniScan& s, std::uint32_t id) {
  for (OniScan::Node& n : s.nodes)
    if (n.id == id) return &n;
  return nullptr;
}

/// Decodes the fields of a node-added record (any of its three versions) into `node`.
bool parse_node_added(const std::vector<unsigned char>& f, std::uint32_t type, OniScan::Node& node) {
  if (f.size() < 4) return false;
  const std::uint32_t len = get_u32(f.data());
  if (len == 0 || std::size_t(len) + 12 > f.size()) return false;
  node.name.assign(reinterpret_cast<const char*>(f.data() + 4), len - 1);
  node.name = node.name.c_str();  // up to the first NUL
  const unsigned char* p = f.data() + 4 + len;
  node.type = get_u32(p);
  node.codec = get_u32(p + 4);
  if (type == kNodeAdded1004) {
    node.declared_frames = 0;
    node.count_in_data_begin = true;  // the count is in the node's DATA_BEGIN record
    return true;
  }
  if (std::size_t(len) + 16 > f.size()) return false;
  node.declared_frames = get_u32(p + 8);
  return true;
}

}  // namespace

OniScan scan_oni(const std::string& path) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path, "no such file");
  if (fs::is_directory(st)) throw InputError(path, "is a folder, not an .oni file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be opened for reading");

  OniScan scan;
  scan.file_size = fs::file_size(path, ec);
  if (ec) throw InputError(path, "cannot be read: " + ec.message());

  unsigned char h[kFileHeaderSize];
  if (scan.file_size < kFileHeaderSize || !in.read(reinterpret_cast<char*>(h), sizeof h) ||
      std::memcmp(h, "NI10", 4) != 0)
    throw InputError(path, "not an OpenNI recording (no NI10 header)");
  const Version v{h[4], h[5], get_u16(h + 6), long(get_u32(h + 8))};
  const Version oldest{1, 0, 0, 4}, newest{1, 0, 1, 0};
  if (v.key() < oldest.key() || v.key() > newest.key())
    throw InputError(path, "unsupported OpenNI recording version " + std::to_string(v.major) + "." +
                               std::to_string(v.minor) + "." + std::to_string(v.maintenance) + "." +
                               std::to_string(v.build) + " (OpenNI2 plays 1.0.0.4 to 1.0.1.0)");
  const std::size_t hs = v.key() >= newest.key() ? kRecordHeaderSize : kRecordHeaderSize32;

  std::uint64_t off = kFileHeaderSize;
  std::vector<unsigned char> fields;
  while (off < scan.file_size) {
    unsigned char r[kRecordHeaderSize];
    if (scan.file_size - off < hs) {
      scan.cut_off = true;
      scan.cut_off_at = off;
      break;
    }
    in.seekg(std::streamoff(off));
    if (!in.read(reinterpret_cast<char*>(r), std::streamsize(hs)))
      throw InputError(path, "cannot be read at byte " + std::to_string(off));
    const std::uint32_t magic = get_u32(r), type = get_u32(r + 4), id = get_u32(r + 8);
    const std::uint32_t fields_size = get_u32(r + 12), payload_size = get_u32(r + 16);
    if (magic != kRecordMagic || fields_size < hs)
      throw InputError(path, "corrupt OpenNI recording: no valid record at byte " + std::to_string(off));
    const std::uint64_t total = std::uint64_t(fields_size) + payload_size;
    if (total > scan.file_size - off) {
      scan.cut_off = true;
      scan.cut_off_at = off;
      break;
    }
    switch (type) {
      case kNodeAdded1004:
      case kNodeAdded1005:
      case kNodeAdded: {
        if (fields_size - hs > 65536)
          throw InputError(path, "corrupt OpenNI recording: oversized node record at byte " + std::to_string(off));
        fields.resize(fields_size - hs);
        if (!in.read(reinterpret_cast<char*>(fields.data()), std::streamsize(fields.size())))
          throw InputError(path, "cannot be read at byte " + std::to_string(off));
        OniScan::Node node;
        node.id = id;
        if (!parse_node_added(fields, type, node))
          throw InputError(path, "corrupt OpenNI recording: bad node record at byte " + std::to_string(off));
        if (OniScan::Node* old = find_node(scan, id)) {
          node.data_records = old->data_records;
          *old = node;
        } else {
          scan.nodes.push_back(node);
        }
        break;
      }
      case kNodeDataBegin: {
        OniScan::Node* n = find_node(scan, id);
        unsigned char b[4];
        if (n && n->count_in_data_begin && fields_size >= hs + 4 && in.read(reinterpret_cast<char*>(b), 4))
          n->declared_frames = get_u32(b);
        break;
      }
      case kNewData:
        if (OniScan::Node* n = find_node(scan, id)) ++n->data_records;
        break;
      default:
        break;
    }
    off += total;
    if (type == kEnd) {
      scan.end_record = true;
      break;  // OpenNI2's own recorder may leave stale bytes after END
    }
  }
  in.clear();
  return scan;
}

}  // namespace ifs::oni_detail
