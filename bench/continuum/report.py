#!/usr/bin/python3
"""Matched-error table and speed-against-error figure from bench/continuum/results/*.jsonl.
Usage: /usr/bin/python3 report.py RESULTS_DIR FIGURE.png   (prints the markdown table)

The transient has two discretizations on each side: the fourth-order finite differences of
continuum/transient.cpp (C++: CVODE BDF + KLU; scipy: BDF with the sparse Jacobian) and the
Fourier pseudo-spectral one of continuum/spectral.cpp (C++: CVODE BDF + preconditioned GMRES;
scipy: BDF with the dense Jacobian). The headline row takes the fastest configuration of each
side over both; the like-for-like rows follow."""
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

STEADY = [("steady-cubic", "steady, cubic (L/w = 70, f = 1/2)"),
          ("steady-bump", "steady, 0.1g + 2g exp(-g) (L = 20, kappa = 2e-3)")]
TRANSIENT = "transient, momentum form to t = 0.5 (L = 10, cubic)"
TARGETS = (1e-6, 1e-8)


def load(path, label):
    try:
        with open(path) as f:
            rows = [json.loads(l) for l in f if l.startswith("{")]
    except FileNotFoundError:
        return []
    for r in rows:
        r["label"] = label
    return rows


def best(rows, target):
    ok = [r for r in rows if r["profile_error"] <= target and r.get("status", 0) == 0]
    return min(ok, key=lambda r: r["seconds"]) if ok else None


def describe(r, cpp):
    if r is None:
        return "not reached", None
    kind = r.get("kind", "")
    if cpp:
        unit = "points" if kind == "spectral" else "cells"
        grid = f'{r["cells"]} {unit}' + (f', clustered B={r["clustering"]:g}' if r.get("clustering", 0) else (", uniform" if not kind else ""))
    else:
        grid = f'{r["nodes"]} nodes'
    prefix = {"spectral": "spectral, ", "fd": "FD, "}.get(kind, "")
    if not cpp and kind:
        prefix += "OpenBLAS, " if r.get("blas") == "openblas" else "reference BLAS, "
    return f'{r["seconds"] * 1e3:.3g} ms ({prefix}{grid}, tol {r["tolerance"]:g}, error {r["profile_error"]:.2g})', r["seconds"]


def row(title, cpp, sci, target):
    c_text, c_s = describe(best(cpp, target), True)
    s_text, s_s = describe(best(sci, target), False)
    ratio = f"{s_s / c_s:.1f}x" if c_s and s_s else "-"
    print(f"| {title} | {target:g} | {c_text} | {s_text} | {ratio} |")


def plot(ax, series, title):
    for rows, name, marker in series:
        if rows:
            ax.loglog([r["profile_error"] for r in rows], [r["seconds"] for r in rows], marker,
                      ms=4, alpha=0.7, label=name)
    for target in TARGETS:
        ax.axvline(target, color="grey", lw=0.8, ls=":")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("max profile error")
    ax.set_ylabel("wall time (s)")
    ax.legend(fontsize=7)


def main():
    out, fig_path = sys.argv[1], sys.argv[2]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    print("| problem | target profile error | rheoband (C++) | scipy | speed-up |")
    print("|---|---|---|---|---|")
    for ax, (case, title) in zip(axes, STEADY):
        cpp = load(f"{out}/cpp_{case.replace('-', '_')}.jsonl", "rheoband")
        # The tanh guess is the exact continuum solution: a loose Newton tolerance accepts it
        # untouched and its "error" is not that of a solve. Count only converged solves.
        if case == "steady-cubic":
            cpp = [r for r in cpp if r["tolerance"] <= 1e-12]
        sci = load(f"{out}/scipy_{case.replace('-', '_')}.jsonl", "scipy")
        for target in TARGETS:
            row(title, cpp, sci, target)
        groups = {}
        for r in cpp:
            groups.setdefault(r.get("clustering", 0), []).append(r)
        series = [(rs, f"rheoband, clustered B={key:g}" if key else "rheoband, uniform", "o")
                  for key, rs in sorted(groups.items())]
        plot(ax, series + [(sci, "scipy solve_bvp", "s")], title)
    cpp_fd = load(f"{out}/cpp_transient.jsonl", "rheoband")
    cpp_sp = load(f"{out}/cpp_transient_spectral.jsonl", "rheoband")
    sci_fd = load(f"{out}/scipy_transient.jsonl", "scipy")
    sci_sp = load(f"{out}/scipy_transient_spectral.jsonl", "scipy")
    sci_fd_ob = load(f"{out}/scipy_transient_openblas.jsonl", "scipy")
    sci_sp_ob = load(f"{out}/scipy_transient_spectral_openblas.jsonl", "scipy")
    for rows, kind in ((cpp_fd, "fd"), (cpp_sp, "spectral"), (sci_fd, "fd"), (sci_sp, "spectral"),
                       (sci_fd_ob, "fd"), (sci_sp_ob, "spectral")):
        for r in rows:
            r["kind"] = kind
    for r in sci_fd_ob + sci_sp_ob:
        r["blas"] = "openblas"
    sci_fd_all, sci_sp_all = sci_fd + sci_fd_ob, sci_sp + sci_sp_ob
    for target in TARGETS:
        row(TRANSIENT + ", fastest of each side", cpp_fd + cpp_sp, sci_fd_all + sci_sp_all, target)
    for target in TARGETS:
        row("transient, both on the spectral discretization", cpp_sp, sci_sp_all, target)
    for target in TARGETS:
        row("transient, both on the fourth-order FD discretization", cpp_fd, sci_fd_all, target)
    if sci_sp_ob:
        for target in TARGETS:
            row("transient, spectral, scipy on Debian's default (reference) BLAS", cpp_sp, sci_sp, target)
    plot(axes[2], [(cpp_fd, "rheoband FD (CVODE + KLU)", "o"),
                   (cpp_sp, "rheoband spectral (CVODE + GMRES)", "D"),
                   (sci_fd, "scipy BDF, FD, sparse Jacobian", "s"),
                   (sci_sp, "scipy BDF, spectral, dense Jacobian", "^"),
                   (sci_fd_ob, "scipy BDF, FD, sparse, OpenBLAS", "x"),
                   (sci_sp_ob, "scipy BDF, spectral, dense, OpenBLAS", "v")], TRANSIENT)
    fig.tight_layout()
    fig.savefig(fig_path, dpi=120)


if __name__ == "__main__":
    main()
