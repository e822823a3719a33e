#!/usr/bin/env python3
"""scripts/check-sizes.py finds what it must: a function one line over its limit (with a wrapped
signature, as a member, as a free function), a file one line over; and passes what is within."""
import os
import subprocess
import sys
import tempfile

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "check-sizes.py")


def run(files):
    with tempfile.TemporaryDirectory() as root:
        for name, text in files.items():
            with open(os.path.join(root, name), "w") as f:
                f.write(text)
        r = subprocess.run([sys.executable, SCRIPT, "--root", root, *files], capture_output=True, text=True)
        return r.returncode, r.stdout


def function(lines, signature="void F(int a) {", indent=""):
    """A function of `lines` lines in all, signature and closing brace included."""
    body = [f"{indent}    x += {k};" for k in range(lines - 2 - signature.count("\n"))]
    return "\n".join([indent + signature.replace("\n", "\n" + indent), *body, indent + "}"]) + "\n"


def main():
    failures = []

    def expect(name, files, code, needle=""):
        got, out = run(files)
        if got != code or needle not in out:
            failures.append(f"{name}: exit {got} (expected {code}), output {out!r}")

    expect("120 lines pass", {"a.cpp": function(120)}, 0)
    expect("121 lines fail", {"a.cpp": function(121)}, 1, "a function of 121 lines")
    wrapped = "SharedStageResult Check(const Scene& scene,\n                         int counts) {"
    expect("a wrapped signature", {"b.cpp": function(121, wrapped)}, 1, "a function of 121 lines")
    expect("an out-of-line member", {"c.cpp": function(121, "int Renderer::Frame() const {")}, 1, "121 lines")
    expect("a class's inline member", {"d.h": "struct S {\n" + function(121, "int F() {", "    ") + "};\n"}, 1,
           "121 lines")
    expect("a namespace is not a function", {"e.cpp": "namespace a {\n" + "int x;\n" * 130 + "}  // namespace a\n"}, 0)
    expect("500 lines pass", {"f.cpp": "int x;\n" * 500}, 0)
    expect("501 lines fail", {"g.cpp": "int x;\n" * 501}, 1, "501 lines")
    for f in failures:
        print(f)
    print(f"check_sizes_test: {8 - len(failures)} of 8 passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
