// Timestamped, line-buffered logging. Each line: "<UTC ISO-8601 time> <tag> <text>".
#pragma once

#include <cstdio>
#include <string>

namespace howl {

// Writes one line to `out` (stdout by default) and flushes it, so logs survive a kill.
void LogLine(const char* tag, const std::string& text, FILE* out = stdout);

// "2026-12-12T10:01:02.345Z"
std::string UtcTimestamp();

}  // namespace howl
