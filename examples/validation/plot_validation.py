#!/usr/bin/env python3
"""Figures of a `rheoband validate` run: one PNG per check found in DIR/summary.json.

usage: plot_validation.py DIR [FIGDIR]   (FIGDIR defaults to DIR)
Writes validation_<check>.png; each panel shows the measured points with their standard errors.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def arrays(run, key):
    pts = run["points"]
    rate = np.array([p["rate"] for p in pts])
    mean = np.array([np.nan if p[key]["mean"] is None else p[key]["mean"] for p in pts])
    sem = np.array([np.nan if p[key]["sem"] is None else p[key]["sem"] for p in pts])
    return rate, mean, sem


def label(run):
    return "phi=%.2f u=%g b=%g N=%d" % (run["phi"], run["u"], run["damping"], run["n"])


def bagnold(check, ax):
    (run,) = check["runs"]
    r, s, e = arrays(run, "stress_xy")
    ax[0].errorbar(r, s, e, fmt="o", label=label(run))
    slope = check["measured"]["slope"]
    ref = s[0] * (r / r[0]) ** 2
    ax[0].plot(r, ref, "k--", label="slope 2 (paper: Bagnold)")
    ax[0].set(xscale="log", yscale="log", xlabel="gdot", ylabel="sigma_xy",
              title="Bagnold: measured slope %.3f" % slope)
    ax[0].legend(fontsize=7)


def jamming_bracket(check, ax):
    phis = [run["phi"] for run in check["runs"]]
    z = [run["points"][0]["z"]["mean"] for run in check["runs"]]
    ze = [run["points"][0]["z"]["sem"] for run in check["runs"]]
    ax[0].errorbar(phis, z, ze, fmt="o")
    ax[0].axhline(4, color="k", ls="--", label="z_iso = 4")
    ax[0].axvline(0.843, color="r", ls=":", label="paper phi_J = 0.843")
    ax[0].set(xlabel="phi", ylabel="z at gdot = 3e-4", title="u = 0: z brackets 4")
    ax[0].legend(fontsize=7)


def curves(check, ax, keys=("stress_xy", "energy_per_particle", "z", "pressure"), scale_u=False):
    for run in check["runs"]:
        u = run["u"]
        for a, key in zip(ax, keys):
            r, m, e = arrays(run, key)
            x = r / u if scale_u else r
            f = 1.0
            if scale_u and key == "stress_xy":
                f = 1.0 / u
            if scale_u and key == "energy_per_particle":
                f = 1.0 / u ** 2
            a.errorbar(x, m * f, e * f, fmt="o-", ms=3, label=label(run))
    for a, key in zip(ax, keys):
        ylab = key
        if scale_u and key == "stress_xy":
            ylab = "sigma_xy / u"
        if scale_u and key == "energy_per_particle":
            ylab = "E / u^2"
        a.set(xscale="log", xlabel="gdot / u  (~ gdot tau_a)" if scale_u else "gdot", ylabel=ylab)
        if key == "z":
            a.axhline(4, color="k", ls="--", lw=0.8)
        if key == "pressure":
            a.axhline(0, color="k", ls="--", lw=0.8)
    ax[0].legend(fontsize=6)


def jamming_scan(check, ax):
    pts = check["measured"]["points"]
    phi = np.array([p["phi"] for p in pts])
    z = np.array([p["z"]["mean"] for p in pts])
    ze = np.array([p["z"]["sem"] for p in pts])
    s = np.array([p["sigma_y"]["mean"] for p in pts])
    se = np.array([p["sigma_y"]["sem"] for p in pts])
    m = check["measured"]
    ax[0].errorbar(phi, z, ze, fmt="o", label="measured (gdot = 3e-4)")
    ax[0].axhline(4, color="k", ls="--", lw=0.8)
    if m["phi_J_from_z"] is not None:
        pj, z0 = m["phi_J_from_z"], m["zeta0"]
        x = np.linspace(pj, phi.max(), 50)
        ax[0].plot(x, 4 + z0 * np.sqrt(x - pj), "b-", label="fit: phi_J=%.3f zeta0=%.2f" % (pj, z0))
    x = np.linspace(0.843, phi.max(), 50)
    ax[0].plot(x, 4 + 3.78 * np.sqrt(x - 0.843), "r:", label="paper: 0.843, 3.78")
    ax[0].set(xlabel="phi", ylabel="z", title="u = 0: z -> 4 at phi_J")
    ax[0].legend(fontsize=7)
    ax[1].errorbar(phi, s, se, fmt="o")
    ax[1].set(yscale="log", xlabel="phi", ylabel="sigma at gdot = 3e-4",
              title="phi_J(sigma_y) = %s, alpha = %s" % (
                  "%.3f" % m["phi_J_from_sigma_y"] if m["phi_J_from_sigma_y"] else "-",
                  "%.2f" % m["alpha"] if m["alpha"] else "-"))
    ax[1].axvline(0.843, color="r", ls=":")


def main():
    src = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else src
    os.makedirs(out, exist_ok=True)
    summary = json.load(open(os.path.join(src, "summary.json")))
    for check in summary["checks"]:
        name = check["name"]
        if name == "bagnold":
            fig, ax = plt.subplots(1, 1, figsize=(4.5, 3.6), squeeze=False)
            bagnold(check, ax[0])
        elif name == "jamming_bracket":
            fig, ax = plt.subplots(1, 1, figsize=(4.5, 3.6), squeeze=False)
            jamming_bracket(check, ax[0])
        elif name == "jamming_scan":
            fig, ax = plt.subplots(1, 2, figsize=(9, 3.6), squeeze=False)
            jamming_scan(check, ax[0])
        elif name == "tau_a_collapse":
            fig, ax = plt.subplots(2, 4, figsize=(16, 7))
            curves(check, ax[0], keys=("stress_xy", "energy_per_particle", "z", "mu"))
            curves(check, ax[1], keys=("stress_xy", "energy_per_particle", "z", "mu"), scale_u=True)
            for row in ax:
                row[0].set_yscale("log")
        elif name == "attraction_scaling":

            fig, ax = plt.subplots(1, 4, figsize=(16, 3.6), squeeze=False)
            curves(check, ax[0], keys=("stress_xy", "energy_per_particle", "z", "mu"), scale_u=True)
            ax[0][3].set_ylim(-1, 4)
        else:
            fig, ax = plt.subplots(1, 4, figsize=(16, 3.6), squeeze=False)
            curves(check, ax[0])
            if name != "negative_pressure":
                ax[0][0].set_yscale("log")
        fig.suptitle("%s: %s (%.0f CPU s)" % (name, "pass" if check["pass"] else "FAIL",
                                              check["cpu_seconds"]), fontsize=9)
        fig.tight_layout()
        path = os.path.join(out, "validation_%s.png" % name)
        fig.savefig(path, dpi=110)
        plt.close(fig)
        print(path)


if __name__ == "__main__":
    main()
