#!/usr/bin/python3
"""Plot the band profiles of `rheoband predict` (OUT/profile.h5) against y.
Usage: /usr/bin/python3 examples/continuum/plot_profile.py OUT [FIGURE.png]"""
import json
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    out = sys.argv[1]
    figure = sys.argv[2] if len(sys.argv) > 2 else f"{out}/profile.png"
    with open(f"{out}/summary.json") as f:
        summary = json.load(f)
    fig, ax = plt.subplots(figsize=(6, 4))
    with h5py.File(f"{out}/profile.h5", "r") as h5:
        for name in sorted(h5["profiles"]):
            group = h5["profiles"][name]
            rate = group.attrs["rate"]
            label = f"Gamma = {rate:g}" + ("" if group.attrs["banded"] else " (homogeneous)")
            ax.plot(group["y"][:], group["g"][:], label=label)
    ax.set_xlabel("y")
    ax.set_ylabel("local shear rate")
    ax.set_title(f"{summary['flow_curve']['model']} flow curve, L = {summary['height']:g}, "
                 f"kappa = {summary['gradient']['kappa']:g}", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(figure, dpi=120)
    print(figure)


if __name__ == "__main__":
    main()
