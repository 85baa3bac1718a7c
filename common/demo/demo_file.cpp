#include "common/demo/demo_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "common/net/protocol.hpp"

namespace howl {

namespace {

enum RecordKind : uint8_t { kConnect = 1, kReceive = 2, kDisconnect = 3, kEnd = 0xFF };

class Out {
 public:
  explicit Out(std::vector<uint8_t>* bytes) : bytes_(*bytes) {}
  void U8(uint8_t v) { bytes_.push_back(v); }
  void U16(uint16_t v) { Le(v, 2); }
  void U32(uint32_t v) { Le(v, 4); }
  void U64(uint64_t v) { Le(v, 8); }
  void Str(const std::string& s) {
    const size_t n = std::min(s.size(), kMaxDemoStringBytes);
    U16(static_cast<uint16_t>(n));
    bytes_.insert(bytes_.end(), s.begin(), s.begin() + static_cast<std::ptrdiff_t>(n));
  }
  void Bytes(std::span<const uint8_t> b) { bytes_.insert(bytes_.end(), b.begin(), b.end()); }

 private:
  void Le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i)
      bytes_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t>& bytes_;
};

// Bounded reads: every read checks what is left, and the first failure names its field and
// offset.
class In {
 public:
  explicit In(std::span<const uint8_t> bytes) : bytes_(bytes) {}
  size_t Offset() const { return at_; }
  size_t Left() const { return bytes_.size() - at_; }
  bool U8(uint8_t* v) { return Le(v, 1); }
  bool U16(uint16_t* v) { return Le(v, 2); }
  bool U32(uint32_t* v) { return Le(v, 4); }
  bool U64(uint64_t* v) { return Le(v, 8); }
  bool Str(std::string* s, size_t max) {
    uint16_t n;
    if (!U16(&n) || n > max || n > Left()) return false;
    s->assign(reinterpret_cast<const char*>(bytes_.data() + at_), n);
    at_ += n;
    return true;
  }
  bool Bytes(std::vector<uint8_t>* out, size_t n) {
    if (n > Left()) return false;
    out->assign(bytes_.begin() + static_cast<std::ptrdiff_t>(at_),
                bytes_.begin() + static_cast<std::ptrdiff_t>(at_ + n));
    at_ += n;
    return true;
  }

 private:
  template <class T>
  bool Le(T* v, int n) {
    if (Left() < static_cast<size_t>(n)) return false;
    uint64_t x = 0;
    for (int i = 0; i < n; ++i)
      x |= uint64_t{bytes_[at_ + static_cast<size_t>(i)]} << (8 * i);
    at_ += static_cast<size_t>(n);
    *v = static_cast<T>(x);
    return true;
  }
  std::span<const uint8_t> bytes_;
  size_t at_ = 0;
};

void AppendHeader(const DemoHeader& h, std::vector<uint8_t>* bytes) {
  Out out(bytes);
  out.Bytes({reinterpret_cast<const uint8_t*>(kDemoMagic), sizeof(kDemoMagic)});
  out.U16(h.format_version);
  out.U16(h.protocol_version);
  out.U8(static_cast<uint8_t>(h.source));
  out.Str(h.level);
  out.U32(h.level_checksum);
  out.U16(h.tick_rate);
  out.U16(h.snapshot_rate);
  out.Str(h.player_name);
  const size_t rigs = std::min(h.rigs.size(), kMaxDemoRigs);
  out.U8(static_cast<uint8_t>(rigs));
  for (size_t i = 0; i < rigs; ++i)
    out.Str(h.rigs[i]);
}

// False for kNone, which is not recorded.
bool AppendRecord(uint64_t time_us, const NetEvent& e, std::vector<uint8_t>* bytes) {
  Out out(bytes);
  switch (e.kind) {
    case NetEvent::Kind::kConnect:
      out.U8(kConnect);
      out.U64(time_us);
      return true;
    case NetEvent::Kind::kReceive:
      out.U8(kReceive);
      out.U64(time_us);
      out.U8(static_cast<uint8_t>(e.channel));
      out.U32(static_cast<uint32_t>(e.bytes.size()));
      out.Bytes(e.bytes);
      return true;
    case NetEvent::Kind::kDisconnect:
      out.U8(kDisconnect);
      out.U64(time_us);
      out.U32(e.data);
      return true;
    case NetEvent::Kind::kNone:
      break;
  }
  return false;
}

void AppendEnd(uint32_t records, std::vector<uint8_t>* bytes) {
  Out out(bytes);
  out.U8(kEnd);
  out.U32(records);
}

}  // namespace

