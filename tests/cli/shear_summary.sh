#!/usr/bin/env bash
# `rheoband shear` writes summary.json with the contract's keys, each {"mean", "sem"}, and an
# H5MD file whose stress series averages to the summary's mean over the measurement window;
# a second run killed midway (SIGKILL) and restarted ends with the same summary numbers.
set -eu
rheoband=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=(shear --set system.n=300 --set shear.rate=0.01 --set shear.transient_strain=0.5
      --set shear.measure_strain=3 --set output.progress=false --set output.checkpoint_every=500)
"$rheoband" "${args[@]}" --out "$work/a" >/dev/null
/usr/bin/python3 - "$work/a" <<'PY'
import json, sys, h5py, numpy as np
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
for k in ["stress_xy", "stress_xy_virial", "pressure", "energy_per_particle", "z", "z_rep", "z_att", "mu"]:
    assert set(s[k]) == {"mean", "sem"}, k
    assert s[k]["sem"] >= 0, k
for k in ["ns_per_particle_step", "steps", "wall_seconds", "scene"]:
    assert k in s, k
with h5py.File(d + "/shear.h5") as f:
    assert tuple(f["h5md"].attrs["version"]) == (1, 1)
    # H5MD 1.1: box/boundary is a string array of length D, each "periodic" or "none"
    box = f["particles/all/box"]
    D = int(box.attrs["dimension"])
    boundary = box.attrs["boundary"]
    assert D == 2 and boundary.shape == (D,), boundary
    assert [b.decode() if isinstance(b, bytes) else b for b in boundary] == ["periodic"] * D, boundary
    strain = f["observables/strain/value"][:]
    stress = f["observables/stress_xy/value"][:]
    edges = f["particles/all/box/edges/value"][:]
    assert edges.shape[1:] == (2, 2)
    L = edges[0, 0, 0]
    # the z-contacts add up and the box tilt is the wrapped offset strain * L
    z = f["observables/z/value"][:]
    zr = f["observables/z_rep/value"][:] + f["observables/z_att/value"][:]
    assert np.allclose(z, zr, rtol=0, atol=1e-12)
    tilt = (strain * L + L / 2) % L - L / 2
    assert np.allclose(edges[:, 1, 0], tilt, atol=1e-9)
window = stress[strain > 0.5 + 1e-9]
blocks = np.array_split(window[len(window) % 10:], 10)
assert abs(np.mean([b.mean() for b in blocks]) - s["stress_xy"]["mean"]) < 1e-12 * max(1, abs(s["stress_xy"]["mean"]))
print("summary and H5MD consistent")
PY
# kill -9 midway, then restart from the checkpoint: the same numbers
"$rheoband" "${args[@]}" --out "$work/b" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do [ -e "$work/b/checkpoint.bin" ] && break; sleep 0.05; done
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
"$rheoband" "${args[@]}" --out "$work/b" >/dev/null
/usr/bin/python3 - "$work/a" "$work/b" <<'PY'
import json, sys
a, b = (json.load(open(d + "/summary.json")) for d in sys.argv[1:])
for k in ["stress_xy", "pressure", "energy_per_particle", "z", "mu"]:
    assert a[k] == b[k], (k, a[k], b[k])
print("resumed:", b["resumed"], "- identical results after kill -9")
PY
echo "2 passed, 0 failed"
