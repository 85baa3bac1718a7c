// Demo files: what one connection received from a howl server (the transport's connect, receive
// and disconnect events with their arrival times), so a playback feeds the same bytes to a
// client session and the match happens again, animation included.
//
// Layout, little-endian throughout:
//   header  "HOWLDEMO" | u16 format version | u16 protocol version | u8 source |
//           str level | u32 level checksum | u16 tick rate | u16 snapshot rate |
//           str player name | u8 rig count | rig count x str rig profile
//   records u8 kind | u64 time (microseconds since the recording began) | payload
//           kConnect: nothing; kReceive: u8 channel | u32 length | bytes; kDisconnect: u32 reason
//   end     u8 kEnd | u32 record count
// str is u16 length | bytes. The end record is written on a clean close. A file without it was
// cut short (a server or client killed mid-match): it is read up to its last whole record, and
// Demo::cut_short says where, so a playback never ends early without saying so.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "common/net/transport.hpp"

namespace howl {

inline constexpr char kDemoMagic[8] = {'H', 'O', 'W', 'L', 'D', 'E', 'M', 'O'};
inline constexpr uint16_t kDemoFormatVersion = 1;
// Bounds a reader holds every file to, whoever wrote it.
inline constexpr size_t kMaxDemoBytes = size_t{1} << 30;  // 1 GiB: hours of a full server
inline constexpr size_t kMaxDemoRigs = 16;
inline constexpr size_t kMaxDemoStringBytes = 256;

enum class DemoSource : uint8_t { kClient = 0, kServer = 1 };

struct DemoHeader {
  uint16_t format_version = kDemoFormatVersion;
  uint16_t protocol_version = 0;  // the protocol the recorded packets speak
  DemoSource source = DemoSource::kClient;
  std::string level;            // the level's file name, as the Welcome names it
  uint32_t level_checksum = 0;  // FNV-1a of the level file's bytes, 0 when unknown
  uint16_t tick_rate = 0;       // the server's, ticks per second
  uint16_t snapshot_rate = 0;   // snapshots per second
  // The recording client's own name: it went out in the Hello, so no received packet has it.
  std::string player_name;
  std::vector<std::string> rigs;  // rig profile files the players were animated with
};

struct DemoRecord {
  uint64_t time_us = 0;  // microseconds since the recording began
  NetEvent event;        // kConnect, kReceive (channel, bytes) or kDisconnect (data = reason)
};

struct Demo {
  DemoHeader header;
  std::vector<DemoRecord> records;  // by time, never decreasing
  // Empty for a whole file; else one line saying where the file ends before its end record
  // (the records before that point are all here).
  std::string cut_short;
  double DurationS() const {
    return records.empty() ? 0.0 : static_cast<double>(records.back().time_us) * 1e-6;
  }
};

// Parses a demo. False with a one-line *error saying what is wrong and where: not a demo, another
// format or protocol version, a header cut short, or a record out of its bounds. A file that
// ends inside or after a record without its end record parses, with demo->cut_short set.
bool ParseDemo(std::span<const uint8_t> bytes, Demo* demo, std::string* error);
// Reads and parses `path` (at most kMaxDemoBytes); *error starts with the path.
bool LoadDemo(const std::string& path, Demo* demo, std::string* error);

// FNV-1a over a file's bytes, for DemoHeader::level_checksum.
uint32_t DemoChecksum(std::span<const uint8_t> bytes);
// DemoChecksum of a file's bytes; 0 when it cannot be read.
uint32_t FileChecksum(const std::string& path);

// Writes a demo as it happens. Records reach the disk in order; Close() writes the end record.
class DemoWriter {
 public:
  DemoWriter() = default;
  ~DemoWriter();
  DemoWriter(const DemoWriter&) = delete;
  DemoWriter& operator=(const DemoWriter&) = delete;

  // Creates `path` (replacing it) and writes the header; false with *error.
  bool Open(const std::string& path, const DemoHeader& header, std::string* error);
  bool IsOpen() const { return file_ != nullptr; }
  // Appends one transport event (kNone is ignored). `time_us` earlier than the previous
  // record's is written as the previous one's, so the file stays in order.
  void Write(uint64_t time_us, const NetEvent& event);
  // Hands what is written so far to the operating system, so a process killed after this loses
  // none of it.
  void Flush();
  // Writes the end record and closes; false when a write failed along the way.
  bool Close(std::string* error);
  uint32_t Records() const { return records_; }

 private:
  void Put(std::span<const uint8_t> bytes);

  std::FILE* file_ = nullptr;
  std::string path_;
  uint64_t last_time_us_ = 0;
  uint32_t records_ = 0;
  bool failed_ = false;
};

// How a header names the rig profile at `path`: relative to the installed assets when it lies
// there ("characters/wolf.rig.json"), else the path as given.
std::string DemoRigName(const std::string& path);

// The bytes DemoWriter writes, in memory (for tests and the fuzz seeds).
std::vector<uint8_t> SerializeDemo(const Demo& demo);

}  // namespace howl
