#!/usr/bin/env bash
# The long fuzz run, for people (CI runs the short deterministic one, `ctest -L fuzz`): builds
# the libFuzzer harnesses under ASan + UBSan into build-fuzz/ and runs each for SECONDS (default
# 600) with every libFuzzer strategy (compared values included), on a copy of its committed
# corpus. Inputs that crash land in build-fuzz/findings/<harness>/; once fixed, move one into
# tests/fuzz/corpus/<harness>/ so the CI run keeps it covered.
# Usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-600}
case "$seconds" in
  '' | *[!0-9]*)
    echo "usage: scripts/fuzz.sh [SECONDS]" >&2
    exit 2
    ;;
esac
"$root/scripts/install-deps.sh"
build="$root/build-fuzz"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DHOWL_BUILD_FUZZERS=ON \
  -DHOWL_SANITIZE=ON -DHOWL_BUILD_CLIENT=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
harnesses=(fuzz_protocol fuzz_query fuzz_level fuzz_rig_profile fuzz_skinned_model fuzz_demo)
ninja -C "$build" "${harnesses[@]}"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for h in "${harnesses[@]}"; do
  corpus="$build/long-corpus/$h"
  findings="$build/findings/$h"
  mkdir -p "$corpus" "$findings"
  cp -n "$root/tests/fuzz/corpus/$h/"* "$corpus/"
  echo "== $h for $seconds s"
  # Absolute folders: the level and model harnesses work inside a scratch folder of their own.
  if ! "$build/bin/$h" -max_total_time="$seconds" -print_final_stats=1 -max_len=65536 \
    -artifact_prefix="$findings/" "$corpus"; then
    echo "== $h found a crash: $(ls "$findings")"
    status=1
  fi
done
exit $status
