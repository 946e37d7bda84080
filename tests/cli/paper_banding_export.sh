#!/usr/bin/env bash
# examples/paper_banding.toml exports as docs/scaling.md says: 13 stages of the ramp 1e-4 -> 1e-6
# -> 1e-4, 400 / rate steps each, 2.2e13 particle-steps in all. A short form of it (N = 500, a
# strain of 2e-4 per rate) runs through LAMMPS and reads back with one point per stage at the
# ramp's rates.
# Usage: paper_banding_export.sh RHEOBAND LMP SCENE
set -eu
rheoband=$1 lmp=$2 scene=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$rheoband" export lammps "$scene" --out "$work/full" >/dev/null
"$rheoband" export lammps "$scene" --set system.n=500 --set ramp.strain_per_rate=2e-4 --out "$work/short" >/dev/null
(cd "$work/short" && "$lmp" -in in.lammps >/dev/null)
"$rheoband" import lammps "$work/short" --out "$work/imported" >/dev/null
/usr/bin/python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
rates = [1e-4, 5e-5, 2e-5, 1e-5, 5e-6, 2e-6, 1e-6, 2e-6, 5e-6, 1e-5, 2e-5, 5e-5, 1e-4]
full = json.load(open(f"{work}/full/rheoband_export.json"))
assert full["n"] == 20000, full["n"]
stages = full["stages"]
assert [s["rate"] for s in stages] == rates, [s["rate"] for s in stages]
for s in stages:
    assert s["transient_steps"] == 0 and s["measure_steps"] == round(20 / (0.05 * s["rate"])), s
steps = sum(s["measure_steps"] for s in stages)
assert steps == 400 * round(sum(1 / r for r in rates)), steps
assert abs(steps * 20000 / 2.208e13 - 1) < 1e-3, steps * 20000
with open(f"{work}/full/in.lammps") as f:
    text = f.read()
lines = text.splitlines()
assert sum(l.startswith("fix shear all deform 1 xy erate") for l in lines) == 13
assert sum(l.startswith("run ") for l in lines) == 13  # no transient runs in a ramp
imported = json.load(open(f"{work}/imported/summary.json"))
assert [p["rate"] for p in imported["points"]] == rates, [p["rate"] for p in imported["points"]]
assert imported["ramp"] is True and imported["n"] == 500
for p in imported["points"]:
    assert p["stress_xy"]["mean"] is not None and p["profiles"]["windows"] >= 1, p["rate"]
print(f"paper banding: {len(stages)} stages, {steps} steps, {steps * 20000:.4g} particle-steps")
PY
