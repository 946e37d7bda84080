#!/usr/bin/python3
"""Band over strain in a `rheoband band` output directory (docs/pipeline.md, "Known limits").

For each rate: the threshold fraction (coupling/band_fraction.hpp, re-implemented here) of the
mean centred local-rate profile over blocks of BLOCK unit-strain windows, its plateau rates, the
mean band centre of the block, and the mean stress_xy of the run over the same strains.

    /usr/bin/python3 examples/plot_band_windows.py DIR [BLOCK=4] [PNG]

With PNG: a figure of the block fractions and the stress against strain, and of the first and
last block's centred profiles (first rate only).
"""
import json
import math
import sys

import h5py
import numpy as np


def share_mean(g, share, top):
    s = np.sort(g)
    k = min(len(s), max(2, int(round(share * len(s)))))
    return s[-k:].mean() if top else s[:k].mean()


def threshold(g, length):
    lo, hi = share_mean(g, 0.25, False), share_mean(g, 0.10, True)
    mid = 0.5 * (lo + hi)
    dy = length / len(g)
    above = 0.0
    for i in range(len(g)):
        a, b = g[i] - mid, g[(i + 1) % len(g)] - mid
        if a > 0 and b > 0:
            above += dy
        elif a > 0 or b > 0:
            above += dy * (a if a > 0 else b) / (abs(a) + abs(b))
    return above / length, lo, hi


def main():
    out = sys.argv[1]
    block = int(sys.argv[2]) if len(sys.argv) > 2 else 4
    png = sys.argv[3] if len(sys.argv) > 3 else None
    rows = []
    summary = json.load(open(f"{out}/summary.json"))
    length = summary["height"]
    with h5py.File(f"{out}/band.h5") as h:
        for k, point in enumerate(summary["points"]):
            g = h[f"rate_{k:02d}"]
            rate = g["rate"][0]
            win = g["centred_window_local_rate"][:]
            end = g["window_strain_end"][:]
            centre = g["band_centre"][:]
            run = f"{out}/run_{k:02d}/shear.h5" if not summary["ramp"] else None
            strain = stress = None
            if run:
                with h5py.File(run) as r:
                    strain = r["observables/strain/value"][:]
                    stress = r["observables/stress_xy/value"][:]
            print(f"rate {rate:g}: {len(win)} windows, whole run threshold fraction "
                  f"{point['band_threshold']['fraction_high']['mean']:.3f}")
            print("  strain      fraction  g_low/rate g_high/rate centre  stress_xy")
            for b0 in range(0, len(win), block):
                sl = slice(b0, min(b0 + block, len(win)))
                f, lo, hi = threshold(np.nanmean(win[sl], axis=0), length)
                s0 = end[b0] - (end[1] - end[0] if len(end) > 1 else 1.0)
                s1 = end[sl][-1]
                st = (stress[(strain > s0) & (strain <= s1)].mean() if stress is not None
                      else math.nan)
                if k == 0:
                    rows.append((s0, s1, f, st, np.nanmean(win[sl], axis=0) / rate))
                print(f"  {s0:5.1f}-{s1:5.1f}  {f:.3f}     {lo / rate:6.3f}     {hi / rate:6.2f}"
                      f"   {np.mean(centre[sl]):6.1f}  {st:.3e}")

    if png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
        mid = [0.5 * (r[0] + r[1]) for r in rows]
        a.plot(mid, [r[2] for r in rows], "o-", label="threshold fraction (blocks)")
        a.set_xlabel("strain")
        a.set_ylabel("fluid fraction")
        a2 = a.twinx()
        a2.plot(mid, [r[3] for r in rows], "s--", color="C3", label="stress_xy")
        a2.set_ylabel("stress_xy", color="C3")
        a.legend(loc="upper right", fontsize=8)
        y = np.arange(len(rows[0][4])) * length / len(rows[0][4])
        for r in (rows[0], rows[-1]):
            b.plot(y, r[4], label=f"strain {r[0]:.0f}-{r[1]:.0f}")
        b.set_xlabel("y (centred)")
        b.set_ylabel("local rate / applied")
        b.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(png, dpi=100)


if __name__ == "__main__":
    main()
