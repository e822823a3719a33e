#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The real-mesh suite (scenes/real_meshes: public meshes, scenes/meshes/PROVENANCE.md) through
`slr crosscheck` as a user runs it, POV-Ray and the GL leg on: every scene passes on every
target, against POV-Ray and in its shadow masks with 0 unexplained samples. Prints the suite's
table (triangles, settings, time, max error/bound, shadow flips, POV-Ray's unmatched edge
pixels) and each scene's largest shadow-flip count, which docs/fuzzing.md gives as the ceiling
an unchanged renderer reaches.

  real_mesh_suite_test.py --slr build/harness/slr --scenes scenes/real_meshes --out DIR
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--slr", required=True)
    ap.add_argument("--scenes", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    shutil.rmtree(a.out, ignore_errors=True)
    run = subprocess.run([a.slr, "crosscheck", a.scenes, "--report", a.out, "--fuzz-seconds", "0"],
                         capture_output=True, text=True)
    summary_path = os.path.join(a.out, "summary.json")
    if not os.path.exists(summary_path):
        sys.exit(f"real_mesh_suite_test: no summary (exit {run.returncode}):\n{run.stderr[-2000:]}")
    summary = json.load(open(summary_path))
    failures = []
    print("| scene | triangles | settings | ms (reference, slowest target) | max error/bound | shadow flips "
          "| POV-Ray unmatched edge px | mask differences explained |")
    print("|---|---|---|---|---|---|---|---|")
    most_flips = 0
    for s in summary["scenes"]:
        if not s["passed"]:
            failures.append(f"{s['name']}: {s.get('error') or 'failed'}")
        ran = [t for t in s["targets"] if not t["status"].startswith("skipped")]
        if not ran:
            failures.append(f"{s['name']}: no target ran")
            continue
        for t in ran:
            if t["status"] != "pass":
                failures.append(f"{s['name']} {t['target']}: {t['summary']}")
        pov, masks = s["povray"], s.get("shadow_masks", {})
        if pov["status"] != "pass":
            failures.append(f"{s['name']}: POV-Ray {pov['status']}: {pov['summary']}")
        unexplained = re.search(r"; (\d+) unexplained", masks.get("summary", ""))
        if masks and masks.get("status") != "pass" or unexplained and int(unexplained.group(1)) > 0:
            failures.append(f"{s['name']}: shadow masks {masks.get('status')}: {masks.get('summary')}")
        flips = max(t.get("shadow_flips", 0) for t in ran)
        most_flips = max(most_flips, flips)
        differ = re.search(r"(\d+) differ", masks.get("summary", ""))
        print(f"| {s['name']} | {s['triangles']} | {s['settings']} | {s['reference_ms']:.0f}, "
              f"{max(t['ms'] for t in ran):.0f} | {max(t['max_error_over_bound'] for t in ran):.3f} | {flips} "
              f"| {pov['edge_unmatched']} | {differ.group(1) + ', all' if differ else '-'} |")
    print(f"{len(summary['scenes'])} scenes; the most shadow flips on one scene and target: {most_flips}")
    if len(summary["scenes"]) < 40:
        failures.append(f"only {len(summary['scenes'])} scenes in {a.scenes}")
    for line in failures:
        print("FAIL " + line)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
