#!/usr/bin/python3
"""The analytic surface of examples/continuum/surface.toml and its exact answer.

    sigma(g, phi) = 1 + 2 dphi + (1 + dphi) (x^3 - x),   x = g - 2, dphi = phi - 0.6
    P(g, phi)     = 1 + 10 dphi + 0.5 x

P is linear in phi and g, so with kappa_phi = 0 the selected pressure is exact,
Pi = 1 + 10 (phi_bar - 0.6) + 0.5 (Gamma - 2), and the stress is the equal-area stress of
sigma_Pi(g) = sigma(g, phi_Pi(g)), phi_Pi(g) = 0.6 + (Pi - 1 - 0.5 x) / 10 (scipy: brentq, quad).

    /usr/bin/python3 examples/continuum/surface_example.py surface   # writes surface.json
    /usr/bin/python3 examples/continuum/surface_example.py answer    # prints the exact answer
"""
import json
import sys
from pathlib import Path

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq

PHI_BAR = 0.62
RATES = [1.6, 2.2, 2.6]


def sigma(g, phi):
    x, dp = g - 2.0, phi - 0.6
    return 1.0 + 2.0 * dp + (1.0 + dp) * (x**3 - x)


def pressure(g, phi):
    return 1.0 + 10.0 * (phi - 0.6) + 0.5 * (g - 2.0)


def exact(rate):
    pi = 1.0 + 10.0 * (PHI_BAR - 0.6) + 0.5 * (rate - 2.0)
    phi_pi = lambda g: 0.6 + (pi - 1.0 - 0.5 * (g - 2.0)) / 10.0
    s = lambda g: sigma(g, phi_pi(g))
    ds = lambda g: (s(g + 1e-6) - s(g - 1e-6)) / 2e-6
    g_max = brentq(ds, 0.6, 2.0, xtol=1e-15)
    g_min = brentq(ds, 2.0, 3.4, xtol=1e-15)

    def area(stress):
        lo = brentq(lambda g: s(g) - stress, -2.0, g_max, xtol=1e-15)
        hi = brentq(lambda g: s(g) - stress, g_min, 6.0, xtol=1e-15)
        return quad(lambda g: s(g) - stress, lo, hi, epsabs=1e-13, epsrel=1e-13)[0], lo, hi

    stress = brentq(lambda st: area(st)[0], s(g_min), s(g_max), xtol=1e-15)
    _, lo, hi = area(stress)
    return {"stress": stress, "pressure": pi, "rate_low": lo, "rate_high": hi,
            "phi_low": phi_pi(lo), "phi_high": phi_pi(hi)}


def main():
    what = sys.argv[1] if len(sys.argv) > 1 else "answer"
    if what == "surface":
        phis = list(np.linspace(0.5, 0.8, 5))
        rates = list(np.linspace(0.5, 3.5, 9))
        table = lambda f: [[f(g, phi) for g in rates] for phi in phis]
        sem = [[1e-4 for _ in rates] for _ in phis]
        out = {"phi": phis, "rate": rates, "stress_xy": table(sigma), "pressure": table(pressure),
               "stress_xy_sem": sem, "pressure_sem": sem,
               "scene": "analytic surface of examples/continuum/surface_example.py"}
        Path(__file__).with_name("surface.json").write_text(json.dumps(out, indent=1) + "\n")
    else:
        for rate in RATES:
            print(rate, json.dumps(exact(rate)))


if __name__ == "__main__":
    main()
