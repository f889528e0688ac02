#!/usr/bin/env bash
# Installs the Debian 12 packages granval builds against (idempotent; skips apt when all are present).
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config git
          libcli11-dev libtomlplusplus-dev libhdf5-dev libgtest-dev libomp-dev
          libopencv-dev ffmpeg)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
    echo "setup: installing ${missing[*]}" >&2
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    $SUDO apt-get update -q
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
