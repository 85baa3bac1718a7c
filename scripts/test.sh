#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds howl and runs every test (unit, integration, client
# screenshot under Xvfb, benchmark smoke run). Exit status is CTest's.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
cd "${HOWL_BUILD_DIR:-$root/build}"
ctest --output-on-failure --timeout 600 "$@"
