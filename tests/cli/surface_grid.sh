#!/usr/bin/env bash
# `rheoband surface` on a tiny grid (2 volume fractions x 2 rates, N = 100, short strains):
# surface.json has the documented shape and keys, and every grid point equals, bit for bit, an
# independent `rheoband shear` run at that phi, rate and seed (its stationary window: stress_xy,
# and the pressure as -stress_yy, the normal stress along y with its kinetic part). With two
# seeds per point, each point is the combineSeeds mean of two independent shear runs.
set -eu
rheoband=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
common=(--set system.n=100 --set system.u=0.05 --set system.damping=0.5 --set system.relax_steps=200
        --set integrator.dt=0.05 --set shear.transient_strain=0.2 --set shear.measure_strain=0.6
        --set output.progress=false --set system.seed=5)
"$rheoband" surface "${common[@]}" --set 'surface.phis=[0.70, 0.74]' --set 'shear.rates=[1e-2, 3e-2]' \
  --set flowcurve.parallel=2 --out "$work/s" >/dev/null 2>&1
"$rheoband" surface "${common[@]}" --set 'surface.phis=[0.70, 0.74]' --set 'shear.rates=[1e-2, 3e-2]' \
  --set flowcurve.seeds=2 --out "$work/s2" >/dev/null 2>&1
# the independent single runs: seed 5 + k for run k = (i * 2 + j) * seeds + r
for i in 0 1; do
  phi=$([ "$i" = 0 ] && echo 0.70 || echo 0.74)
  for j in 0 1; do
    rate=$([ "$j" = 0 ] && echo 1e-2 || echo 3e-2)
    "$rheoband" shear "${common[@]}" --set system.phi=$phi --set shear.rate=$rate \
      --set system.seed=$((5 + i * 2 + j)) --set integrator.threads=1 --out "$work/one_${i}_${j}" >/dev/null
    for r in 0 1; do
      "$rheoband" shear "${common[@]}" --set system.phi=$phi --set shear.rate=$rate \
        --set system.seed=$((5 + (i * 2 + j) * 2 + r)) --out "$work/two_${i}_${j}_${r}" >/dev/null
    done
  done
done
/usr/bin/python3 - "$work" <<'PY'
import json, math, sys
w = sys.argv[1]
s = json.load(open(f"{w}/s/surface.json"))
assert list(s) == ["phi", "rate", "stress_xy", "pressure", "stress_xy_sem", "pressure_sem", "scene"], list(s)
assert s["phi"] == [0.70, 0.74] and s["rate"] == [1e-2, 3e-2]
for key in ["stress_xy", "pressure", "stress_xy_sem", "pressure_sem"]:
    assert len(s[key]) == 2 and all(len(row) == 2 for row in s[key]), key
summary = json.load(open(f"{w}/s/summary.json"))
assert summary["command"] == "surface" and len(summary["points"]) == 4
for i in range(2):
    for j in range(2):
        one = json.load(open(f"{w}/one_{i}_{j}/summary.json"))["steady"]
        assert s["stress_xy"][i][j] == one["stress_xy"]["mean"], (i, j)
        assert s["stress_xy_sem"][i][j] == one["stress_xy"]["sem"], (i, j)
        assert s["pressure"][i][j] == -one["stress_yy"]["mean"], (i, j)
        assert s["pressure_sem"][i][j] == one["stress_yy"]["sem"], (i, j)
        # the sign: compressive positive like the summary's pressure, -(stress_xx + stress_yy) / 2
        full = json.load(open(f"{w}/one_{i}_{j}/summary.json"))
        p = -(full["stress_xx"]["mean"] + full["stress_yy"]["mean"]) / 2
        assert abs(full["pressure"]["mean"] - p) <= 1e-12 * abs(p), (i, j)
        point = summary["points"][i * 2 + j]
        assert point["phi"] == s["phi"][i] and point["rate"] == s["rate"][j] and point["seed"] == 5 + i * 2 + j
print("surface points equal their single shear runs")

def combine(values):  # combineSeeds: the seeds' mean, the larger of scatter and run errors
    n = len(values)
    m = 0.0
    for v in values: m += v["mean"]
    m /= n
    var = 0.0
    for v in values: var += (v["mean"] - m) ** 2
    var /= max(1.0, n - 1.0)
    sem2 = 0.0
    for v in values: sem2 += v["sem"] ** 2
    return m, max(math.sqrt(var / n), math.sqrt(sem2) / n)

s2 = json.load(open(f"{w}/s2/surface.json"))
for i in range(2):
    for j in range(2):
        runs = [json.load(open(f"{w}/two_{i}_{j}_{r}/summary.json"))["steady"] for r in range(2)]
        m, e = combine([r["stress_xy"] for r in runs])
        assert (s2["stress_xy"][i][j], s2["stress_xy_sem"][i][j]) == (m, e), (i, j)
        m, e = combine([r["stress_yy"] for r in runs])
        assert (s2["pressure"][i][j], s2["pressure_sem"][i][j]) == (-m, e), (i, j)
print("two seeds per point combine the two single runs")
PY
echo "2 passed, 0 failed"
