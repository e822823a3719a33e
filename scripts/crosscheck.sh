#!/usr/bin/env bash
# The main job: set-up (packages, build), then the cross-check of the bundled scenes with its
# report in report/ (open report/index.html). Extra arguments go to `slr crosscheck`.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
cd "$root"
if build/harness/slr crosscheck --help > /dev/null 2>&1; then
  exec build/harness/slr crosscheck --report report "$@"
fi
# Until the cross-check lands: render every bundled scene with the reference renderer.
mkdir -p report
for scene in scenes/*.json; do
  build/harness/slr render "$scene" -o "report/$(basename "$scene" .json).png" --srgb
done
