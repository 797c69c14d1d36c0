#!/usr/bin/python3
"""Writes problems/tunnel_f_run.csv, the synthetic measured run of the
identification example (problems/tunnel_f_identify.json).

The transient of problems/tunnel_f.json with FCOF = 0.03 and FCOM = 0.05,
sampled at 5 kHz over 0.2 s by `sting simulate`, plus Gaussian noise of 2 %
of each signal's oscillation amplitude (the amplitude `sting simulate`
reports over the problem's data window), from Python's random module seeded
with 1976 (or the seed given). Standard library only.

    python3 tests/reference/tunnel_f_run.py build/sting [SEED] > problems/tunnel_f_run.csv
"""
import csv
import io
import json
import os
import random
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
PROBLEM = os.path.join(HERE, "..", "..", "problems", "tunnel_f.json")


def main(sting, seed):
    with open(PROBLEM) as f:
        problem = json.load(f)
    problem["simulation"]["damping"] = {"fcof": 0.03, "fcom": 0.05}
    problem["simulation"]["output_rate"] = "5000 Hz"
    with tempfile.TemporaryDirectory() as tmp:
        # The problem's CSV paths are relative to its own folder.
        os.symlink(os.path.join(os.path.dirname(PROBLEM), "tunnel_f_loads.csv"),
                   os.path.join(tmp, "tunnel_f_loads.csv"))
        path = os.path.join(tmp, "run.json")
        with open(path, "w") as f:
            json.dump(problem, f)
        subprocess.run([os.path.abspath(sting), "simulate", path, "--json", "summary.json",
                        "--csv", "run.csv"], cwd=tmp, check=True, capture_output=True)
        with open(os.path.join(tmp, "summary.json")) as f:
            summary = json.load(f)["summary"]
        with open(os.path.join(tmp, "run.csv")) as f:
            rows = list(csv.reader(f))
    header = rows[0]
    t_col, th_col, z_col = 0, header.index("theta_1_deg"), header.index("z_1_in")
    sigma_theta = 0.02 * summary["theta_1"]["oscillation_amplitude"]
    sigma_z = 0.02 * summary["z_1"]["oscillation_amplitude"]
    rng = random.Random(seed)
    text = io.StringIO()
    text.write("# Tunnel-F-like sting, a synthetic measured run: the transient of tunnel_f.json "
               "with FCOF = 0.03 and\n# FCOM = 0.05, sampled at 5 kHz, plus Gaussian noise of 2 % "
               f"of each signal's oscillation amplitude\n# (seed {seed}; written by "
               "tests/reference/tunnel_f_run.py). Columns: t [s], theta_1 [deg], z_1 [in].\n")
    text.write("t,theta_1,z_1\n")
    for r in rows[1:]:
        t = float(r[t_col])
        theta = float(r[th_col]) + rng.gauss(0.0, sigma_theta)
        z = float(r[z_col]) + rng.gauss(0.0, sigma_z)
        text.write(f"{t:.4f},{theta:.6f},{z:.6f}\n")
    sys.stdout.write(text.getvalue())


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) == 3 else 1976)
