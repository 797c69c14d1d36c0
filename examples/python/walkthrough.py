#!/usr/bin/env python3
"""A walk through the sting module on the HIRT-like sting of the report.

    PYTHONPATH=build/python python3 examples/python/walkthrough.py [OUT_DIR]

1. the statics of the steel sting under condition 7;
2. the trim of the carbide-steel sting at a model angle of 8 deg;
3. its tunnel-start transient, theta_1 against time, plotted (OUT_DIR/theta_1.png);
4. a steel-against-carbide sweep of the forward frustum, into a DataFrame.

Needs pandas and matplotlib (exit status 77 without them); draws without a
display. OUT_DIR defaults to a temporary folder, removed at the end.
"""
import copy
import json
import os
import sys
import tempfile

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd
except ImportError as e:
    print(f"this walkthrough needs pandas and matplotlib ({e})", file=sys.stderr)
    sys.exit(77)

import sting

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STEEL = os.path.join(ROOT, "problems", "hirt_steel.json")
COMPOSITE = os.path.join(ROOT, "problems", "hirt_composite.json")


def main(out):
    # 1. Statics: the tip and the worst stress under the 24,000 lbf normal force.
    r = sting.static(STEEL, cases=["condition 7"])
    case = r["load_cases"][0]
    print(f"steel, {case['name']}: tip deflection {case['tip']['deflection']:.4f} {r['units']['deflection']}, "
          f"rotation {case['tip']['rotation_deg']:.4f} deg; max stress {case['max_stress']['value']:.0f} "
          f"{r['units']['stress']} at x = {case['max_stress']['x']:.1f} {r['units']['length']} "
          f"(margin {case['max_stress']['margin']:+.3f})")
    stations = sting.frame(r, "load_cases/0/stations")
    print(stations[["x", "deflection", "moment", "stress"]].head(4).to_string(index=False))

    # 2. Trim: the sting pitch that gives the model alpha_T = 8 deg at q_max.
    t = sting.trim(COMPOSITE, target_alpha=8)["trim"]
    print(f"\ncarbide-steel trim: alpha_p {t['alpha_p_deg']:.3f} deg for alpha_T {t['alpha_T_deg']:.1f} deg")

    # 3. The transient as the tunnel starts, with its time history.
    s = sting.simulate(COMPOSITE, history=True)
    h = s["history"]
    theta = s["summary"]["theta_1"]
    print(f"transient: theta_1 peaks at {theta['peak']:.3f} deg at {theta['time_of_peak']:.3f} s, "
          f"mean {theta['mean']:.3f} deg in the data window")
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(h["t_s"], h["theta_1_deg"], label="theta_1 (model rotation)")
    ax.axhline(theta["mean"], color="grey", linestyle="--", label="mean in the data window")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("theta_1 [deg]")
    ax.set_title("Carbide-steel HIRT sting: tunnel start, q rising to 20 psi")
    ax.legend()
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    png = os.path.join(out, "theta_1.png")
    fig.savefig(png, dpi=100)
    print(f"plot: {png}")

    # 4. A sweep held in memory: the forward frustum in steel, then carbide.
    with open(STEEL, encoding="utf-8") as f:
        base = json.load(f)
    rows = []
    for material in ("steel", "carbide"):
        p = copy.deepcopy(base)
        p["sting"]["sections"][0]["material"] = material
        st = sting.static(p, base_dir=os.path.dirname(STEEL), cases=["condition 7"])
        modes = sting.modes(p, base_dir=os.path.dirname(STEEL), count=2)
        rows.append({"forward frustum": material,
                     "weight [lbf]": st["sting"]["weight"],
                     "tip rotation [deg]": st["load_cases"][0]["tip"]["rotation_deg"],
                     "margin": st["load_cases"][0]["min_margin"]["value"],
                     "f1 [Hz]": modes["reference"]["frequencies_hz"][0]})
    print("\n" + pd.DataFrame(rows).to_string(index=False))


if __name__ == "__main__":
    if len(sys.argv) > 1:
        os.makedirs(sys.argv[1], exist_ok=True)
        main(sys.argv[1])
    else:
        with tempfile.TemporaryDirectory(prefix="sting-walkthrough-") as work:
            main(work)
