"""The dt-vs-error table of docs/validation.md from the runs of dt_table.sh.

Usage: /usr/bin/python3 examples/validation/dt_table.py OUTDIR
Each value is the run's mean +- block sem; "dev" is (value(dt) - value(0.01)) / combined sem,
the reference being the smallest step.
"""
import json
import math
import pathlib
import sys

out = pathlib.Path(sys.argv[1])
keys = ["stress_xy", "pressure", "energy_per_particle", "z"]
print("| phi | rate | seeds | dt | " + " | ".join(f"{k} (dev)" for k in keys) + " |")
print("|---|---|---|---|" + "---|" * len(keys))
for prefix, phi in [(p, f) for p in ["", "seeds_"] for f in ["0.70", "0.84"]]:
    runs = {}
    for dt in ["0.01", "0.02", "0.05", "0.1"]:
        f = out / f"{prefix}phi{phi}_dt{dt}" / "summary.json"
        if f.exists():
            runs[dt] = json.loads(f.read_text())["points"]
    if "0.01" not in runs:
        continue
    for k_rate, ref in enumerate(runs["0.01"]):
        for dt, points in runs.items():
            p = points[k_rate]
            cells = []
            for k in keys:
                m, s = p[k]["mean"], p[k]["sem"]
                r = ref[k]
                dev = (m - r["mean"]) / math.hypot(s, r["sem"]) if dt != "0.01" else 0.0
                cells.append(f"{m:.4g} +- {s:.2g} ({dev:+.1f})")
            seeds = len(p.get("seeds", [1]))
            print(f"| {phi} | {p['rate']:.0e} | {seeds} | {dt} | " + " | ".join(cells) + " |")
