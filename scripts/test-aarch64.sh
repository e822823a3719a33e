#!/usr/bin/env bash
# The neon64 target on this x86-64 machine: installs Debian's AArch64 cross compiler, qemu-user
# and the arm64 GoogleTest (as root: `dpkg --add-architecture arm64`, `apt-get update` once,
# `apt-get install -y`), cross-builds slr in build-aarch64/ (cmake/aarch64-linux-gnu.cmake: no
# OpenImageIO, no benchmarks) and runs the tests that check the renderers under qemu-aarch64.
# Usage: scripts/test-aarch64.sh [ctest -R regex]   (default: SLR_AARCH64_TESTS below)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

packages=(g++-aarch64-linux-gnu qemu-user libgtest-dev:arm64 libgmock-dev:arm64)
. "$root/scripts/lib/install-packages.sh"
install_missing test-aarch64 "${packages[@]}"

build="$root/build-aarch64"
cmake -S "$root" -B "$build" -DCMAKE_TOOLCHAIN_FILE="$root/cmake/aarch64-linux-gnu.cmake" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSLR_WARNINGS_AS_ERRORS=ON > /dev/null
# Under QEMU the double-precision reference runs 17-37x slower than natively: the suites that
# check the neon64 target (the scalar build and the harness are checked natively on x86-64).
cmake --build "$build" -j"$(nproc)" --target slr slr_tests_simd slr_tests_crosscheck slr_tests_oracle
tests=${1:-${SLR_AARCH64_TESTS:-'^(Targets/.*/neon64|Scenes/.*_neon64|Dispatch|ArchObjects|Faults/|SpanWalker|ErrorBudget)'}}
ctest --test-dir "$build" -j"$(nproc)" --output-on-failure -R "$tests"
