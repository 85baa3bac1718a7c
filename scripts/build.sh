#!/usr/bin/env bash
# Configures and builds howl into build/ (or $HOWL_BUILD_DIR) with Ninja. Extra arguments go to
# CMake, e.g. -DHOWL_SANITIZE=ON.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${HOWL_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -G Ninja "$@" >/dev/null
ninja -C "$build"
