#!/usr/bin/env bash
# Installs the Debian 12 packages howl builds, tests and runs with. Idempotent: only
# packages that are missing are installed. Works as root, uses sudo otherwise.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config clang clang-format libclang-rt-14-dev
  libenet-dev libglm-dev libcereal-dev libtinygltf-dev nlohmann-json3-dev libstb-dev libpng-dev libturbojpeg0-dev
  libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  libglfw3-dev libepoxy-dev libimgui-dev libgl-dev libopenal-dev libopenal1 libopenal-data
  libcpp-httplib-dev qstat
  xvfb xauth xdotool libgl1-mesa-dri mesa-utils python3
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  sudo_cmd=(sudo)
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
