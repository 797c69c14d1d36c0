#!/usr/bin/python3
"""Independent reference for sting's Weibull maximum-likelihood estimates.

Writes tests/reference/weibull_mle.json: seeded two-parameter Weibull
samples and their maximum-likelihood (modulus, characteristic strength)
  - for complete samples by SciPy's weibull_min.fit(x, floc=0), its
    optimiser (fmin, Nelder-Mead) asked for round-off (xtol 1e-14: its
    default stops near 1e-6);
  - for samples with suspended (right-censored) specimens by minimising the
    censored negative log-likelihood
      -ln L = -sum_F [ln m - m ln s + (m - 1) ln x] + sum_all (x / s)^m
    with scipy.optimize.minimize (Nelder-Mead on ln m, ln s, then polished);
and the same for the shipped illustrative strengths
(problems/carbide_flexure_illustrative.csv). None of sting's code is used.
tests/beam/weibull_test.cc and tests/cli/weibull_cli_test.cc read the file.
Needs python3-numpy and python3-scipy (Debian packages). Run from the
repository root:  /usr/bin/python3 tests/reference/weibull_mle.py
"""
import json
import os

import numpy as np
from scipy.optimize import fmin, minimize
from scipy.stats import weibull_min

def tight(func, x0, args=(), disp=0):
    """SciPy's default optimiser of fit (Nelder-Mead, fmin) run to round-off."""
    return fmin(func, x0, args=args, xtol=1e-14, ftol=1e-15, maxiter=100000, maxfun=200000,
                disp=disp)


def fit(x):
    c, loc, scale = weibull_min.fit(x, floc=0, optimizer=tight)
    return float(c), float(scale)


HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def censored_fit(x, suspended):
    x = np.asarray(x, float)
    f = ~np.asarray(suspended, bool)

    def nll(p):
        m, s = np.exp(p)
        z = x / s
        return -(np.sum(np.log(m) - np.log(s) + (m - 1) * np.log(z[f])) - np.sum(z ** m))

    c0, s0 = fit(x[f])
    best = minimize(nll, [np.log(c0), np.log(s0)], method="Nelder-Mead",
                    options=dict(xatol=1e-13, fatol=1e-15, maxiter=20000, maxfev=40000))
    best = minimize(nll, best.x, method="BFGS", options=dict(gtol=1e-12))
    m, s = np.exp(best.x)
    return float(m), float(s)


def main():
    rng = np.random.default_rng(20240611)
    cases = []
    for n, m, s in [(5, 4.0, 100.0), (10, 8.0, 300.0), (15, 12.0, 2.0), (30, 10.0, 290.0),
                    (50, 20.0, 1500.0), (12, 2.0, 50.0)]:
        x = s * rng.weibull(m, n)
        c, scale = fit(x)
        cases.append({"strengths": x.tolist(), "suspended": [False] * n,
                      "modulus": float(c), "characteristic_strength": float(scale),
                      "method": "scipy.stats.weibull_min.fit(floc=0), fmin to round-off"})
    for n, m, s, k in [(20, 9.0, 400.0, 4), (25, 6.0, 80.0, 6)]:
        x = s * rng.weibull(m, n)
        suspended = np.zeros(n, bool)
        suspended[rng.choice(n, k, replace=False)] = True
        mm, ss = censored_fit(x, suspended)
        cases.append({"strengths": x.tolist(), "suspended": suspended.tolist(),
                      "modulus": mm, "characteristic_strength": ss,
                      "method": "censored likelihood, scipy.optimize.minimize"})
    shipped = os.path.join(ROOT, "problems", "carbide_flexure_illustrative.csv")
    x = np.array([float(l) for l in open(shipped) if l.strip() and l[0] not in "#s"])
    c, scale = fit(x)
    out = {"cases": cases,
           "illustrative": {"file": "problems/carbide_flexure_illustrative.csv",
                            "count": int(x.size), "modulus": float(c),
                            "characteristic_strength_ksi": float(scale)}}
    with open(os.path.join(HERE, "weibull_mle.json"), "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")
    for case in cases:
        print(len(case["strengths"]), case["modulus"], case["characteristic_strength"])
    print("illustrative", c, scale)


if __name__ == "__main__":
    main()
