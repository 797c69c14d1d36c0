#!/usr/bin/python3
"""Independent reference values for the shipped HIRT-like problems.

Computes, with SciPy's adaptive quadrature (QUADPACK) and none of sting's
code, the tip rotation and deflection under the 24,000 lbf tip force and the
bare sting's Rayleigh frequency from its self-weight curve (AEDC-TR-76-41
Eq. 4). tests/cli/problems_test.cc asserts sting's results against the
numbers this script prints. Needs python3-numpy and python3-scipy.

x = 0 at the model end, x = L at the clamped root; theta = P int x/EI,
z = P int x^2/EI; M_w is the self-weight moment (a polynomial per section),
z_w(x) = int_x^L M_w (s - x)/EI ds, omega^2 = g int z_w w / int z_w^2 w.
"""
import numpy as np
from numpy.polynomial import Polynomial as Poly
from scipy.integrate import quad

P = 24000.0
G = 9.80665 / 0.0254  # in/s^2
MATERIALS = {"steel": (30e6, 0.281), "carbide": (90e6, 0.525)}
SECTIONS = [(48.5, 1.90, 2.30), (19.0, 2.30, 3.25), (60.0, 3.25, 3.25)]
HOLE = 0.5
Q = dict(epsabs=0.0, epsrel=1e-12, limit=200)


def evaluate(materials):
    b = np.concatenate([[0.0], np.cumsum([s[0] for s in SECTIONS])])
    radius, weight, moment = [], [], []
    V0 = M0 = 0.0
    for i, (l, rs, re) in enumerate(SECTIONS):
        r = Poly([rs - (re - rs) / l * b[i], (re - rs) / l])
        w = MATERIALS[materials[i]][1] * np.pi * (r ** 2 - HOLE ** 2)
        V = w.integ(lbnd=b[i]) + V0
        M = V.integ(lbnd=b[i]) + M0
        radius.append(r), weight.append(w), moment.append(M)
        V0, M0 = V(b[i + 1]), M(b[i + 1])

    def EI(x, i):
        return MATERIALS[materials[i]][0] * np.pi / 4 * (radius[i](x) ** 4 - HOLE ** 4)

    n = len(SECTIONS)
    theta = sum(quad(lambda x: x / EI(x, i), b[i], b[i + 1], **Q)[0] for i in range(n))
    z = sum(quad(lambda x: x * x / EI(x, i), b[i], b[i + 1], **Q)[0] for i in range(n))

    def zw(x):
        total = 0.0
        for i in range(n):
            lo, hi = max(b[i], x), b[i + 1]
            if hi > lo:
                total += quad(lambda s: moment[i](s) * (s - x) / EI(s, i), lo, hi, **Q)[0]
        return total

    q = dict(epsabs=0.0, epsrel=1e-10, limit=200)
    num = sum(quad(lambda x: zw(x) * weight[i](x), b[i], b[i + 1], **q)[0] for i in range(n))
    den = sum(quad(lambda x: zw(x) ** 2 * weight[i](x), b[i], b[i + 1], **q)[0] for i in range(n))
    freq = np.sqrt(G * num / den) / (2 * np.pi)
    return np.degrees(P * theta), P * z, freq


if __name__ == "__main__":
    for name, mats in [("steel", ["steel"] * 3), ("carbide", ["carbide"] * 3),
                       ("composite", ["carbide", "steel", "steel"])]:
        t, z, f = evaluate(mats)
        print(f"{name:10s} rotation {t:.12g} deg  deflection {z:.12g} in  frequency {f:.12g} Hz")
