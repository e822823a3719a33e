#!/usr/bin/env bash
# The test command: set-up (packages, build), then every test suite with CTest, then the same
# suites under AddressSanitizer + UndefinedBehaviorSanitizer (skip with SLR_SKIP_ASAN=1).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh" -DSLR_WARNINGS_AS_ERRORS=ON
ctest --test-dir "$root/build" -j"$(nproc)" --output-on-failure
if [ "${SLR_SKIP_ASAN:-0}" != 1 ]; then
  echo "== the same tests under ASan + UBSan"
  cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSLR_SANITIZE=ON \
    -DSLR_BUILD_BENCHMARKS=OFF > /dev/null
  cmake --build "$root/build-asan" -j"$(nproc)"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$root/build-asan" -j"$(nproc)" --output-on-failure
fi
