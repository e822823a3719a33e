#!/usr/bin/env bash
# The test command: set-up (packages, build), then every test suite with CTest, then the same
# suites under AddressSanitizer + UndefinedBehaviorSanitizer (skip with SLR_SKIP_ASAN=1); in
# between, the install and the Debian package used by an out-of-tree project, the fuzzer's
# mutation smoke and the Slurm campaign scripts on a one-node cluster (root only; skip with
# SLR_SKIP_SLURM=1); last, the neon64 target cross-built for AArch64 and
# tested under QEMU (skip with SLR_SKIP_AARCH64=1).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# Each section's header carries the minutes since the start, so a slow CI run shows where.
start=$SECONDS
section() { echo "== [$(( (SECONDS - start) / 60 )) min] $*"; }
aarch64=$([ "${SLR_SKIP_AARCH64:-0}" != 1 ] && echo 1 || echo 0)
SLR_SETUP_AARCH64=$aarch64 "$root/scripts/setup.sh" -DSLR_WARNINGS_AS_ERRORS=ON
section "the tests"
ctest --test-dir "$root/build" -j"$(nproc)" --output-on-failure
# slr as a kernel author's project uses it: installed (a prefix, then the .deb as root; skip the
# .deb with SLR_SKIP_DEB=1) and found by tests/consumer with find_package(slr).
section "installed: the CMake package and the .deb, used by a kernel author's project"
"$root/scripts/test-install.sh" "$root/build"
# Four planted faults (a tile origin, a closed mesh's volume, the shared camera stage, the shared
# fill rule: the GL leg's) that the fuzzer must find and reduce; the full catalogue:
# scripts/mutation_score.py, outside CI.
section "mutation smoke: the fuzzer must find four planted faults"
python3 "$root/scripts/mutation_score.py" --in-place --build-dir "$root/build" --only smoke --cases 3000 \
  --out "$root/build/mutants"
if [ "${SLR_SKIP_SLURM:-0}" != 1 ]; then
  section "campaigns on a one-node Slurm cluster: sharded, merged, equal to one process"
  if [ "$(id -u)" -ne 0 ]; then
    echo "test: the Slurm test starts munged, slurmctld and slurmd and needs root (SLR_SKIP_SLURM=1 skips it)" >&2
    exit 1
  fi
  "$root/scripts/slurm/test-cluster.sh" "$root/build"
fi
if [ "${SLR_SKIP_ASAN:-0}" != 1 ]; then
  section "the same tests under ASan + UBSan"
  # Without the GL leg: LeakSanitizer would report Mesa's own allocations as slr's leaks. -O1 with
  # line tables only (-g1): the build is a third of CI at -O2 -g, and the reports need only lines.
  cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSLR_SANITIZE=ON \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DSLR_BUILD_BENCHMARKS=OFF -DSLR_WITH_GL=OFF > /dev/null
  cmake --build "$root/build-asan" -j"$(nproc)"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$root/build-asan" -j"$(nproc)" --output-on-failure
fi
if [ "$aarch64" = 1 ]; then
  section "the neon64 target: cross-built for AArch64, its tests under QEMU"
  "$root/scripts/test-aarch64.sh"
fi
section "all passed"
