#!/usr/bin/env bash
# Speed against error of the time step: the steady stress, pressure and energy at phi = 0.75,
# u = 2e-4, rate = 1e-3 (N = ${N:-1000}, b = 2) for dt from 0.005 to 0.1, with the wall time of each,
# against a Richardson extrapolation dt -> 0 (velocity Verlet is second order) from the two
# smallest steps. Usage: bench/particle/dt_table.sh RHEOBAND [OUTDIR]
set -euo pipefail
rheoband=$1
out=${2:-$(mktemp -d)}
for dt in 0.005 0.01 0.02 0.05 0.1; do
  "$rheoband" shear --set system.n=${N:-1000} --set system.phi=0.75 --set system.u=2e-4 \
    --set system.damping=2 --set shear.rate=1e-3 --set shear.transient_strain=2 \
    --set shear.measure_strain=8 --set integrator.dt=$dt --set output.progress=false \
    --set integrator.threads=1 --out "$out/dt_$dt" >/dev/null
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
dts = ["0.005", "0.01", "0.02", "0.05", "0.1"]
s = {dt: json.load(open(f"{out}/dt_{dt}/summary.json")) for dt in dts}
keys = ["stress_xy", "pressure", "energy_per_particle"]
# Richardson: X(0) = (4 X(h) - X(2h)) / 3 from h = 0.005 and 2h = 0.01
ext = {k: (4 * s["0.005"][k]["mean"] - s["0.01"][k]["mean"]) / 3 for k in keys}
print("| dt | wall s | ns/particle-step | " + " | ".join(f"{k} (rel. error)" for k in keys) + " |")
print("|---|---|---|" + "---|" * len(keys))
for dt in dts:
    row = [dt, f"{s[dt]['wall_seconds']:.1f}", f"{s[dt]['ns_per_particle_step']:.1f}"]
    for k in keys:
        m, e = s[dt][k]["mean"], s[dt][k]["sem"]
        row.append(f"{m:.5g} ± {e:.2g} ({(m - ext[k]) / abs(ext[k]):+.2%})")
    print("| " + " | ".join(row) + " |")
print("| extrapolated | | | " + " | ".join(f"{ext[k]:.5g}" for k in keys) + " |")
PY
