#!/usr/bin/python3
"""Independent analysis of an exported LAMMPS run, against `rheoband import lammps`.

Usage: lammps_import_peer.py EXPORT_DIR IMPORT_SUMMARY

Recomputes from the run's own files (series_00.dat, frames_00.lammpstrj) what the import reports:
the block means and errors of every series over the measurement window (samples after the
transient, the first samples dropped to fill equal blocks), the MSER-5 start of the stationary
window, and the velocity and density profiles of the dumped frames in one strain window (the
scene must set band.window_strain beyond the measured strain). Exits 1 on the first mismatch."""
import json
import math
import sys
import tomllib

export_dir, summary_path = sys.argv[1], sys.argv[2]
plan = json.load(open(f"{export_dir}/rheoband_export.json"))
summary = json.load(open(summary_path))
scene = tomllib.loads(plan["scene"])
stage = plan["stages"][0]
names = ["stress_xy", "stress_xy_virial", "stress_xx", "stress_yy", "pressure", "pressure_virial",
         "energy_per_particle", "z", "z_rep", "z_att", "granular_temperature"]
blocks = scene.get("shear", {}).get("blocks", 10)
failures = []


def close(a, b, what, tol=1e-12):
    if not math.isclose(a, b, rel_tol=tol, abs_tol=tol):
        failures.append(f"{what}: import {b!r}, peer {a!r}")


def block_average(series, blocks):
    per = len(series) // blocks
    start = len(series) - per * blocks
    means = [sum(series[start + b * per:start + (b + 1) * per]) / per for b in range(blocks)]
    mean = sum(means) / blocks
    var = sum((m - mean) ** 2 for m in means) / (blocks - 1)
    return mean, math.sqrt(var / blocks)


# --- the series: LAMMPS also samples step 0, which the engine never does
rows = []
for line in open(f"{export_dir}/{stage['series_file']}"):
    if line.startswith("#") or not line.strip():
        continue
    values = line.split()
    if int(values[0]) > 0:
        rows.append([int(values[0])] + [float(v) for v in values[1:]])
window = [r for r in rows if r[0] > stage["transient_steps"]]
for k, name in enumerate(names):
    mean, sem = block_average([r[k + 1] for r in window], blocks)
    close(mean, summary[name]["mean"], f"{name} mean")
    close(sem, summary[name]["sem"], f"{name} sem")
close(len(window), summary["samples"], "samples")

# --- MSER-5 on stress_xy over the whole stage, never before the measurement window
stress = [r[1] for r in rows]
batches = [sum(stress[5 * b:5 * b + 5]) / 5 for b in range(len(stress) // 5)]
best, best_start = math.inf, 0
for d in range(0, len(batches) - 1):
    if d > len(batches) // 2:
        break
    tail = batches[d:]
    m = sum(tail) / len(tail)
    mser = sum((x - m) ** 2 for x in tail) / len(tail) ** 2
    if mser < best:
        best, best_start = mser, d
earliest = len(rows) - len(window)
start = max(earliest, 5 * best_start)
dt, rate = plan["dt"], stage["rate"]
close(rows[start][0] * dt * rate, summary["steady"]["steady_start_strain"], "steady_start_strain", 1e-9)
mean, sem = block_average(stress[start:], blocks)
close(mean, summary["steady"]["stress_xy"]["mean"], "steady stress_xy mean")

# --- profiles from the frames of the measurement window (one strain window)
length = plan["length"]
bins = scene.get("band", {}).get("bins", max(10, int(length / 2.0)))
count, sum_vx = [0.0] * bins, [0.0] * bins
frames = 0
with open(f"{export_dir}/{stage['dump_file']}") as f:
    lines = f.read().split("\n")
i = 0
while i < len(lines):
    if not lines[i].startswith("ITEM: TIMESTEP"):
        i += 1
        continue
    step = int(lines[i + 1])
    atoms = int(lines[i + 3])
    ylo = float(lines[i + 6].split()[0])
    header = lines[i + 8].split()[2:]
    col = {name: c for c, name in enumerate(header)}
    body = lines[i + 9:i + 9 + atoms]
    i += 9 + atoms
    if step <= stage["transient_steps"]:
        continue
    frames += 1
    for row in body:
        v = row.split()
        y = float(v[col["y"]]) - ylo
        periods = math.floor(y / length)  # atoms outside the cell until LAMMPS remaps them
        y -= periods * length
        vx = float(v[col["vx"]]) - periods * rate * length
        b = min(int(y * bins / length), bins - 1)
        count[b] += 1
        sum_vx[b] += vx
point = summary["points"][0]
close(1, point["profiles"]["windows"], "profile windows")
bin_area = length * length / bins
for b in range(bins):
    close(count[b] / (frames * bin_area), point["profiles"]["density"][b], f"density bin {b}")
    if count[b] > 0:
        close(sum_vx[b] / count[b], point["profiles"]["vx"][b], f"vx bin {b}")

if failures:
    print("\n".join(failures[:20]))
    sys.exit(1)
print(f"peer: {len(window)} samples, {frames} frames, {bins} bins agree with the import")
