#!/usr/bin/env python3
"""Reads every CSV the program writes with Python's csv module and checks the
conventions of docs/commands.md: one header row of unique names in one style
(`name_unit`: letters, digits and underscores; a study's columns are its
factors' JSON pointers and its responses' paths, with "/", ".", "[" and "]"
besides), and cells that are numbers (or empty, for a value that does not
exist) in every column but the few that hold names.

usage: check_csv.py ROOT STING   (ROOT: the repository; STING: the program)
"""
import csv
import os
import re
import subprocess
import sys
import tempfile

IDENTIFIER = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
STUDY_NAME = re.compile(r"^[A-Za-z/][A-Za-z0-9_/.\[\]]*$")
# The columns that hold names, not numbers.
TEXT = {"case", "material", "label", "state", "series", "status", "feasible"}
QUANTITY = re.compile(r"^[-+]?[0-9.]+([eE][-+]?[0-9]+)?\s*[A-Za-z^*/]+")


def is_number(cell):
    try:
        float(cell)
        return True
    except ValueError:
        return False


def runs(root, out):
    p = os.path.join(root, "problems")
    composite = os.path.join(p, "hirt_composite.json")
    return [
        ["static", composite, "--csv", f"{out}/static.csv", "--plot", f"{out}/static_plots"],
        ["influence", composite, "--csv", f"{out}/influence.csv"],
        ["modes", composite, "--csv", f"{out}/modes.csv", "--plot", f"{out}/modes_plots"],
        ["trim", composite, "--csv", f"{out}/trim.csv"],
        ["divergence", composite, "--csv", f"{out}/divergence.csv", "--plot", f"{out}/divergence_plots"],
        ["aeroelastic", composite, "--q-points", "5", "--csv", f"{out}/aeroelastic.csv",
         "--plot", f"{out}/aeroelastic_plots"],
        ["simulate", composite, "--t-end", "0.2", "--csv", f"{out}/simulate.csv",
         "--plot", f"{out}/simulate_plots"],
        ["optimize", os.path.join(p, "hirt_sizing.json"), "--plot", f"{out}/optimize_plots"],
        ["identify", os.path.join(p, "tunnel_f_identify.json"), "--starts", "1",
         "--plot", f"{out}/identify_plots"],
        ["weibull", os.path.join(p, "carbide_flexure_illustrative.csv"), "--plot", f"{out}/weibull_plots"],
        ["study", os.path.join(root, "examples", "fig4_materials.study.json"), "--out", f"{out}/study",
         "--plot", f"{out}/study/plots", "--quiet"],
    ]


def check(path, study):
    bad = []
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        return [f"{path}: no data rows"]
    header = rows[0]
    if len(set(header)) != len(header):
        seen = set()
        bad.append(f"{path}: repeated columns {sorted({h for h in header if h in seen or seen.add(h)})}")
    pattern = STUDY_NAME if study else IDENTIFIER
    for name in header:
        if not pattern.match(name):
            bad.append(f"{path}: column '{name}' is not in the header style")
    for i, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            bad.append(f"{path}:{i}: {len(row)} cells under {len(header)} columns")
    body = [r for r in rows[1:] if len(r) == len(header)]
    for j, name in enumerate(header):
        if name in TEXT:
            continue
        cells = [r[j] for r in body if r[j] != ""]
        numbers = [c for c in cells if is_number(c)]
        if len(numbers) == len(cells):
            continue
        quantity = next((c for c in cells if QUANTITY.match(c)), None)
        if quantity is not None:
            bad.append(f"{path}: column '{name}' holds '{quantity}': the unit belongs in the header")
        elif numbers:
            bad.append(f"{path}: column '{name}' mixes numbers and text")
        elif not study:
            bad.append(f"{path}: column '{name}' holds text ('{cells[0]}')")
        # A study's factor of names (a material, a file) is a text column.
    return bad


def main():
    root, sting = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory(prefix="sting-csv-") as out:
        for args in runs(root, out):
            r = subprocess.run([sting] + args, capture_output=True, text=True)
            if r.returncode not in (0, 1):  # 1: a check failed, the files are written
                print(f"sting {' '.join(args)}: exit {r.returncode}\n{r.stderr}")
                return 1
        files = []
        for d, _, names in os.walk(out):
            files += [os.path.join(d, n) for n in names if n.endswith(".csv")]
        bad = []
        for path in sorted(files):
            bad += check(path, os.path.basename(path) == "results.csv")
        for b in bad:
            print(b)
        print(f"{len(files)} CSV files, {len(bad)} problems")
        # Every command that writes a CSV wrote one: 6 tables, the study's
        # and the plots' data.
        if len(files) < 20:
            print("fewer CSV files than the commands write")
            return 1
        return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
