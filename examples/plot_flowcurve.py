#!/usr/bin/python3
"""Flow curve with error bars and the fitted constitutive curves (log-log), with the unstable
window of the best non-monotonic fit, and the normalised residuals of each fit below.

    /usr/bin/python3 examples/plot_flowcurve.py FLOWCURVE_DIR FIT_DIR [--out flow_curve.png]

    /usr/bin/python3 examples/plot_flowcurve.py --make-synthetic DIR [--seed 1] [--noise 0.02]

writes DIR/summary.json, a synthetic flow curve sigma_a/(1+(g tau_a)^m) + eta g + B g^2
(sigma_a = 3e-3, tau_a = 1e3, m = 3, eta = 0.05, B = 1; 13 rates from 1e-4 to 1e-1) with
Gaussian noise of relative size `noise`, to try the fit and this script without an MD run.

FLOWCURVE_DIR holds the summary.json of `rheoband flowcurve`, FIT_DIR the one of `rheoband fit`
(either argument may also name the summary.json itself). The curves are the ones sampled in the
fit summary (`models[].curve`), so this script does not re-implement the forms.
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load_summary(path):
    if os.path.isdir(path):
        path = os.path.join(path, "summary.json")
    try:
        with open(path) as f:
            return json.load(f), path
    except OSError as e:
        sys.exit(f"plot_flowcurve: cannot read {path}: {e.strerror}")
    except json.JSONDecodeError as e:
        sys.exit(f"plot_flowcurve: {path} is not valid JSON: {e}")


def finite(x):
    return x is not None and math.isfinite(x)


SYNTHETIC = {"sigma_a": 3e-3, "tau_a": 1e3, "m": 3.0, "eta": 5e-2, "B": 1.0}


def make_synthetic(directory, seed, noise):
    import numpy as np

    p = SYNTHETIC
    rng = np.random.default_rng(seed)
    g = np.logspace(-4, -1, 13)
    s = p["sigma_a"] / (1 + (g * p["tau_a"]) ** p["m"]) + p["eta"] * g + p["B"] * g ** 2
    sem = noise * s
    mean = s + sem * rng.standard_normal(g.size)
    points = [{"rate": float(r), "stress_xy": {"mean": float(x), "sem": float(e)}}
              for r, x, e in zip(g, mean, sem)]
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "summary.json"), "w") as f:
        json.dump({"points": points, "synthetic": {"parameters": p, "noise": noise,
                                                   "seed": seed}}, f, indent=1)
    print(os.path.join(directory, "summary.json"))


def main():
    if "--make-synthetic" in sys.argv:
        ap = argparse.ArgumentParser()
        ap.add_argument("--make-synthetic", required=True, metavar="DIR")
        ap.add_argument("--seed", type=int, default=1)
        ap.add_argument("--noise", type=float, default=0.02)
        a = ap.parse_args()
        make_synthetic(a.make_synthetic, a.seed, a.noise)
        return
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("flowcurve", help="flow-curve directory or its summary.json")
    ap.add_argument("fit", help="fit directory or its summary.json")
    ap.add_argument("--out", help="PNG to write (default: FIT_DIR/fit.png)")
    ap.add_argument("--models", help="comma-separated models to draw (default: all)")
    args = ap.parse_args()

    fc, fc_path = load_summary(args.flowcurve)
    fit, fit_path = load_summary(args.fit)
    out = args.out or os.path.join(os.path.dirname(os.path.abspath(fit_path)), "fit.png")

    pts = [p for p in fc.get("points", [])
           if finite(p.get("rate")) and finite(p.get("stress_xy", {}).get("mean"))]
    if not pts:
        sys.exit(f"plot_flowcurve: {fc_path} has no points with a finite rate and stress_xy")
    rates = [p["rate"] for p in pts]
    stress = [p["stress_xy"]["mean"] for p in pts]
    sems = [p["stress_xy"].get("sem") or 0.0 for p in pts]

    wanted = set(args.models.split(",")) if args.models else None
    models = [m for m in fit.get("models", []) if wanted is None or m["model"] in wanted]
    best = fit.get("best")
    best_nm = fit.get("best_non_monotonic")

    fig, (ax, axr) = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1]})
    ax.errorbar(rates, stress, yerr=sems, fmt="o", color="k", ms=4, capsize=2, zorder=5,
                label="MD flow curve")
    for i, m in enumerate(models):
        colour = f"C{i}"
        curve = m.get("curve", {})
        g = [x for x, s in zip(curve.get("rate", []), curve.get("stress", []))
             if finite(s) and s > 0]
        s = [s for s in curve.get("stress", []) if finite(s) and s > 0]
        rchi = m.get("reduced_chi2")
        label = m["model"] + (f"  $\\chi^2_\\nu$={rchi:.3g}" if finite(rchi) else "")
        if m["model"] == best:
            label += "  (best)"
        ax.plot(g, s, "-", color=colour, lw=2.2 if m["model"] == best else 1.2, label=label)
        res = m.get("residuals", [])
        axr.plot(rates[:len(res)], [r if finite(r) else float("nan") for r in res], "o-",
                 color=colour, ms=3, lw=0.8)
        w = m.get("unstable_window")
        if m["model"] == best_nm and w:
            lo, hi = w["low"], w["high"]
            if finite(lo.get("mean")) and finite(hi.get("mean")):
                for a in (ax, axr):
                    a.axvspan(lo["mean"], hi["mean"], color=colour, alpha=0.12, lw=0)
                    for e in (lo, hi):
                        if finite(e.get("sem")) and e["sem"] > 0:
                            a.axvspan(max(e["mean"] - e["sem"], 1e-300), e["mean"] + e["sem"],
                                      color=colour, alpha=0.25, lw=0)
                ax.text(math.sqrt(lo["mean"] * hi["mean"]), 0.03,
                        "d$\\sigma$/d$\\dot\\gamma$ < 0", transform=ax.get_xaxis_transform(),
                        ha="center", fontsize=8, color=colour)
    ax.set_xscale("log")
    ax.set_yscale("log")
    lo_s = min(s for s in stress if s > 0) if any(s > 0 for s in stress) else 1e-6
    hi_s = max(stress)
    ax.set_ylim(lo_s / 3.0, hi_s * 3.0)
    ax.set_xlim(min(rates) / 2.0, max(rates) * 2.0)
    ax.set_ylabel("shear stress $\\sigma_{xy}$")
    ax.legend(fontsize=7, loc="best")
    axr.axhline(0.0, color="k", lw=0.6)
    axr.set_ylabel("(data - fit)/sem")
    axr.set_xlabel("shear rate $\\dot\\gamma$")
    axr.set_xscale("log")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print(out)


if __name__ == "__main__":
    main()
