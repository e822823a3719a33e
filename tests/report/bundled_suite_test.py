#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The main job on the bundled suite, as `slr crosscheck` runs it (POV-Ray and the GL leg on):
every scene passes; every scene's coverage is identical to llvmpipe's, the GL leg run, not
skipped (the test command installs Mesa's EGL); the report is small enough to keep: at most
15 MB, no pixel script over 0.5 MB per 320x240 pixels (docs/report.md, "What the report keeps").

  bundled_suite_test.py --slr build/harness/slr --scenes scenes --out build/bundled-suite-test
"""
import json
import argparse
import os
import re
import shutil
import subprocess
import sys

LIMIT_TOTAL = 15_000_000
LIMIT_SCRIPT_320X240 = 500_000


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--slr", required=True)
    ap.add_argument("--scenes", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    shutil.rmtree(a.out, ignore_errors=True)
    run = subprocess.run([a.slr, "crosscheck", a.scenes, "--report", a.out, "--fuzz-seconds", "0"],
                         capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"report_size_test: slr crosscheck exited {run.returncode}:\n{run.stderr[-2000:]}")
    failures = []
    summary = json.load(open(os.path.join(a.out, "summary.json")))
    compared = ties = 0
    for scene in summary["scenes"]:
        gl = scene.get("gl", {})
        if gl.get("status") != "pass":
            failures.append(f"{scene['name']}: GL leg {gl.get('status')!r}: {gl.get('summary', '')}")
        compared += gl.get("samples_compared", 0)
        ties += gl.get("ties", 0)
    print(f"GL leg: {len(summary['scenes'])} scenes, {compared} samples compared, identical but {ties} depth ties")
    total = sum(os.path.getsize(os.path.join(d, f)) for d, _, files in os.walk(a.out) for f in files)
    print(f"report: {total / 1e6:.2f} MB in {a.out} (limit {LIMIT_TOTAL / 1e6:.0f} MB)")
    if total > LIMIT_TOTAL:
        failures.append(f"the report is {total} bytes, over {LIMIT_TOTAL}")
    for f in sorted(os.listdir(a.out)):
        if not f.endswith("_pixels.js"):
            continue
        text = open(os.path.join(a.out, f)).read(400)
        w = int(re.search(r"width: (\d+)", text).group(1))
        h = int(re.search(r"height: (\d+)", text).group(1))
        size, limit = os.path.getsize(os.path.join(a.out, f)), LIMIT_SCRIPT_320X240 * w * h / (320 * 240)
        print(f"  {f}: {size / 1e3:.0f} kB for {w}x{h} (limit {limit / 1e3:.0f} kB)")
        if size > limit:
            failures.append(f"{f}: {size} bytes for {w}x{h}, over {limit:.0f}")
    for line in failures:
        print("FAIL " + line)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
