#!/usr/bin/env bash
# One-step set-up on a fresh Debian 12 machine: installs the missing Debian packages (as root:
# `apt-get update` once, then `apt-get install -y`), then configures and builds slr in build/.
# Usage: scripts/setup.sh [extra cmake -D options]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

packages=(cmake make g++ pkg-config
  libglm-dev libxsimd-dev libgtest-dev libgmock-dev libbenchmark-dev
  libopenimageio-dev openimageio-tools nlohmann-json3-dev libcli11-dev libtinyobjloader-dev
  povray valgrind python3 clang-format    # clang-format: the sources' format is a test
  slurm-wlm munge                          # the campaign scripts' test starts a one-node Slurm cluster
  chromium chromium-driver python3-selenium)  # the report's test in a real browser
# SLR_SETUP_AARCH64=1 (scripts/test.sh): also what scripts/test-aarch64.sh needs, in the same
# single `apt-get update`.
if [ "${SLR_SETUP_AARCH64:-0}" = 1 ]; then
  packages+=(g++-aarch64-linux-gnu qemu-user libgtest-dev:arm64 libgmock-dev:arm64)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: these Debian packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 2
  fi
  export DEBIAN_FRONTEND=noninteractive
  for p in "${missing[@]}"; do  # arm64 packages (SLR_SETUP_AARCH64) need the architecture first
    if [[ $p == *:arm64 ]] && ! dpkg --print-foreign-architectures | grep -qx arm64; then
      dpkg --add-architecture arm64
    fi
  done
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" > /dev/null
fi

cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" > /dev/null
cmake --build "$root/build" -j"$(nproc)"