uint32_t DemoChecksum(std::span<const uint8_t> bytes) {
  uint32_t h = 2166136261u;
  for (uint8_t b : bytes) {
    h ^= b;
    h *= 16777619u;
  }
  return h;
}

uint32_t FileChecksum(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return 0;
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)),
                             std::istreambuf_iterator<char>());
  return file.bad() ? 0 : DemoChecksum(bytes);
}

bool ParseDemo(std::span<const uint8_t> bytes, Demo* demo, std::string* error) {
  *demo = Demo{};
  if (bytes.size() > kMaxDemoBytes) {
    *error = "larger than " + std::to_string(kMaxDemoBytes >> 20) + " MiB";
    return false;
  }
  if (bytes.size() < sizeof(kDemoMagic) ||
      std::memcmp(bytes.data(), kDemoMagic, sizeof(kDemoMagic)) != 0) {
    *error = "not a howl demo (no HOWLDEMO header)";
    return false;
  }
  In in(bytes.subspan(sizeof(kDemoMagic)));
  DemoHeader& h = demo->header;
  auto header_error = [&](const char* field) {
    *error = std::string("header cut short or out of bounds: ") + field + " at byte " +
             std::to_string(sizeof(kDemoMagic) + in.Offset());
    return false;
  };
  if (!in.U16(&h.format_version)) return header_error("format version");
  if (h.format_version != kDemoFormatVersion) {
    *error = "demo format version " + std::to_string(h.format_version) +
             "; this build reads version " + std::to_string(kDemoFormatVersion);
    return false;
  }
  if (!in.U16(&h.protocol_version)) return header_error("protocol version");
  if (h.protocol_version != kProtocolVersion) {
    *error = "recorded with protocol version " + std::to_string(h.protocol_version) +
             "; this build plays version " + std::to_string(kProtocolVersion);
    return false;
  }
  uint8_t source;
  if (!in.U8(&source) || source > static_cast<uint8_t>(DemoSource::kServer))
    return header_error("source");
  h.source = static_cast<DemoSource>(source);
  if (!in.Str(&h.level, kMaxLevelNameBytes)) return header_error("level");
  if (!in.U32(&h.level_checksum)) return header_error("level checksum");
  if (!in.U16(&h.tick_rate) || h.tick_rate == 0) return header_error("tick rate");
  if (!in.U16(&h.snapshot_rate) || h.snapshot_rate == 0) return header_error("snapshot rate");
  if (!in.Str(&h.player_name, kMaxNameBytes)) return header_error("player name");
  uint8_t rigs;
  if (!in.U8(&rigs) || rigs > kMaxDemoRigs) return header_error("rig count");
  h.rigs.resize(rigs);
  for (std::string& rig : h.rigs) {
    if (!in.Str(&rig, kMaxDemoStringBytes)) return header_error("rig profile");
  }

  const size_t base = sizeof(kDemoMagic);
  auto record_error = [&](size_t start, const std::string& what) {
    *error = "record " + std::to_string(demo->records.size() + 1) + " at byte " +
             std::to_string(base + start) + ": " + what;
    return false;
  };
  // The file ends at or inside the record at `start`: keep the records before it.
  auto cut = [&](size_t start) {
    const double at_s =
        demo->records.empty() ? 0.0 : static_cast<double>(demo->records.back().time_us) * 1e-6;
    char when[32];
    std::snprintf(when, sizeof when, "%.1f", at_s);
    demo->cut_short = "cut short at byte " + std::to_string(base + start) + " after " +
                      std::to_string(demo->records.size()) + " records (" + when +
                      " s): the recording did not finish";
    return true;
  };
  uint64_t last_time = 0;
  while (true) {
    const size_t start = in.Offset();
    uint8_t kind;
    if (!in.U8(&kind)) return cut(start);
    if (kind == kEnd) {
      uint32_t count;
      if (!in.U32(&count)) return cut(start);
      if (count != demo->records.size()) {
        return record_error(start, "end record counts " + std::to_string(count) +
                                       " records, the file has " +
                                       std::to_string(demo->records.size()));
      }
      if (in.Left() != 0) {
        return record_error(start, std::to_string(in.Left()) + " bytes after the end record");
      }
      return true;
    }
    DemoRecord r;
    if (!in.U64(&r.time_us)) return cut(start);
    if (r.time_us < last_time) return record_error(start, "time goes backwards");
    last_time = r.time_us;
    switch (kind) {
      case kConnect:
        r.event.kind = NetEvent::Kind::kConnect;
        break;
      case kReceive: {
        r.event.kind = NetEvent::Kind::kReceive;
        uint8_t channel;
        uint32_t length;
        if (!in.U8(&channel) || !in.U32(&length)) return cut(start);
        if (channel >= kChannelCount) return record_error(start, "bad channel");
        if (length > kMaxPacketBytes) {
          return record_error(start, "packet of " + std::to_string(length) + " bytes (limit " +
                                         std::to_string(kMaxPacketBytes) + ")");
        }
        r.event.channel = channel;
        if (!in.Bytes(&r.event.bytes, length)) return cut(start);
        break;
      }
      case kDisconnect:
        r.event.kind = NetEvent::Kind::kDisconnect;
        if (!in.U32(&r.event.data)) return cut(start);
        break;
      default:
        return record_error(start, "unknown record kind " + std::to_string(kind));
    }
    demo->records.push_back(std::move(r));
  }
}

