#!/usr/bin/env python3
"""The cost of a call: sting.static on the HIRT sting in a loop, against the
same command run as a process (subprocess, --json -, the output parsed).

    PYTHONPATH=build/python python3 examples/python/bench_calls.py [CALLS]

Prints the median over 7 repeats of the time per call (wall and CPU of this
process; a subprocess's CPU is its child's), and the ratio.
"""
import json
import os
import statistics
import subprocess
import sys
import time

import sting

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PROBLEM = os.path.join(ROOT, "problems", "hirt_steel.json")
STING = os.environ.get("STING", os.path.join(ROOT, "build", "sting"))


def per_call(fn, calls):
    """Median seconds per call (wall, CPU incl. children) over 7 repeats."""
    walls, cpus = [], []
    for _ in range(7):
        t0, c0 = time.perf_counter(), os.times()
        for _ in range(calls):
            fn()
        c1 = os.times()
        walls.append((time.perf_counter() - t0) / calls)
        cpus.append((c1.user + c1.system + c1.children_user + c1.children_system
                     - c0.user - c0.system - c0.children_user - c0.children_system) / calls)
    return statistics.median(walls), statistics.median(cpus)


def main():
    calls = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    sting.static(PROBLEM)  # the first call loads nothing more, but warms the caches
    module = per_call(lambda: sting.static(PROBLEM), calls)
    process = per_call(lambda: json.loads(subprocess.run([STING, "static", PROBLEM, "--json", "-"],
                                                         capture_output=True, check=True).stdout),
                       max(calls // 10, 5))
    print(f"sting.static (in process): {module[0] * 1e3:.3f} ms wall, {module[1] * 1e3:.3f} ms CPU per call")
    print(f"subprocess + json.loads  : {process[0] * 1e3:.3f} ms wall, {process[1] * 1e3:.3f} ms CPU per call")
    print(f"ratio (wall): {process[0] / module[0]:.1f}")
    print(f"load average: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
