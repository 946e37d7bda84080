#!/usr/bin/env python3
"""S(q) and non-affine dynamics against shear rate (paper: "Structure factor", "Microscopic
dynamics"). Reads DIR/u<U>_r<RATE>/summary.json written by `rheoband shear` with
observables.structure_factor and observables.non_affine (runs: examples/validation/run_structure_dynamics.sh),
prints a table and draws two figures.

Usage: /usr/bin/python3 plot_structure_dynamics.py DIR OUT_PREFIX
"""
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def load(directory):
    runs = []
    for path in glob.glob(os.path.join(directory, "u*_r*/summary.json")):
        name = os.path.basename(os.path.dirname(path))
        u = float(name.split("_r")[0][1:])
        with open(path) as f:
            d = json.load(f)
        runs.append((u, d["rate"], d))
    return sorted(runs, key=lambda r: (r[0], r[1]))


def msd_at(na, lag_strain, rate):
    """MSD_x, MSD_y at the lag closest to lag_strain (in units of strain)."""
    lag = np.array(na["lag"]) * rate
    k = int(np.argmin(np.abs(lag - lag_strain)))
    return lag[k], na["msd_x"][k], na["msd_y"][k]


def main():
    directory, prefix = sys.argv[1], sys.argv[2]
    runs = load(directory)
    us = sorted({r[0] for r in runs})
    print("u rate gdot/u stress_xy z S(q1) S00(q1) S11(q1) q1 msd_y/msd_x@strain1 (v_x/g)^2 (v_y/g)^2 D_y")
    for u, rate, d in runs:
        sq, na = d["structure_factor"], d.get("non_affine")
        line = f"{u:g} {rate:.3g} {rate / u:.3g} {d['stress_xy']['mean']:.4g} {d['z']['mean']:.3f} " \
               f"{sq['S'][0]:.3g} {sq['S00'][0]:.3g} {sq['S11'][0]:.3g} {sq['q'][0]:.3f}"
        if na:
            _, mx, my = msd_at(na, 1.0, rate)
            line += f" {my / mx:.3f} {na['mean_square_vx']['mean'] / rate**2:.4g}" \
                    f" {na['mean_square_vy']['mean'] / rate**2:.4g} {na['diffusion_y']['mean']:.3g}"
        print(line)

    # Figure 1: S(q) at each rate for the middle u; S(q_min) and its partials against gdot/u
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    mid = us[len(us) // 2]
    for u, rate, d in runs:
        if u != mid:
            continue
        sq = d["structure_factor"]
        axes[0].loglog(sq["q"], sq["S"], "-o", ms=3, label=f"rate {rate:.2g}")
    axes[0].set_xlabel("q")
    axes[0].set_ylabel("S(q)")
    axes[0].set_title(f"u = {mid:g}, phi = 0.70, b = 0.5, N = 4000")
    axes[0].legend(fontsize=8)
    for u in us:
        sel = [(rate, d) for uu, rate, d in runs if uu == u]
        x = np.array([rate / u for rate, _ in sel])
        for key, style in (("S", "-o"), ("S00", "--s"), ("S11", ":^")):
            axes[1].loglog(x, [d["structure_factor"][key][0] for _, d in sel], style, ms=4,
                           label=f"{key}, u = {u:g}")
    axes[1].set_xlabel("rate / u  (rate tau_a, tau_a ~ 1/u)")
    axes[1].set_ylabel("value at the smallest q = 2 pi / L")
    axes[1].legend(fontsize=7, ncol=3)
    fig.tight_layout()
    fig.savefig(prefix + "_structure_factor.png", dpi=110)

    # Figure 2: MSD_x, MSD_y against strain (middle u); (v/g)^2 and D_y against gdot/u
    if all(d.get("non_affine") for _, _, d in runs):
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
        for u, rate, d in runs:
            if u != mid:
                continue
            na = d["non_affine"]
            strain = np.array(na["lag"]) * rate
            line, = axes[0].loglog(strain[1:], na["msd_x"][1:], "-", label=f"x, rate {rate:.2g}")
            axes[0].loglog(strain[1:], na["msd_y"][1:], "--", color=line.get_color())
        axes[0].set_xlabel("lag strain")
        axes[0].set_ylabel("non-affine MSD (solid x, dashed y)")
        axes[0].legend(fontsize=7)
        for u in us:
            sel = [(rate, d) for uu, rate, d in runs if uu == u]
            x = np.array([rate / u for rate, _ in sel])
            vx = [d["non_affine"]["mean_square_vx"]["mean"] / rate**2 for rate, d in sel]
            vy = [d["non_affine"]["mean_square_vy"]["mean"] / rate**2 for rate, d in sel]
            line, = axes[1].loglog(x, vx, "-o", ms=4, label=f"x, u = {u:g}")
            axes[1].loglog(x, vy, "--s", ms=4, color=line.get_color(), label=f"y, u = {u:g}")
            dy = [d["non_affine"]["diffusion_y"]["mean"] for _, d in sel]
            dye = [d["non_affine"]["diffusion_y"]["sem"] for _, d in sel]
            axes[2].errorbar(x, dy, yerr=dye, fmt="-o", ms=4, label=f"u = {u:g}")
        axes[1].set_xlabel("rate / u")
        axes[1].set_ylabel("(v / rate)^2")
        axes[1].legend(fontsize=7)
        axes[2].set_xscale("log")
        axes[2].set_yscale("log")
        axes[2].set_xlabel("rate / u")
        axes[2].set_ylabel("D_y")
        axes[2].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(prefix + "_non_affine.png", dpi=110)


if __name__ == "__main__":
    main()
