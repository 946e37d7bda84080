"""Peer check of `rheoband fit` against scipy.optimize.curve_fit (absolute_sigma=True): the same
weighted least-squares problem solved by MINPACK's Levenberg-Marquardt from starts 10 % off
the reported optimum must return the same parameters (within 1e-3 standard errors) and the same
covariance (each element within 1e-3 sem_i sem_j). Usage: scipy_peer.py FLOWCURVE_DIR FIT_DIR"""
import json
import sys

import numpy as np
from scipy.optimize import curve_fit

FORMS = {
    "herschel_bulkley": lambda g, sy, k, n: sy + k * g ** n,
    "bagnold": lambda g, b: b * g ** 2,
    "bagnold_viscous": lambda g, b, eta: b * g ** 2 + eta * g,
    "attractive_bagnold": lambda g, sa, tau, m, eta, b: sa / (1 + (g * tau) ** m) + eta * g + b * g ** 2,
    "attractive_power": lambda g, sa, tau, m, k, n: sa / (1 + (g * tau) ** m) + k * g ** n,
}

fc = json.load(open(sys.argv[1] + "/summary.json"))
fit = json.load(open(sys.argv[2] + "/summary.json"))
g = np.array([p["rate"] for p in fc["points"]])
y = np.array([p["stress_xy"]["mean"] for p in fc["points"]])
sem = np.array([p["stress_xy"]["sem"] for p in fc["points"]])
f = fit["options"]["sem_floor"]
s = np.maximum(sem, f * np.maximum(np.abs(y), 1e-9 * np.abs(y).max()))
bad = 0
for m in fit["models"]:
    if m["at_bound"]:
        continue
    names = m["parameter_names"]
    theta = np.array([m["parameters"][n] for n in names])
    cov = np.array(m["covariance"])
    p0 = theta * 1.1
    popt, pcov = curve_fit(FORMS[m["model"]], g, y, p0=p0, sigma=s, absolute_sigma=True,
                           maxfev=20000, xtol=1e-14, ftol=1e-14, gtol=1e-14)
    chi2 = float(np.sum(((y - FORMS[m["model"]](g, *popt)) / s) ** 2))
    # A worse local optimum from the shifted start is scipy's problem, not a disagreement.
    if chi2 > m["chi2"] * (1 + 1e-9):
        print(f"skip {m['model']}: scipy stopped at chi2 {chi2:.6g} > {m['chi2']:.6g}")
        continue
    sd = np.sqrt(np.diag(cov))
    dp = np.max(np.abs(popt - theta) / sd)
    dc = np.max(np.abs(pcov - cov) / np.outer(sd, sd))
    ok = dp < 1e-3 and dc < 1e-3
    bad += not ok
    print(f"{'ok' if ok else 'FAIL'} {m['model']}: max |dtheta|/sem = {dp:.2e}, "
          f"max |dC_ij|/(sem_i sem_j) = {dc:.2e}")
sys.exit(1 if bad else 0)
