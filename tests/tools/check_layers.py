#!/usr/bin/env python3
"""Fails on an include that goes up or across the layers of sting.

The layers, lowest first; a file may include headers of its own layer and of
the layers below it, never above:

    core -> model -> beam -> aero -> dynamics -> optimize -> identify
         -> study -> io -> app -> cli -> python

Each layer is a folder: src/sting/<layer>/, cli/ for the command line and
src/python/ for the Python module.
usage: check_layers.py SOURCE_DIR
"""
import os
import re
import sys

LAYERS = ["core", "model", "beam", "aero", "dynamics", "optimize", "identify", "study", "io",
          "app", "cli", "python"]
RANK = {name: i for i, name in enumerate(LAYERS)}
INCLUDE = re.compile(r'^\s*#\s*include\s+"sting/([a-z_]+)/([^"]+)"', re.M)


def layer_of(root, path):
    rel = os.path.relpath(path, root).replace(os.sep, "/")
    if rel.startswith("cli/"):
        return "cli"
    if rel.startswith("src/python/"):
        return "python"
    m = re.match(r"src/sting/([a-z_]+)/", rel)
    return m.group(1) if m else None


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    bad = []
    for top in ("src", "cli"):
        for d, _, files in os.walk(os.path.join(root, top)):
            for f in sorted(files):
                if not f.endswith((".h", ".cc", ".h.in")):
                    continue
                path = os.path.join(d, f)
                own = layer_of(root, path)
                if own not in RANK:
                    bad.append(f"{path}: not in a layer ({', '.join(LAYERS)})")
                    continue
                text = open(path, encoding="utf-8").read()
                for m in INCLUDE.finditer(text):
                    other = m.group(1)
                    line = text.count("\n", 0, m.start()) + 1
                    if other not in RANK:
                        bad.append(f"{path}:{line}: includes sting/{other}/, which is no layer")
                    elif RANK[other] > RANK[own]:
                        bad.append(f"{path}:{line}: the {own} layer includes "
                                   f"sting/{other}/{m.group(2)} from the {other} layer above it")
    for b in bad:
        print(b, file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
