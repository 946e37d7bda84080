#!/usr/bin/env bash
# The pipeline on a tiny scene (seconds): every step runs, every file is written, and the files
# round-trip: `rheoband compare` on the written predict/ and band/ gives the pipeline's table,
# and `rheoband fit` on the written flow curve gives the same fit. The figures are a step of their
# own (`rheoband plot`) that needs python3 with matplotlib. Bad input at a step (a flow curve with
# too few rates) fails with exit 2 and leaves earlier results untouched.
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
[band]
n = 300
rates = [4e-3]
transient_strain = 0.2
measure_strain = 1.0
[continuum]
kappa = 0.5
[predict]
draws = 3
[output]
progress = false
TOML
"$rheoband" pipeline "$work/tiny.toml" --out "$work/p" >"$work/stdout"
for f in summary.json flowcurve/summary.json flowcurve/flowcurve.h5 fit/summary.json \
         fit/flow_curve.json band/summary.json band/band.h5 predict/summary.json compare/summary.json; do
  [ -s "$work/p/$f" ] || { echo "FAIL: $f missing"; exit 1; }
done
"$rheoband" compare --predict "$work/p/predict" --band "$work/p/band" --out "$work/c" >/dev/null
"$rheoband" fit "$work/p/flowcurve" --out "$work/f" >/dev/null
/usr/bin/python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
p = json.load(open(f"{w}/p/summary.json"))
c = json.load(open(f"{w}/c/summary.json"))
rows = p["comparison"]
assert len(rows) == 1 and rows[0]["rate"] == 4e-3
for key in ["predicted_fraction", "measured_fraction", "predicted_stress", "measured_stress",
            "predicted_width", "measured_width"]:
    assert set(rows[0][key]) == {"mean", "sem"}, key
    assert rows[0][key] == c["comparison"][0][key], key
# the measured stress is the large run's stress
b = json.load(open(f"{w}/p/band/summary.json"))
assert rows[0]["measured_stress"] == b["points"][0]["stress_xy"]
f1 = json.load(open(f"{w}/p/fit/summary.json"))
f2 = json.load(open(f"{w}/f/summary.json"))
assert [m["parameters"] for m in f1["models"]] == [m["parameters"] for m in f2["models"]]
assert p["kappa"] == 0.5
# the per-window threshold series and the per-window centred profiles behind it
import h5py
pt = b["points"][0]
series = pt["band_threshold"]["window_series"]
assert len(series) == pt["band"]["windows"] == pt["band_threshold"]["windows"] >= 1
assert all(0.0 <= s["fraction_high"] <= 1.0 and s["rate_low"] <= s["rate_high"] for s in series)
with h5py.File(f"{w}/p/band/band.h5") as h:
    g = h["rate_00"]
    assert g["centred_window_local_rate"].shape == (len(series), g["y"].shape[0])
    assert list(g["window_strain_end"][:]) == [s["strain_end"] for s in series]
# band densities: per-window plateau densities whose mean is the point's, inside [0, 1.2]
d = pt["band_density"]
assert len(d["window_series"]) == pt["band"]["windows"]
low = [x["phi_low"] for x in d["window_series"]]
high = [x["phi_high"] for x in d["window_series"]]
assert abs(d["phi_low"]["mean"] - sum(low) / len(low)) <= 1e-12 and abs(d["phi_high"]["mean"] - sum(high) / len(high)) <= 1e-12
assert all(0.0 < v < 1.2 for v in low + high)
row = rows[0]
assert row["predicted_phi_low"] == {"mean": None, "sem": None}  # the one-field prediction has none
for key in ["within_2se", "seeds_to_resolve_0.05", "measured_phi_low", "measured_phi_high", "measured_fraction_threshold_banded"]:
    assert key in row, key
print("pipeline files round-trip")
PY
# the figures: drawn by the pipeline; `rheoband plot` without python3 or without matplotlib says
# so in one line (exit 3) and leaves the results as they were; the pipeline then still exits 0
for f in flow_curve.png band_profiles.png fraction_vs_rate.png; do
  [ -s "$work/p/$f" ] || { echo "FAIL: figure $f missing"; exit 1; }
