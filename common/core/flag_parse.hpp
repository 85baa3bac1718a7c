// Command-line parsing the same way in every binary: --help (and any other flag CLI11 answers
// with success) prints and exits 0; any other parse error, an unknown flag or a value out of
// range, prints CLI11's message naming the flag and exits kExitBadFlags, the status every howl
// tool gives bad input. Header-only, for the programs that link CLI11.
#pragma once

#include <optional>

#include <CLI/CLI.hpp>

namespace howl {

inline constexpr int kExitBadFlags = 2;

// Parses argv into `app`. Returns the status main() should exit with now, or nothing when the
// flags parsed and the program goes on.
inline std::optional<int> ParseFlags(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadFlags;
  }
  return std::nullopt;
}

}  // namespace howl
