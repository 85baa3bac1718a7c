// The match log: one JSON line per finished round, written with one write() and fsynced, so a
// crash or kill at any moment leaves every finished round on disk and never half a line.
#pragma once

#include <string>

namespace howl {

class MatchLog {
 public:
  MatchLog() = default;
  ~MatchLog();
  MatchLog(const MatchLog&) = delete;
  MatchLog& operator=(const MatchLog&) = delete;

  // Opens `path` for appending; false with a message naming the file.
  bool Open(const std::string& path, std::string* error);
  bool IsOpen() const { return fd_ >= 0; }
  // Appends `line` plus a newline and fsyncs; false with the system's reason.
  bool Append(const std::string& line, std::string* error);

 private:
  int fd_ = -1;
};

}  // namespace howl
