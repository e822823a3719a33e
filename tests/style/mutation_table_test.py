#!/usr/bin/env python3
"""docs/fuzzing.md's mutation table is scripts/mutation_score.py --table's output, verbatim."""
import os
import re
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
table = subprocess.check_output([sys.executable, os.path.join(ROOT, "scripts", "mutation_score.py"), "--table"],
                                text=True).strip()
with open(os.path.join(ROOT, "docs", "fuzzing.md")) as fh:
    doc = fh.read()
m = re.search(r"<!-- mutation-table:begin -->\n(.*?)\n<!-- mutation-table:end -->", doc, re.S)
if not m:
    sys.exit("docs/fuzzing.md: no mutation table between its markers")
if m.group(1).strip() != table:
    sys.exit("docs/fuzzing.md: the mutation table is not the catalogue's; regenerate it with "
             "python3 scripts/mutation_score.py --table")
print(f"mutation table: {table.count(chr(10)) - 1} faults, as the catalogue")
