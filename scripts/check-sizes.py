#!/usr/bin/env python3
"""No product source over 500 lines, no function over 120: the limits that keep each file one
concept and each function one step (docs/design.md). Functions are found as clang-format lays
them out: a definition's body opens at the end of a line and closes with a '}' at the column its
first line starts in; namespaces are not indented, so every free function and out-of-line member
starts at column 0, and a class's inline members at its indentation."""
import argparse
import re
import subprocess
import sys

MAX_FILE_LINES = 500
MAX_FUNCTION_LINES = 120
PRODUCT_DIRS = ("core", "reference", "simd", "oracle", "harness", "include")
# The last line of a function's signature: a parameter list's close, qualifiers, then '{'.
ENDS_SIGNATURE = re.compile(r"\)\s*(?:const\s*)?(?:noexcept\s*)?(?:override\s*)?(?:->\s*[^{]+)?\{\s*$")
NOT_A_FUNCTION = re.compile(r"^\s*(?:namespace|struct|class|union|enum|extern|if|for|while|switch|do|else|return|case)\b"
                            r"|^\s*[}\[]|=|^\s*(?://|#)")


def long_functions(lines):
    """(first line number, length, signature) of every function longer than the limit."""
    found = []
    for start, line in enumerate(lines):
        if not ENDS_SIGNATURE.search(line):
            continue
        # The signature's first line: back up over its wrapped parameters (lines that do not end
        # a statement, a block or a comment).
        first = start
        while first > 0:
            prev = lines[first - 1].rstrip()
            if not prev or prev.endswith((";", "{", "}", ":")) or prev.lstrip().startswith(("//", "#", "template")):
                break
            first -= 1
        head = lines[first]
        if NOT_A_FUNCTION.search(head.split("(")[0]) or "(" not in "".join(lines[first:start + 1]):
            continue
        indent = head[: len(head) - len(head.lstrip())]
        for end in range(start + 1, len(lines)):
            if lines[end].startswith(indent + "}") and not lines[end].startswith(indent + "} "):
                length = end - first + 1
                if length > MAX_FUNCTION_LINES:
                    found.append((first + 1, length, head.strip()))
                break
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--root", default=".")
    parser.add_argument("files", nargs="*", help="these files (under --root) instead of the product's sources")
    args = parser.parse_args()
    files = args.files or subprocess.check_output(["git", "-C", args.root, "ls-files", *PRODUCT_DIRS],
                                                  text=True).split()
    problems = []
    for path in files:
        if not path.endswith((".h", ".cpp", ".c")):
            continue
        with open(f"{args.root}/{path}") as f:
            lines = f.read().split("\n")
        if len(lines) - 1 > MAX_FILE_LINES:
            problems.append(f"{path}: {len(lines) - 1} lines (at most {MAX_FILE_LINES})")
        for first, length, signature in long_functions(lines):
            problems.append(f"{path}:{first}: a function of {length} lines (at most {MAX_FUNCTION_LINES}): {signature}")
    for p in problems:
        print(p)
    if problems:
        print(f"check-sizes: {len(problems)} over the limits", file=sys.stderr)
        return 1
    print(f"check-sizes: {len(files)} files within {MAX_FILE_LINES} lines, functions within {MAX_FUNCTION_LINES}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
