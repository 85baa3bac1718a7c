#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds howl and starts a match: a local server with three
# bots and the graphical client. Arguments go to howl (see README).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
exec "${HOWL_BUILD_DIR:-$root/build}/bin/howl" "$@"
