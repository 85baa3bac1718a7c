#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds howl and runs every test:
#  1. the normal build (build/): unit, integration (real processes over loopback, the client
#     under Xvfb), benchmark smoke runs;
#  2. a clang build with AddressSanitizer + UndefinedBehaviorSanitizer and the libFuzzer
#     harnesses (build-asan/): the suite again but for the benchmark smoke runs (timing code
#     whose paths the unit tests already run sanitized), plus bounded, deterministic fuzz runs.
# Tests run in parallel, two per core: each binds only ports the OS picks and runs its own X
# server, and figures come from thread CPU time or simulated time, so a busy machine passes.
#   scripts/test.sh          both stages
#   scripts/test.sh --quick  the first stage only
#   scripts/test.sh --soak   the normal build, then the long soaks (CTest label "soak"): 64
#                            players with animating watchers for minutes
#   scripts/test.sh --person the normal build, then the client played as a person with real X
#                            input (CTest label "person"), one part at a time
# Exit status is non-zero if any test fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
mode=all
case "${1:-}" in
  "") ;;
  --quick) mode=quick ;;
  --soak) mode=soak ;;
  --person) mode=person ;;
  *)
    echo "usage: scripts/test.sh [--quick | --soak | --person]" >&2
    exit 2
    ;;
esac
jobs=$(($(nproc) * 2))
stage_start=$SECONDS
stage_done() { echo "== $1: $((SECONDS - stage_start)) s"; stage_start=$SECONDS; }

"$root/scripts/install-deps.sh"
stage_done "dependencies"

echo "== normal build"
HOWL_BUILD_DIR="$root/build" "$root/scripts/build.sh"
stage_done "normal build"

if [ "$mode" = soak ]; then
  (cd "$root/build" && ctest --output-on-failure -L soak --timeout 1800)
  stage_done "soak tests"
  exit 0
fi
if [ "$mode" = person ]; then
  # One at a time: the player's timing follows the client's frame rate.
  (cd "$root/build" && ctest --output-on-failure -L person --timeout 600)
  stage_done "person tests"
  exit 0
fi

(cd "$root/build" && ctest --output-on-failure -j "$jobs" -LE 'soak|person' --timeout 600)
stage_done "normal tests"

if [ "$mode" = quick ]; then
  exit 0
fi

echo "== sanitized build (ASan + UBSan) with fuzz harnesses"
CC=clang CXX=clang++ HOWL_BUILD_DIR="$root/build-asan" "$root/scripts/build.sh" \
  -DHOWL_SANITIZE=ON -DHOWL_BUILD_FUZZERS=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
stage_done "sanitized build"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd "$root/build-asan" && ctest --output-on-failure -j "$jobs" -LE 'soak|bench|person' --timeout 900)
stage_done "sanitized tests"
