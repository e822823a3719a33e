#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""`slr help`, `slr SUBCOMMAND --help`, the man page and README's "The command line" say the same:
every subcommand's options (from its --help) are in README's synopsis of that subcommand and in
the man page's section of it, README names no option the subcommand does not take, and
`slr --version` names the version and the span-kernel ABI's.

  cli_docs_test.py --slr build/harness/slr --readme README.md --man build/slr.1 --version 0.2.0
"""
import argparse
import re
import subprocess
import sys

failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)


def options_of(help_text):
    """The options listed under "Options:" of a CLI11 help text (not --help itself): long name ->
    its short name or None."""
    out, section = {}, None
    for line in help_text.splitlines():
        if re.match(r"^\S.*:$", line):
            section = line
            continue
        m = re.match(r"^\s+(?:(-\w),)?(--[a-z0-9][a-z0-9-]*)", line)
        if m and section == "Options:" and m.group(2) != "--help":
            out[m.group(2)] = m.group(1)
    return out


def readme_synopsis(readme):
    """README's command-line block: subcommand -> the long options its lines name."""
    text = open(readme).read()
    block = re.search(r"## The command line\n+```\n(.*?)```", text, re.S)
    if not block:
        sys.exit("cli_docs_test: README.md has no code block under '## The command line'")
    option = r"(?<![\w-])(--[a-z0-9][a-z0-9-]*|-[a-zA-Z])\b"
    out, current, shared, overrides = {}, None, set(), set()
    for line in block.group(1).splitlines():
        m = re.match(r"^slr (\w+)", line)
        if m:
            current = m.group(1)
        elif not line.startswith(" "):
            current = None
        in_overrides = line.startswith("scene overrides") or (line.startswith(" ") and current is None)
        synopsis = line.split("#")[0]  # a trailing comment is prose, not options
        if in_overrides:
            shared.update(re.findall(option, synopsis.split(":", 1)[-1]))
        elif current:
            out.setdefault(current, set()).update(re.findall(option, synopsis))
            if "[scene overrides]" in synopsis:
                overrides.add(current)
    for cmd in overrides:  # "[scene overrides]": the paragraph of that name, shared by those commands
        out[cmd] |= shared
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--slr", required=True)
    ap.add_argument("--readme", required=True)
    ap.add_argument("--man", required=True)
    ap.add_argument("--version", required=True)
    a = ap.parse_args()

    version = subprocess.run([a.slr, "--version"], capture_output=True, text=True)
    check(version.returncode == 0 and re.fullmatch(rf"slr {re.escape(a.version)} \(span-kernel ABI \d+\)\n",
                                                  version.stdout) is not None,
          f"slr --version: {version.stdout.strip()!r}")
    top = subprocess.run([a.slr, "--help"], capture_output=True, text=True).stdout
    commands = re.findall(r"^\s+(\w+)\s+\S", top.split("Subcommands:")[1], re.M) if "Subcommands:" in top else []
    check(len(commands) >= 8, f"slr --help lists the subcommands: {commands}")
    everything = subprocess.run([a.slr, "help"], capture_output=True, text=True)
    check(everything.returncode == 0, "slr help exits 0")
    man = open(a.man).read().replace("\\-", "-")
    synopsis = readme_synopsis(a.readme)
    for cmd in commands:
        h = subprocess.run([a.slr, cmd, "--help"], capture_output=True, text=True)
        check(h.returncode == 0, f"slr {cmd} --help exits 0")
        check(h.stdout in everything.stdout, f"slr help holds slr {cmd} --help")
        opts = options_of(h.stdout)
        one = subprocess.run([a.slr, "help", cmd], capture_output=True, text=True).stdout
        check(one == h.stdout, f"slr help {cmd} is slr {cmd} --help")
        section = man.split(f'.SS "slr {cmd}"')
        check(len(section) == 2, f"the man page has a section for slr {cmd}")
        if len(section) == 2:
            body = section[1].split(".SS ")[0].split(".SH ")[0]
            missing = sorted(o for o in opts if re.search(re.escape(o) + r"(?![a-z0-9-])", body) is None)
            check(not missing, f"the man page's slr {cmd} names every option {missing}")
        if cmd == "help":
            continue
        readme = synopsis.get(cmd)
        check(readme is not None, f"README's command line shows slr {cmd}")
        if readme is not None:
            named = set(opts) | {short for short in opts.values() if short}
            missing = sorted(o for o, short in opts.items() if o not in readme and short not in readme)
            check(not missing, f"README's slr {cmd} names every option (missing: {missing})")
            check(readme <= named, f"README's slr {cmd} names no option it does not take ({sorted(readme - named)})")
    bad = subprocess.run([a.slr, "help", "no-such-command"], capture_output=True, text=True)
    check(bad.returncode == 2 and bad.stderr.count("\n") == 1 and "no-such-command" in bad.stderr,
          f"slr help of an unknown subcommand: one line, exit 2 ({bad.stderr.strip()!r})")
    if failures:
        print(f"{len(failures)} check(s) failed", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
