// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Internal to ifs::openni2: the OpenNI recording container ("NI10", the format OpenNI 1.x and
// OpenNI2 write and play) as far as ifs reads and writes it, and a structural scanner that
// explains why a file cannot be played. Written from the format as OpenNI2 2.2 reads it
// (PlayerNode / DataRecords); no OpenNI code is used.
//
// Layout (all little-endian, packed):
//   file header (24 bytes): "NI10", version {u8 major, u8 minor, u16 maintenance, u32 build},
//                           u64 max timestamp [us], u32 max node id
//   records, each: u32 magic "NIR\0", u32 type, u32 node id, u32 fields size (this header
//                  included), u32 payload size, u64 undo position (u32 before version 1.0.1.0)
//                  then the fields, then the payload.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ifs::oni_detail {

constexpr std::uint32_t kRecordMagic = 0x0052494E;  // "NIR\0"
constexpr std::size_t kFileHeaderSize = 24;
constexpr std::size_t kRecordHeaderSize = 28;       // 64-bit undo position (version >= 1.0.1.0)
constexpr std::size_t kRecordHeaderSize32 = 24;     // older files

enum RecordType : std::uint32_t {
  kNodeAdded1004 = 0x02,
  kIntProperty = 0x03,
  kRealProperty = 0x04,
  kStringProperty = 0x05,
  kGeneralProperty = 0x06,
  kNodeRemoved = 0x07,
  kNodeDataBegin = 0x08,
  kNodeStateReady = 0x09,
  kNewData = 0x0A,
  kEnd = 0x0B,
  kNodeAdded1005 = 0x0C,
  kNodeAdded = 0x0D,
  kSeekTable = 0x0E,
};

enum NodeType : std::uint32_t { kNodeDevice = 1, kNodeDepth = 2, kNodeImage = 3, kNodeIr = 5 };

constexpr std::uint32_t codec_id(char a, char b, char c, char d) {
  return std::uint32_t(std::uint8_t(a)) | std::uint32_t(std::uint8_t(b)) << 8 |
         std::uint32_t(std::uint8_t(c)) << 16 | std::uint32_t(std::uint8_t(d)) << 24;
}
constexpr std::uint32_t kCodecUncompressed = codec_id('N', 'O', 'N', 'E');
constexpr std::uint32_t kCodecJpeg = codec_id('J', 'P', 'E', 'G');
constexpr std::uint32_t kCodec16zEmbTables = codec_id('1', '6', 'z', 'T');

/// The largest frame OpenNI2's player accepts (its buffers hold 1600x1200 at 3 bytes a pixel).
constexpr std::size_t kMaxFrameBytes = 1600u * 1200u * 3u;

/// What a structural walk over an .oni file found.
struct OniScan {
  struct Node {
    std::uint32_t id = 0;
    std::uint32_t type = 0;
    std::string name;
    std::uint32_t codec = 0;
    /// Frames the node-added record declares; 0xFFFFFFFF from an OpenNI2 recording that was
    /// never closed properly (unknown).
    std::uint32_t declared_frames = 0;
    std::size_t data_records = 0;  ///< complete NEW_DATA records found
    bool count_in_data_begin = false;  ///< a 1.0.0.4 node: the count is in its DATA_BEGIN record
  };
  std::vector<Node> nodes;
  bool end_record = false;      ///< the END record was reached
  bool cut_off = false;         ///< a record runs past the end of the file
  std::uint64_t cut_off_at = 0; ///< byte offset of that record
  std::uint64_t file_size = 0;

  /// The first node of `type`, or nullptr.
  const Node* first(std::uint32_t type) const {
    for (const Node& n : nodes)
      if (n.type == type) return &n;
    return nullptr;
  }
};

/// Walks the records of an .oni file (headers only; payloads are skipped). Throws InputError
/// naming the file when it is missing, unreadable, not an OpenNI recording, of an unsupported
/// version or structurally corrupt. A record cut off by the end of the file is reported in
/// OniScan::cut_off rather than thrown, so that the caller can say how much is missing.
OniScan scan_oni(const std::string& path);

/// Brings OpenNI2 up once per process with its console log off. Throws std::runtime_error
/// when it cannot be initialised.
void ensure_openni();

/// OpenNI2's last error text, trimmed of tabs and newlines ("" when there is none).
std::string openni_error();

/// Runs `task` on ifs's one OpenNI2 thread and waits for it; rethrows what it throws. Every
/// OpenNI2 call of ifs runs there, for two reasons found the hard way:
///  - OpenNI2 wakes every thread that ever waited for frames whenever any frame arrives, and a
///    waiting thread woken without a frame of its own asks its player for one more; two frames
///    then come for one request and the first is overwritten before it is read. With one
///    waiting thread no wake is spurious.
///  - Debian's OpenNI2 2.2 keeps per-thread state for each thread that calls it and, when a new
///    thread calls it, probes the earlier ones with pthread_kill(tid, 0): once one of them has
///    exited, that probe is undefined behaviour and crashes. One long-lived thread is safe.
void run_on_playback_thread(const std::function<void()>& task);

}  // namespace ifs::oni_detail
