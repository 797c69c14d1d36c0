#!/usr/bin/env python3
"""sting's results in pandas: a command's --json and --csv, and a study's results.csv.

Run from the repository root: python3 examples/cookbook/results_to_pandas.py
(build/sting, or $STING, runs into a temporary folder removed at the end).
"""
import json, os, subprocess, sys, tempfile

try:
    import pandas as pd
except ImportError:
    print("this recipe needs pandas (pip install pandas, or apt-get install python3-pandas)", file=sys.stderr)
    sys.exit(77)

STING = os.environ.get("STING", "build/sting")


def sting(*args):
    subprocess.run([STING, *args], check=True, stdout=subprocess.DEVNULL)


with tempfile.TemporaryDirectory() as work:
    # One command: --json holds everything, --csv the station table.
    js, csv = os.path.join(work, "static.json"), os.path.join(work, "static.csv")
    sting("static", "problems/hirt_steel.json", "--json", js, "--csv", csv)
    with open(js) as f:
        result = json.load(f)
    stations = pd.json_normalize(result["load_cases"], record_path="stations", meta="name")
    print(f"stations from --json (stress in {result['units']['stress']}):")
    print(stations[["name", "x", "moment", "stress", "margin"]].to_string(index=False))
    table = pd.read_csv(csv)  # the header carries the units: x_in, stress_psi, ...
    print("\ncolumns of --csv:", ", ".join(table.columns))

    # A study: a row per case, factors headed by pointer, responses by name.
    sting("study", "examples/fig4_materials.study.json", "--out", os.path.join(work, "fig4"), "--quiet")
    cases = pd.read_csv(os.path.join(work, "fig4", "results.csv"))
    cases = cases[cases["status"] == "ok"]  # a failed case has empty cells (NaN)
    # A factor with a unit is a number in that unit, the unit in its header.
    cases = cases.rename(columns={"/masses/0/weight_lbf": "weight_lbf"})
    cases["materials"] = cases["/sting/sections/0/material"] + "/" + cases["/sting/sections/1/material"]
    fig4 = cases.pivot(index="weight_lbf", columns="materials", values="modes.reference.frequencies_hz[0]")
    print("\nlowest frequency, Hz (forward frustum/flare and root):")
    print(fig4.round(2).to_string())
    print("\nfeasible cases:", cases["feasible"].sum(), "of", len(cases))
