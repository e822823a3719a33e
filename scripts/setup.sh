#!/usr/bin/env bash
# One-step set-up on a fresh Debian 12 machine: installs the missing Debian packages (as root:
# `apt-get update` once, then `apt-get install -y`), then configures and builds slr in build/.
# Usage: scripts/setup.sh [extra cmake -D options]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

packages=(cmake make g++ pkg-config
  libglm-dev libxsimd-dev libgtest-dev libgmock-dev libbenchmark-dev
  libopenimageio-dev openimageio-tools nlohmann-json3-dev libcli11-dev libtinyobjloader-dev
  libhwy-dev                               # the example kernel library in examples/ (Google Highway)
  povray valgrind python3 clang-format    # clang-format: the sources' format is a test
  slurm-wlm munge                          # the campaign scripts' test starts a one-node Slurm cluster
  chromium chromium-driver python3-selenium  # the report's test in a real browser
  python3-junitparser                      # --junit's files read back by a real JUnit reader
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri  # the GL leg: Mesa's llvmpipe through EGL
  dpkg-dev)                                # cpack -G DEB's dependencies (dpkg-shlibdeps)
# SLR_SETUP_AARCH64=1 (scripts/test.sh): also what scripts/test-aarch64.sh needs, in the same
# single `apt-get update`.
if [ "${SLR_SETUP_AARCH64:-0}" = 1 ]; then
  packages+=(g++-aarch64-linux-gnu qemu-user libgtest-dev:arm64 libgmock-dev:arm64)
fi
. "$root/scripts/lib/install-packages.sh"
install_missing setup "${packages[@]}"

cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" > /dev/null
cmake --build "$root/build" -j"$(nproc)"
