#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The consumer project's JUnit files, read with junitparser: the example kernel's fuzz and
cross-check tests pass; the planted-fault copy's fuzz test fails, and its failure names the
case, a repro that loads the consumer's own library, and a reduced scene that exists.

  check_junit.py CONSUMER_BUILD_DIR
"""
import os
import re
import sys

from junitparser import Error, Failure, JUnitXml

failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)


def testcases(path):
    xml = JUnitXml.fromfile(path)
    return [case for suite in xml for case in suite]


def bad(case):
    return [r for r in case.result if isinstance(r, (Failure, Error))]


build = sys.argv[1]
junit = os.path.join(build, "junit")
for name in ("my_kernel.xml", "my_kernel_crosscheck.xml"):
    cases = testcases(os.path.join(junit, name))
    check(len(cases) >= 1 and not any(bad(c) for c in cases), f"{name}: {len(cases)} testcases, none failing")
cross = testcases(os.path.join(junit, "my_kernel_crosscheck.xml"))
check(any(re.fullmatch(r"simd hwy:\w+ vs reference", c.name) for c in cross),
      "the cross-check has a testcase per target of the consumer's kernel")
faulty = [c for c in testcases(os.path.join(junit, "my_kernel_faulty.xml")) if bad(c)]
check(len(faulty) >= 1, f"my_kernel_faulty.xml: the planted fault is a failing testcase ({len(faulty)})")
for case in faulty:
    message = bad(case)[0].message
    check(re.match(r"case \d+ of seed 1: ", message) is not None, f"the failure names its case: {message[:80]}")
    check(re.search(r"repro: slr fuzz --replay \S+/reduced\.json --arch hwy-faulty:\w+ --kernel \S*libmy_kernel_faulty\.so",
                    message) is not None, "its repro replays the reduced case on the consumer's library")
    reduced = re.search(r"--replay (\S+)", message)
    check(reduced is not None and os.path.isfile(reduced.group(1)), "its reduced scene is on disk")
sys.exit(1 if failures else 0)
