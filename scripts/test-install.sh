#!/usr/bin/env bash
# slr in someone else's project: `cmake --install` into a fresh prefix, then tests/consumer (a
# kernel author's project, copied out of the tree) configured against that prefix only, built,
# and its CTest tests run: the Highway example kernel's checks pass, its planted-fault copy's
# fails, and the JUnit files say so (tests/consumer/check_junit.py). Then, as root, the same
# with the Debian package: `cpack -G DEB`, `apt-get install ./slr_*.deb`, slr from PATH on the
# suite under /usr/share/slr, the consumer against /usr; the package is removed again after.
# Usage: scripts/test-install.sh [BUILD_DIR]   (default build/; skip the .deb: SLR_SKIP_DEB=1)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
# Outside slr's tree, so that any path into it in the consumer's build is a real reference.
work=$(mktemp -d "${TMPDIR:-/tmp}/slr-install-test.XXXXXX")
echo "test-install: in $work"

consumer() {  # consumer NAME [cmake args...]: configure, build and test a fresh copy of tests/consumer
  local name=$1 dir=$work/$1
  shift
  cp -r "$root/tests/consumer" "$dir-src"
  cmake -S "$dir-src" -B "$dir" -DCONSUMER_CASES=1000 "$@" > "$dir.configure.log"
  cmake --build "$dir" -j"$(nproc)" > "$dir.build.log"
  # Nothing of the consumer's build may come from slr's source or build tree.
  if grep -l -e "$root/" "$dir/compile_commands.json" "$dir/CMakeCache.txt" 2>/dev/null |
     xargs -r grep -h -o -e "$root/[^ \";]*" | head -3 | grep .; then
    echo "test-install: the consumer build ($name) refers to slr's tree (above)" >&2
    exit 1
  fi
  ctest --test-dir "$dir" -E faulty --output-on-failure
  if ctest --test-dir "$dir" -R faulty > "$dir.faulty.log" 2>&1; then
    echo "test-install: the planted-fault kernel's test passed ($name)" >&2
    exit 1
  fi
  echo "ok   the planted-fault kernel's test fails ($name)"
  /usr/bin/python3 "$root/tests/consumer/check_junit.py" "$dir"
}

echo "== the install in a fresh prefix, and a kernel author's project built against it"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
consumer consumer-prefix -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON

if [ "${SLR_SKIP_DEB:-0}" = 1 ]; then rm -rf "$work"; exit 0; fi
if [ "$(id -u)" -ne 0 ]; then
  echo "test-install: installing the .deb needs root (SLR_SKIP_DEB=1 skips it)" >&2
  exit 1
fi
echo "== the Debian package: built, installed with apt-get, used from PATH, removed"
(cd "$build" && rm -f slr_*.deb && cpack -G DEB > "$work/cpack.log")
deb=$(ls "$build"/slr_*.deb)
dpkg-deb -f "$deb" Depends | grep -q povray || { echo "test-install: $deb does not depend on povray" >&2; exit 1; }
dpkg-deb -f "$deb" Depends | grep -q libopenimageio || { echo "test-install: $deb lacks OpenImageIO" >&2; exit 1; }
if dpkg-query -W -f='${Status}' slr 2>/dev/null | grep -q "install ok installed"; then
  echo "test-install: a package slr is installed already; remove it first" >&2
  exit 1
fi
trap 'apt-get remove -y -qq slr > /dev/null 2>&1 || true' EXIT
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$deb" > "$work/apt.log"
hash -r
[ "$(command -v slr)" = /usr/bin/slr ] || { echo "test-install: slr is not /usr/bin/slr on PATH" >&2; exit 1; }
slr --version
man -w slr > /dev/null 2>&1 || [ -f /usr/share/man/man1/slr.1 ] ||
  { echo "test-install: no man page" >&2; exit 1; }
# The bundled suite from /usr/share/slr/scenes, with no scene named and from another folder.
(cd "$work" && slr crosscheck --report "$work/deb-report" --no-povray --fuzz-seconds 0 > "$work/deb-crosscheck.log" 2>&1)
/usr/bin/python3 - "$work/deb-report/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
paths = [a["path"] for a in s["assigned"]]
assert paths and all(p.startswith("/usr/share/slr/scenes/") for p in paths), paths[:3]
assert s["passed"] and s["complete"], "the installed slr's cross-check did not pass"
print(f"ok   the installed slr cross-checks the {len(paths)} scenes of /usr/share/slr/scenes")
PY
consumer consumer-deb -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
rm -rf "$work"