done
results() { (cd "$work/p" && find . -type f ! -name '*.png' | sort | xargs md5sum); }
before=$(results)
printf '#!/bin/sh\nexit 1\n' >"$work/no_matplotlib"
chmod +x "$work/no_matplotlib"
set +e
RHEOBAND_PYTHON=/nonexistent/python3 "$rheoband" plot "$work/p" >/dev/null 2>"$work/err1"
s1=$?
RHEOBAND_PYTHON="$work/no_matplotlib" "$rheoband" plot "$work/p" >/dev/null 2>"$work/err2"
s2=$?
"$rheoband" plot "$work/p/fit" >/dev/null 2>"$work/err3"
s3=$?
after=$(results)
RHEOBAND_PYTHON=/nonexistent/python3 "$rheoband" pipeline "$work/tiny.toml" --out "$work/p" >/dev/null 2>"$work/err4"
s4=$?
set -e
[ "$s1" -eq 3 ] && [ "$(wc -l <"$work/err1")" -eq 1 ] && grep -q "no figures: /nonexistent/python3 is missing" "$work/err1" ||
  { echo "FAIL: plot without python3 exited $s1"; cat "$work/err1"; exit 1; }
[ "$s2" -eq 3 ] && [ "$(wc -l <"$work/err2")" -eq 1 ] && grep -q "has no matplotlib or h5py" "$work/err2" ||
  { echo "FAIL: plot without matplotlib exited $s2"; cat "$work/err2"; exit 1; }
[ "$s3" -eq 2 ] && [ "$(wc -l <"$work/err3")" -eq 1 ] && grep -q "is not the output folder of" "$work/err3" ||
  { echo "FAIL: plot of a fit folder exited $s3"; cat "$work/err3"; exit 1; }
[ "$after" = "$before" ] || { echo "FAIL: plot changed the results"; exit 1; }
[ "$s4" -eq 0 ] && [ "$(grep -c "no figures" "$work/err4")" -eq 1 ] && [ -s "$work/p/summary.json" ] ||
  { echo "FAIL: pipeline without python3 exited $s4"; cat "$work/err4"; exit 1; }
# too few rates for the fit: exit 2, the earlier fit untouched
before=$(md5sum "$work/p/fit/summary.json")
printf '{"points": [{"rate": 1e-3, "stress_xy": {"mean": 1e-3, "sem": 1e-4}}]}\n' >"$work/few.json"
mkdir -p "$work/few" && mv "$work/few.json" "$work/few/summary.json"
set +e
"$rheoband" fit "$work/few" --out "$work/p/fit" 2>"$work/err"
status=$?
set -e
[ "$status" -eq 2 ] || { echo "FAIL: fit with one rate exited $status"; cat "$work/err"; exit 1; }
[ "$(md5sum "$work/p/fit/summary.json")" = "$before" ] || { echo "FAIL: earlier fit overwritten"; exit 1; }
# two seeds per rate (band.seeds): the points come seed by seed, the first seed's run is the one
# a single-seed run makes, band.h5 has a group per run, and compare averages each rate's seeds
"$rheoband" band "$work/tiny.toml" --set band.seeds=2 --set "band.rates=[4e-3, 8e-3]" \
  --out "$work/b2" >/dev/null 2>&1
"$rheoband" compare --predict "$work/p/predict" --band "$work/b2" --out "$work/c2" >/dev/null
/usr/bin/python3 - "$work" <<'PY'
import json, sys
import h5py
w = sys.argv[1]
one = json.load(open(f"{w}/p/band/summary.json"))["points"][0]
two = json.load(open(f"{w}/b2/summary.json"))
assert two["seeds_per_rate"] == 2
assert [(q["rate"], q["seed"]) for q in two["points"]] == [(4e-3, 1), (8e-3, 1), (4e-3, 2), (8e-3, 2)]
assert two["points"][0]["stress_xy"] == one["stress_xy"]  # seed 1 at 4e-3: the same run
assert two["points"][2]["stress_xy"] != one["stress_xy"]  # seed 2: another start
with h5py.File(f"{w}/b2/band.h5") as h:
    assert [h[f"rate_{k:02d}"]["rate"][0] for k in range(4)] == [4e-3, 8e-3, 4e-3, 8e-3]
rows = json.load(open(f"{w}/c2/summary.json"))["comparison"]
assert len(rows) == 1 and rows[0]["rate"] == 4e-3 and rows[0]["seeds"] == 2  # predicted: 4e-3
s = [two["points"][k]["stress_xy"]["mean"] for k in (0, 2)]
assert abs(rows[0]["measured_stress"]["mean"] - 0.5 * (s[0] + s[1])) <= 1e-15 * abs(s[0])
print("band seeds round-trip")
PY
echo "4 passed, 0 failed"
