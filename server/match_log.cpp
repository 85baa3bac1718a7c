#include "server/match_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace howl {

MatchLog::~MatchLog() {
  if (fd_ >= 0) close(fd_);
}

bool MatchLog::Open(const std::string& path, std::string* error) {
  fd_ = open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    *error = path + ": cannot open match log: " + std::strerror(errno);
    return false;
  }
  return true;
}

bool MatchLog::Append(const std::string& line, std::string* error) {
  const std::string text = line + "\n";
  const ssize_t written = write(fd_, text.data(), text.size());
  if (written != static_cast<ssize_t>(text.size()) || fsync(fd_) != 0) {
    *error = std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace howl