bool LoadDemo(const std::string& path, Demo* demo, std::string* error) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    *error = path + ": is a folder, not a demo file";
    return false;
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    *error = path + ": cannot open";
    return false;
  }
  file.seekg(0, std::ios::end);
  const std::streamoff size = file.tellg();
  if (size < 0) {
    *error = path + ": cannot read (a folder?)";
    return false;
  }
  if (static_cast<uint64_t>(size) > kMaxDemoBytes) {
    *error = path + ": larger than " + std::to_string(kMaxDemoBytes >> 20) + " MiB";
    return false;
  }
  file.seekg(0);
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  if (size > 0 && !file.read(reinterpret_cast<char*>(bytes.data()), size)) {
    *error = path + ": cannot read";
    return false;
  }
  std::string why;
  if (!ParseDemo(bytes, demo, &why)) {
    *error = path + ": " + why;
    return false;
  }
  return true;
}

std::string DemoRigName(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path assets = std::filesystem::weakly_canonical(HOWL_ASSET_DIR, ec);
  const std::filesystem::path file = std::filesystem::weakly_canonical(path, ec);
  const std::filesystem::path relative = file.lexically_relative(assets);
  if (!ec && !relative.empty() && *relative.begin() != "..") return relative.generic_string();
  return path;
}

std::vector<uint8_t> SerializeDemo(const Demo& demo) {
  std::vector<uint8_t> bytes;
  AppendHeader(demo.header, &bytes);
  uint32_t count = 0;
  for (const DemoRecord& r : demo.records)
    count += AppendRecord(r.time_us, r.event, &bytes) ? 1 : 0;
  AppendEnd(count, &bytes);
  return bytes;
}

DemoWriter::~DemoWriter() {
  std::string ignored;
  Close(&ignored);
}

bool DemoWriter::Open(const std::string& path, const DemoHeader& header, std::string* error) {
  std::string ignored;
  Close(&ignored);
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    *error = path + ": cannot create: " + std::strerror(errno);
    return false;
  }
  path_ = path;
  last_time_us_ = 0;
  records_ = 0;
  failed_ = false;
  std::vector<uint8_t> bytes;
  AppendHeader(header, &bytes);
  Put(bytes);
  return true;
}

void DemoWriter::Put(std::span<const uint8_t> bytes) {
  if (file_ == nullptr || failed_) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) failed_ = true;
}

void DemoWriter::Write(uint64_t time_us, const NetEvent& event) {
  if (file_ == nullptr) return;
  last_time_us_ = std::max(last_time_us_, time_us);
  std::vector<uint8_t> bytes;
  if (!AppendRecord(last_time_us_, event, &bytes)) return;
  Put(bytes);
  ++records_;
}

void DemoWriter::Flush() {
  if (file_ != nullptr && std::fflush(file_) != 0) failed_ = true;
}

bool DemoWriter::Close(std::string* error) {
  if (file_ == nullptr) return true;
  std::vector<uint8_t> bytes;
  AppendEnd(records_, &bytes);
  Put(bytes);
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed_ || !closed) {
    *error = path_ + ": write failed (disk full?): the demo is incomplete";
    return false;
  }
  return true;
}

}  // namespace howl
