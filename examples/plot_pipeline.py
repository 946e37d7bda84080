#!/usr/bin/python3
"""Figures of a `rheoband pipeline` output directory OUT:

  OUT/flow_curve.png      the small-N flow curve with error bars and the fits (plot_flowcurve.py)
  OUT/band_profiles.png   predicted and measured local-rate profiles, one panel per rate
                          (and per seed: a row each with band.seeds > 1)
  OUT/fraction_vs_rate.png  fluid fraction against applied rate: measured points, the
                          continuum prediction and the lever-rule line

    /usr/bin/python3 examples/plot_pipeline.py OUT
"""
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    with open(path) as f:
        return json.load(f)


def value(j):
    if isinstance(j, dict) and isinstance(j.get("mean"), (int, float)):
        sem = j.get("sem")
        return j["mean"], (sem if isinstance(sem, (int, float)) else 0.0)
    return math.nan, 0.0


def numbers(values):
    """JSON nulls (non-finite values) as NaN; None when nothing is finite."""
    out = [math.nan if v is None else v for v in values]
    return out if any(math.isfinite(v) for v in out) else None


def main():
    out = sys.argv[1]
    here = os.path.dirname(os.path.abspath(__file__))
    subprocess.run([sys.executable, os.path.join(here, "plot_flowcurve.py"), os.path.join(out, "flowcurve"),
                    os.path.join(out, "fit"), "--out", os.path.join(out, "flow_curve.png")], check=False)
    pred = load(os.path.join(out, "predict", "summary.json"))
    band = load(os.path.join(out, "band", "summary.json"))
    summary = load(os.path.join(out, "summary.json"))
    height = band["height"]

    points = band["points"]
    seeds = band.get("seeds_per_rate", 1)  # band writes the points seed by seed
    cols = len(points) // seeds
    fig, axes = plt.subplots(seeds, cols, figsize=(4.2 * cols, 3.4 * seeds), squeeze=False)
    for k, m in enumerate(points):
        ax = axes[k // cols][k % cols]
        rate = m["rate"]
        p = next((q for q in pred["predictions"] if abs(q["rate"] - rate) <= 1e-9 * rate), None)
        prof = m["profile"]
        rates = numbers(prof["local_rate"])
        if rates is not None:
            ax.errorbar(prof["y"], rates, yerr=numbers(prof["local_rate_sem"]), fmt="o", ms=3,
                        label="measured (centred)")
        if p is not None and p["profile"]["y"]:
            y, g = p["profile"]["y"], p["profile"]["g"]
            # the continuum profile has its fast band at L/2 like the centred measurement
            ax.plot(y, g, "-", label="continuum")
        ax.axhline(rate, color="grey", lw=0.8, ls=":")
        ax.set_title(f"applied rate {rate:.3g}" + (f", seed {m['seed']}" if seeds > 1 else ""))
        ax.set_xlabel("y")
        ax.set_xlim(0, height)
    axes[0][0].set_ylabel("local shear rate")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "band_profiles.png"), dpi=120)

    fig, ax = plt.subplots(figsize=(5, 3.6))
    rows = summary["comparison"]
    r = [row["rate"] for row in rows]
    mf = [value(row["measured_fraction"]) for row in rows]
    pf = [value(row["predicted_fraction"]) for row in rows]
    if any(math.isfinite(v) for v, _ in mf):
        ax.errorbar(r, [v for v, _ in mf], yerr=[e for _, e in mf], fmt="o", label="measured (large N)")
    ax.errorbar(r, [v for v, _ in pf], yerr=[e for _, e in pf], fmt="s", mfc="none", label="continuum")
    lows = [value(q["rate_low"])[0] for q in pred["predictions"] if q["banded"]]
    highs = [value(q["rate_high"])[0] for q in pred["predictions"] if q["banded"]]
    if lows and highs:
        lo, hi = sum(lows) / len(lows), sum(highs) / len(highs)
        xs = [lo + (hi - lo) * k / 50 for k in range(51)]
        ax.plot(xs, [(x - lo) / (hi - lo) for x in xs], "-", color="grey", label="lever rule")
    ax.set_xlabel("applied rate")
    ax.set_ylabel("fluid fraction")
    ax.set_ylim(-0.05, 1.05)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fraction_vs_rate.png"), dpi=120)


if __name__ == "__main__":
    main()
