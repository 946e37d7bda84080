#!/usr/bin/python3
"""Matched-error table and speed-against-error figure from bench/continuum/results/*.jsonl.
Usage: /usr/bin/python3 report.py RESULTS_DIR FIGURE.png   (prints the markdown table)"""
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

CASES = [("steady-cubic", "steady, cubic (L/w = 70, f = 1/2)"),
         ("steady-bump", "steady, 0.1g + 2g exp(-g) (L = 20, kappa = 2e-3)"),
         ("transient", "transient, momentum form to t = 0.5 (L = 10, cubic)")]
TARGETS = (1e-6, 1e-8)


def load(path):
    try:
        with open(path) as f:
            return [json.loads(l) for l in f if l.startswith("{")]
    except FileNotFoundError:
        return []


def best(rows, target):
    ok = [r for r in rows if r["profile_error"] <= target and r.get("status", 0) == 0]
    return min(ok, key=lambda r: r["seconds"]) if ok else None


def describe(r, cpp):
    if r is None:
        return "not reached", None
    if cpp:
        grid = f'{r["cells"]} cells' + (f', clustered B={r["clustering"]:g}' if r.get("clustering", 0) else ", uniform")
    else:
        grid = f'{r["nodes"]} nodes'
    return f'{r["seconds"] * 1e3:.3g} ms ({grid}, tol {r["tolerance"]:g}, error {r["profile_error"]:.2g})', r["seconds"]


def main():
    out, fig_path = sys.argv[1], sys.argv[2]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    print("| problem | target profile error | rheoband (C++) | scipy | speed-up |")
    print("|---|---|---|---|---|")
    for ax, (case, title) in zip(axes, CASES):
        cpp = load(f"{out}/cpp_{case.replace('-', '_')}.jsonl")
        if case == "steady-cubic":
            # The tanh guess is the exact continuum solution: a loose Newton tolerance accepts it
            # untouched and its "error" is not that of a solve. Count only converged solves.
            cpp = [r for r in cpp if r["tolerance"] <= 1e-12]
        sci = load(f"{out}/scipy_{case.replace('-', '_')}.jsonl")
        for target in TARGETS:
            c_text, c_s = describe(best(cpp, target), True)
            s_text, s_s = describe(best(sci, target), False)
            ratio = f"{s_s / c_s:.1f}x" if c_s and s_s else "-"
            print(f"| {title} | {target:g} | {c_text} | {s_text} | {ratio} |")
        for rows, label, marker in ((cpp, "rheoband", "o"), (sci, "scipy", "s")):
            groups = {}
            for r in rows:
                key = r.get("clustering", 0) if label == "rheoband" else 0
                groups.setdefault(key, []).append(r)
            for key, rs in sorted(groups.items()):
                name = label if label == "scipy" else (f"rheoband, clustered B={key:g}" if key else "rheoband, uniform")
                ax.loglog([r["profile_error"] for r in rs], [r["seconds"] for r in rs], marker,
                          ms=4, alpha=0.7, label=name)
        for target in TARGETS:
            ax.axvline(target, color="grey", lw=0.8, ls=":")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("max profile error")
        ax.set_ylabel("wall time (s)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(fig_path, dpi=120)


if __name__ == "__main__":
    main()
