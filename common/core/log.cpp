#include "common/core/log.hpp"

#include <chrono>
#include <ctime>
#include <mutex>

namespace howl {

std::string UtcTimestamp() {
  const auto now = std::chrono::system_clock::now();
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  const std::time_t secs = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf;
}

void LogLine(const char* tag, const std::string& text, FILE* out) {
  static std::mutex mutex;
  const std::string stamp = UtcTimestamp();
  std::lock_guard<std::mutex> lock(mutex);
  std::fprintf(out, "%s %s %s\n", stamp.c_str(), tag, text.c_str());
  std::fflush(out);
}

}  // namespace howl
