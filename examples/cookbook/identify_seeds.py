#!/usr/bin/env python3
"""Fit one identify problem from several seeds and numbers of starts, and compare.

    python3 examples/cookbook/identify_seeds.py [PROBLEM] [--starts N ...] [--seeds S ...]

Defaults: problems/tunnel_f_identify.json, starts 2 and 8, seeds 1 and 2.
Each fit runs on a copy of the problem in a temporary folder (removed at the
end) with fit.starts and fit.seed set, its file paths made absolute and
compare_laws off (the law comparison does not change the main fit).
"""
import argparse, copy, json, os, subprocess, sys, tempfile

STING = os.environ.get("STING", "build/sting")


def absolute_paths(node, folder):
    """Every "file" or "library" path in the problem, made absolute."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else []
    for key, value in items:
        if key in ("file", "library") and isinstance(value, str):
            node[key] = os.path.join(folder, value)
        else:
            absolute_paths(value, folder)


def fit(problem, starts, seed, work):
    trial = copy.deepcopy(problem)
    trial["identify"].setdefault("fit", {}).update({"starts": starts, "seed": seed})
    path = os.path.join(work, f"s{starts}_seed{seed}.json")
    with open(path, "w", encoding="utf-8") as f:
        json.dump(trial, f)
    out = path.replace(".json", "_fit.json")
    run = subprocess.run([STING, "identify", path, "--json", out], capture_output=True, text=True)
    if not os.path.exists(out):  # bad input (exit 2); exit 1 still writes the results
        sys.exit(run.stderr.strip())
    with open(out, encoding="utf-8") as f:
        return json.load(f)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("problem", nargs="?", default="problems/tunnel_f_identify.json")
    parser.add_argument("--starts", type=int, nargs="+", default=[2, 8])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    args = parser.parse_args()
    with open(args.problem, encoding="utf-8") as f:
        problem = json.load(f)
    absolute_paths(problem, os.path.dirname(os.path.abspath(args.problem)))
    problem["identify"]["compare_laws"] = False
    with tempfile.TemporaryDirectory(prefix="sting_seeds_") as work:
        fits = [(n, s, fit(problem, n, s, work)) for n in args.starts for s in args.seeds]

    best = min(r["residual_rms"] for _, _, r in fits)
    print("starts seed  residual rms  vs best  " + "  ".join(f"{p:>20}" for p in fits[0][2]["parameters"]))
    for n, s, r in fits:
        values = "  ".join(f"{p['value']:9.5f} +- {p['uncertainty']:<7.2g}" for p in r["parameters"].values())
        print(f"{n:6} {s:4} {r['residual_rms']:13.6f} {100 * (r['residual_rms'] / best - 1):+7.2f}%  {values}"
              + ("  (warning)" if r["warnings"] else ""))


if __name__ == "__main__":
    main()
