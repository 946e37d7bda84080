#!/usr/bin/env bash
# The pipeline with a measured surface (scene key surface.phis, seconds): it runs the surface,
# predicts on it with the automatic model choice, and its prediction rows are those of
# `rheoband predict` on the surface.json it wrote, with the same height, rates and kappa (the
# in-memory path against the file path). Its summary counts the surface's CPU time.
set -eu
rheoband=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/tiny.toml" <<'TOML'
[system]
n = 120
phi = 0.72
u = 0.05
damping = 0.5
relax_steps = 200
[integrator]
dt = 0.05
[shear]
rates = [2e-3, 4e-3, 8e-3, 1.6e-2, 3.2e-2, 6.4e-2]
transient_strain = 0.2
measure_strain = 0.6
[surface]
phis = [0.70, 0.74]
[band]
n = 300
rates = [4e-3]
transient_strain = 0.2
measure_strain = 1.0
[continuum]
kappa = 0.5
bootstrap_samples = 4
[predict]
draws = 3
[output]
progress = false
TOML
"$rheoband" pipeline "$work/tiny.toml" --out "$work/p" >"$work/stdout" 2>"$work/stderr"
for f in surface/surface.json surface/summary.json predict/summary.json compare/summary.json; do
  [ -s "$work/p/$f" ] || { echo "FAIL: $f missing"; exit 1; }
done
height=$(/usr/bin/python3 -c "import json;print(repr(json.load(open('$work/p/summary.json'))['height']))")
cat >"$work/predict.toml" <<TOML
[continuum]
height = $height
rates = [4e-3]
kappa = 0.5
phi = 0.72
bootstrap_samples = 4
[continuum.flow_curve]
model = "surface"
file = "$work/p/surface/surface.json"
TOML
"$rheoband" predict "$work/predict.toml" --out "$work/q" >/dev/null 2>&1
/usr/bin/python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
p = json.load(open(f"{w}/p/predict/summary.json"))["predictions"]
q = json.load(open(f"{w}/q/summary.json"))["predictions"]
assert len(p) == len(q) == 1
for key in ["fraction_high", "selected_stress", "phi_low", "phi_high", "interface_width"]:
    assert p[0][key]["mean"] == q[0][key], (key, p[0][key], q[0][key])
for key in ["model", "model_reason", "selected_pressure", "banded"]:
    assert p[0][key] == q[0][key], (key, p[0][key], q[0][key])
s = json.load(open(f"{w}/p/summary.json"))
surface = json.load(open(f"{w}/p/surface/summary.json"))
assert s["cpu_seconds"]["surface"] == surface["cpu_seconds"] > 0
assert s["cpu_seconds"]["ratio"] == (s["cpu_seconds"]["flow_curve"] + s["cpu_seconds"]["surface"]) / s["cpu_seconds"]["large_runs"]
row = json.load(open(f"{w}/p/compare/summary.json"))["comparison"][0]
assert row["predicted_phi_low"]["mean"] == q[0]["phi_low"]
PY
echo "pipeline with a surface: prediction rows equal predict on its surface.json"
