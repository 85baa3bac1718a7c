#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds howl and runs every test:
#  1. the normal build (build/): unit, integration (real processes over loopback, the client
#     under Xvfb), benchmark smoke run;
#  2. a clang build with AddressSanitizer + UndefinedBehaviorSanitizer and the libFuzzer
#     harnesses (build-asan/): the whole suite again, plus bounded fuzz runs.
# `scripts/test.sh --quick` runs only the first. Exit status is non-zero if any test fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
quick=0
[ "${1:-}" = "--quick" ] && quick=1

"$root/scripts/install-deps.sh"

echo "== normal build"
HOWL_BUILD_DIR="$root/build" "$root/scripts/build.sh"
(cd "$root/build" && ctest --output-on-failure --timeout 600)

if [ "$quick" = 1 ]; then
  exit 0
fi

echo "== sanitized build (ASan + UBSan) with fuzz harnesses"
CC=clang CXX=clang++ HOWL_BUILD_DIR="$root/build-asan" "$root/scripts/build.sh" \
  -DHOWL_SANITIZE=ON -DHOWL_BUILD_FUZZERS=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd "$root/build-asan" && ctest --output-on-failure --timeout 900)
