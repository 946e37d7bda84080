#!/usr/bin/env python3
"""Figures of the paper-parameter campaign (`rheoband validate --paper --out DIR`).

usage: plot_paper.py DIR [FIGDIR]   (FIGDIR defaults to DIR)
Reads DIR/summary.json (its "runs": every finished run) and writes
  paper_flow_curves.png   sigma/u, P/u, E/u^2, z and mu against gdot at u = 2e-4 (u = 0 dashed)
  paper_collapse.png      sigma/u, z and mu against gdot/u at phi 0.75 for u = 2e-4 and 7e-4
  paper_jamming.png       the repulsive scan: z and sigma_y against phi
Only finished runs appear; error bars are the block sem of each run.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def value(run, key):
    v = run[key]
    return (np.nan if v["mean"] is None else v["mean"]), (np.nan if v["sem"] is None else v["sem"])


def curve(runs, phi, u, key, scale=1.0):
    sel = sorted((r for r in runs if abs(r["phi"] - phi) < 1e-9 and abs(r["u"] - u) < 1e-12),
                 key=lambda r: r["rate"])
    rate = np.array([r["rate"] for r in sel])
    m = np.array([value(r, key)[0] for r in sel]) * scale
    e = np.array([value(r, key)[1] for r in sel]) * abs(scale)
    return rate, m, e


def flow_curves(runs, out):
    u = 2e-4
    phis = sorted({r["phi"] for r in runs if abs(r["u"] - u) < 1e-12})
    fig, ax = plt.subplots(1, 5, figsize=(22, 4))
    panels = [("stress_xy", 1 / u, "sigma d / (eps u)", "log"),
              ("pressure", 1 / u, "P d / (eps u)", "symlog"),
              ("energy_per_particle", 1 / u ** 2, "E / (eps u^2)", "symlog"),
              ("z", 1.0, "z", "linear"),
              ("mu", 1.0, "mu = sigma / P", "linear")]
    cmap = plt.get_cmap("viridis")
    for k, phi in enumerate(phis):
        color = cmap(k / max(1, len(phis) - 1))
        for a, (key, scale, _, _) in zip(ax, panels):
            r, m, e = curve(runs, phi, u, key, scale)
            if key == "mu":  # mu only where P is resolved (P > 3 sem)
                _, p, pe = curve(runs, phi, u, "pressure")
                keep = p > 3 * pe
                r, m, e = r[keep], m[keep], e[keep]
            if len(r):
                a.errorbar(r, m, e, fmt="o-", ms=3, color=color, label="phi = %.2f" % phi)
    r, m, e = curve(runs, 0.65, 0.0, "stress_xy", 1 / u)
    if len(r):
        ax[0].errorbar(r, m, e, fmt="s--", ms=3, color="k", label="u = 0, phi = 0.65")
    for a, (key, _, label, yscale) in zip(ax, panels):
        a.set(xscale="log", xlabel="gdot", ylabel=label)
        if yscale == "symlog":
            a.set_yscale("symlog", linthresh=1e-2)
        else:
            a.set_yscale(yscale)
        if key == "z":
            a.axhline(4, color="k", ls=":", lw=0.8)
        if key == "pressure":
            a.axhline(0, color="k", ls=":", lw=0.8)
    ax[4].set_ylim(0, 3)
    ax[4].set_title("mu where P > 3 sem", fontsize=8)
    ax[0].legend(fontsize=6)
    fig.suptitle("u = 2e-4, b = 2, N = 1000 (finished runs)", fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, "paper_flow_curves.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(path)


def collapse(runs, out):
    fig, ax = plt.subplots(1, 3, figsize=(13, 4))
    for u, fmt in [(2e-4, "o-"), (7e-4, "s--")]:
        for a, (key, scale) in zip(ax, [("stress_xy", 1 / u), ("z", 1.0), ("mu", 1.0)]):
            r, m, e = curve(runs, 0.75, u, key, scale)
            if len(r):
                a.errorbar(r / u, m, e, fmt=fmt, ms=3, label="u = %g" % u)
    for a, label in zip(ax, ["sigma d / (eps u)", "z", "mu"]):
        a.set(xscale="log", xlabel="gdot / u  (~ gdot tau_a)", ylabel=label)
    ax[0].set_yscale("log")
    ax[1].axhline(4, color="k", ls=":", lw=0.8)
    if ax[0].get_legend_handles_labels()[0]:
        ax[0].legend(fontsize=7)
    fig.suptitle("phi = 0.75: collapse against gdot tau_a, tau_a ~ 1/u (finished runs)", fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, "paper_collapse.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(path)


def jamming(summary, out):
    check = next((c for c in summary["checks"] if c["name"] == "jamming"), None)
    if check is None or not check["measured"]["points"]:
        return
    m = check["measured"]
    pts = m["points"]
    phi = np.array([p["phi"] for p in pts])
    z = np.array([p["z"]["mean"] for p in pts])
    ze = np.array([p["z"]["sem"] for p in pts])
    s = np.array([p["sigma_y"]["mean"] for p in pts])
    se = np.array([p["sigma_y"]["sem"] for p in pts])
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
    ax[0].errorbar(phi, z, ze, fmt="o", label="u = 0, gdot = 1e-5")
    x = np.linspace(0.843, max(phi.max(), 0.85), 50)
    ax[0].plot(x, 4 + 3.78 * np.sqrt(x - 0.843), "r:", label="paper: phi_J 0.843, zeta0 3.78")
    if m["phi_J"] is not None and m["zeta0"] is not None:
        x = np.linspace(m["phi_J"], phi.max(), 50)
        ax[0].plot(x, 4 + m["zeta0"] * np.sqrt(x - m["phi_J"]), "b-",
                   label="fit: phi_J %.4f, zeta0 %.2f" % (m["phi_J"], m["zeta0"]))
    ax[0].axhline(4, color="k", ls="--", lw=0.8)
    ax[0].set(xlabel="phi", ylabel="z (rattlers included)")
    ax[0].legend(fontsize=7)
    ax[1].errorbar(phi, s, se, fmt="o")
    ax[1].axvline(0.843, color="r", ls=":")
    ax[1].set(yscale="log", xlabel="phi", ylabel="sigma at gdot = 1e-5",
              title="alpha = %s (paper 1.04)" % ("%.2f" % m["alpha"] if m["alpha"] is not None else "-"))
    fig.suptitle("jamming: %s" % check["verdict"], fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, "paper_jamming.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(path)


def main():
    src = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else src
    os.makedirs(out, exist_ok=True)
    summary = json.load(open(os.path.join(src, "summary.json")))
    runs = summary["runs"]
    flow_curves(runs, out)
    collapse(runs, out)
    jamming(summary, out)


if __name__ == "__main__":
    main()
