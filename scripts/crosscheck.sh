#!/usr/bin/env bash
# The main job: set-up (packages, build), then `slr crosscheck` on the bundled scenes: the
# reference, every SIMD target this CPU runs and POV-Ray, compared, plus a short fuzz campaign;
# report in report/index.html. Extra arguments go to `slr crosscheck` (see --help).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
cd "$root"
exec build/harness/slr crosscheck --report report "$@"
