#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""`--junit FILE` of slr fuzz, crosscheck and merge, read back with junitparser (Debian's
python3-junitparser, the reader CI tools' JUnit format is modelled on), never by string
matching: the files must parse, count what they hold, and name the failing case with its repro.

  junit_test.py --slr build/harness/slr --scenes tests/data/report --out build/junit-test
"""
import argparse
import os
import shutil
import subprocess
import sys

from junitparser import Error, Failure, JUnitXml, Skipped

failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)


def run(args, expect):
    r = subprocess.run(args, capture_output=True, text=True)
    check(r.returncode == expect, f"{' '.join(args[1:3])} exits {r.returncode} (expected {expect})")
    if r.returncode not in (0, 1, 2):
        sys.exit(r.stderr)
    return r


def cases_of(path):
    xml = JUnitXml.fromfile(path)
    suites = list(xml) if hasattr(xml, "__iter__") else [xml]
    out = []
    for suite in suites:
        for case in suite:
            out.append((suite, case))
    return xml, out


def outcome(case):
    kinds = [type(r) for r in case.result]
    return "failure" if Failure in kinds else "error" if Error in kinds else "skipped" if Skipped in kinds else "pass"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--slr", required=True)
    ap.add_argument("--scenes", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    shutil.rmtree(a.out, ignore_errors=True)
    os.makedirs(a.out)

    # A fuzz campaign with a planted fault: one testcase for the campaign, one per signature.
    fuzz_out, fuzz_xml = os.path.join(a.out, "fuzz"), os.path.join(a.out, "fuzz.xml")
    run([a.slr, "fuzz", "--seed", "3", "--cases", "300", "--arch", "sse2", "--plant-fault", "tile-span-end",
         "--stop-after", "1", "--out", fuzz_out, "--junit", fuzz_xml], 1)
    _, cases = cases_of(fuzz_xml)
    failing = [c for _, c in cases if outcome(c) == "failure"]
    check(len(failing) == 1, f"fuzz: one failing testcase per failure signature ({len(failing)})")
    if failing:
        f = failing[0]
        message = f.result[0].message
        check(f.name.endswith("/ sse2"), f"fuzz: the testcase is named by its signature: {f.name}")
        check("of seed 3" in message and message.startswith("case "), f"fuzz: the message names the case: {message}")
        check("repro: slr fuzz --replay " in message, "fuzz: the message holds the one-line repro")
        reduced = [line.split(": ", 1)[1].split(" (")[0] for line in f.result[0].text.splitlines()
                   if line.startswith("reduced scene: ")]
        check(len(reduced) == 1 and os.path.isfile(reduced[0]), f"fuzz: the reduced scene's path exists {reduced}")
    campaign = [c for _, c in cases if c.name == "campaign"]
    check(len(campaign) == 1 and outcome(campaign[0]) == "pass" and campaign[0].time > 0,
          "fuzz: the campaign's own testcase ran to its end, with its time")

    # A clean campaign: every testcase passes.
    clean_xml = os.path.join(a.out, "clean.xml")
    run([a.slr, "fuzz", "--seed", "3", "--cases", "50", "--arch", "sse2", "--out", os.path.join(a.out, "clean"),
         "--junit", clean_xml], 0)
    xml, cases = cases_of(clean_xml)
    check(len(cases) == 1 and all(outcome(c) == "pass" for _, c in cases), "fuzz: a clean campaign is one passing test")

    # A cross-check with a planted fault: one testcase per scene x target x comparison.
    report, cross_xml = os.path.join(a.out, "report"), os.path.join(a.out, "crosscheck.xml")
    run([a.slr, "crosscheck", a.scenes, "--report", report, "--fuzz-seconds", "0", "--no-povray",
         "--plant-fault", "tile-span-end", "--junit", cross_xml], 1)
    _, cases = cases_of(cross_xml)
    targets = subprocess.run([a.slr, "archs"], capture_output=True, text=True).stdout.split("\n")[1:]
    runs = [t.split()[0] for t in targets if t.split()[2:3] == ["runs"]]
    names = {(c.classname, c.name) for _, c in cases}
    for scene in ("ambient_quad", "wide_spheres"):
        for t in runs:
            check((f"slr.crosscheck.{scene}", f"simd {t} vs reference") in names,
                  f"crosscheck: a testcase for {scene} x simd {t}")
        check((f"slr.crosscheck.{scene}", "povray vs reference") in names, f"crosscheck: {scene}'s POV-Ray testcase")
    povs = [c for _, c in cases if c.name == "povray vs reference"]
    check(all(outcome(c) == "skipped" for c in povs), "crosscheck: --no-povray's comparisons are skipped")
    failing = [c for _, c in cases if outcome(c) == "failure"]
    check(len(failing) >= 1 and all(c.classname == "slr.crosscheck.wide_spheres" for c in failing),
          f"crosscheck: the planted fault fails the wide scene's targets only ({[c.name for c in failing]})")
    check(all("repro: slr crosscheck " in c.result[0].message and "wide_spheres.json" in c.result[0].message
              for c in failing), "crosscheck: each failure's message holds a repro naming its scene file")

    # Two shards merged, and a merge with a shard missing (an error, not a pass).
    shards = []
    for i in (0, 1):
        d = os.path.join(a.out, f"shard{i}")
        run([a.slr, "fuzz", "--seed", "5", "--cases", "40", "--arch", "sse2", "--shard", f"{i}/2", "--out", d], 0)
        shards.append(d)
    merged_xml = os.path.join(a.out, "merged.xml")
    run([a.slr, "merge", *shards, "-o", os.path.join(a.out, "merged"), "--junit", merged_xml], 0)
    xml, cases = cases_of(merged_xml)
    check(len(cases) == 1 and outcome(cases[0][1]) == "pass", "merge: two clean shards are one passing campaign")
    partial_xml = os.path.join(a.out, "partial.xml")
    run([a.slr, "merge", shards[0], "-o", os.path.join(a.out, "partial"), "--junit", partial_xml], 2)
    _, cases = cases_of(partial_xml)
    check([outcome(c) for _, c in cases] == ["error"] and "missing shards [1]" in cases[0][1].result[0].message,
          "merge: a missing shard is an error naming it")

    if failures:
        print(f"{len(failures)} check(s) failed", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
