"""Checks two rules of the house (issue 17): no source file runs past 600 lines, and the
top-level modules of each crate import one another without cycles (`use crate::m`,
doc links and tests left out)."""
import pathlib
import re
import sys

LIMIT = 600
failures = []
for crate in sorted(pathlib.Path("crates").glob("*/src")):
    edges = {}
    for path in sorted(crate.rglob("*.rs")):
        text = path.read_text()
        lines = text.count("\n")
        if lines > LIMIT:
            failures.append(f"{path}: {lines} lines, over {LIMIT}")
        top = path.relative_to(crate).parts[0].removesuffix(".rs")
        if top in ("lib", "main"):
            continue
        code = text.split("#[cfg(test)]")[0]
        for line in code.splitlines():
            line = line.strip()
            if line.startswith("//"):
                continue
            for name in re.findall(r"\bcrate::(\w+)", line):
                if name != top:
                    edges.setdefault(top, set()).add(name)

    def reachable(start):
        seen, stack = set(), [start]
        while stack:
            for nxt in edges.get(stack.pop(), ()):
                if nxt not in seen:
                    seen.add(nxt)
                    stack.append(nxt)
        return seen

    for a in sorted(edges):
        for b in sorted(edges[a]):
            if a in reachable(b):
                failures.append(f"{crate}: import cycle through {a} -> {b}")
for f in failures:
    print(f, file=sys.stderr)
sys.exit(1 if failures else 0)
