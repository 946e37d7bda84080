#!/usr/bin/python3
"""ctest: `rheoband analyze` on the LAMMPS fixture and on its GSD conversion.
Usage: check_analyze.py RHEOBAND FIXTURE_DIR WORK_DIR"""
import json
import math
import os
import subprocess
import sys

exe, fixtures, work = sys.argv[1:4]
dump = os.path.join(fixtures, "lammps_shear.dump")
out1, out2 = os.path.join(work, "analyze_dump"), os.path.join(work, "analyze_gsd")
gsd = os.path.join(work, "analyze_fixture.gsd")


def run(*args):
    return subprocess.run([exe, "analyze", *args], capture_output=True, text=True)


r = run(dump, "--out", out1, "--rate", "1e-3", "--bins", "12", "--gsd", gsd)
assert r.returncode == 0, r.stderr
s = json.load(open(os.path.join(out1, "summary.json")))
sf = s["structure_factor"]
n = len(sf["q"])
assert n > 10 and all(len(sf[k]) == n for k in ("S", "S00", "S11", "S01")), "S(q) arrays"
for a, b, c, d in zip(sf["S"], sf["S00"], sf["S11"], sf["S01"]):
    assert abs(a - (0.5 * (b + c) + d)) <= 1e-10 * (1 + a), "partial identity"
lo, hi = sf["peak_window"]
window = [(q, v) for q, v in zip(sf["q"], sf["S"]) if lo <= q <= hi]
assert (sf["peak_q"], sf["peak_S"]) == max(window, key=lambda t: t[1]), "peak is the window maximum"
assert s["n"] == 400 and s["frames"] == 1
rate = s["profiles"]["local_rate"]
assert len(rate) == 12
# the local rates integrate to the imposed rate (the Lees-Edwards jump closes the profile)
assert abs(sum(rate) / len(rate) - 1e-3) < 1e-12, "mean local rate"
assert isinstance(s["bands"], dict) and "fraction_high" in s["bands"]
# analyze.h5 holds the same arrays
import h5py
with h5py.File(os.path.join(out1, "analyze.h5"), "r") as h5:
    assert list(h5["structure_factor/S"][:]) == sf["S"], "analyze.h5 S"
    assert len(h5["profiles/local_rate"][:]) == 12
    assert len(h5["bands/centre"][:]) == 1

# The GSD written on the way gives the same S(q) (positions in single precision).
r = run(gsd, "--out", out2)
assert r.returncode == 0, r.stderr
g = json.load(open(os.path.join(out2, "summary.json")))["structure_factor"]
assert len(g["S"]) == n
assert max(abs(a - b) / b for a, b in zip(g["S"], sf["S"])) < 1e-3, "GSD round trip"

# An independent S(q): numpy, its own dump parsing and reciprocal lattice (from the inverse of
# the LAMMPS cell matrix), the full plane of wave vectors, bins centred on multiples of 2 pi / L.
import numpy
lines = open(dump).read().split("\n")
lo_x, hi_x, xy = map(float, lines[5].split())
lo_y, hi_y, _ = map(float, lines[6].split())
lo_x -= min(0.0, xy)
hi_x -= max(0.0, xy)
L = hi_x - lo_x
atoms = numpy.array([list(map(float, l.split())) for l in lines[9:9 + 400]])
r = atoms[:, 2:4] - [lo_x, lo_y]
species = atoms[:, 1].astype(int) - 1
cell = numpy.array([[L, xy], [0.0, L]])  # columns a1, a2
recip = 2 * numpy.pi * numpy.linalg.inv(cell)  # rows b1, b2
qmax, width = 10.0, 2 * numpy.pi / L
span = int(2 * qmax * L / (2 * numpy.pi)) + 2
hk = numpy.array([(h, k) for h in range(-span, span + 1) for k in range(-span, span + 1)], float)
q = hk @ recip
mag = numpy.hypot(q[:, 0], q[:, 1])
keep = (mag > 0) & (mag <= qmax)
q, mag = q[keep], mag[keep]
phase = numpy.exp(-1j * (q @ r.T))
rho0 = phase[:, species == 0].sum(axis=1)
rho1 = phase[:, species == 1].sum(axis=1)
S = numpy.abs(rho0 + rho1) ** 2 / len(r)
S00 = 2 * numpy.abs(rho0) ** 2 / len(r)
bins = numpy.floor(mag / width + 0.5).astype(int)
ref_q, ref_S, ref_S00 = [], [], []
for b in sorted(set(bins)):
    sel = bins == b
    ref_q.append(mag[sel].mean())
    ref_S.append(S[sel].mean())
    ref_S00.append(S00[sel].mean())
out3 = os.path.join(work, "analyze_direct")
res = run(dump, "--out", out3, "--method", "direct")
assert res.returncode == 0, res.stderr
d = json.load(open(os.path.join(out3, "summary.json")))["structure_factor"]
assert len(d["q"]) == len(ref_q), (len(d["q"]), len(ref_q))
for a, b in zip(d["q"], ref_q):
    assert abs(a - b) < 1e-9, ("q", a, b)
for a, b in zip(d["S"], ref_S):
    assert abs(a - b) < 1e-9 * (1 + b), ("S direct", a, b)
for a, b in zip(d["S00"], ref_S00):
    assert abs(a - b) < 1e-9 * (1 + b), ("S00 direct", a, b)
worst = max(abs(a - b) / b for a, b in zip(sf["S"], ref_S))
assert worst < 1e-3, ("S fft", worst)

# Bad input is a one-line error with exit status 2.
r = run(os.path.join(work, "no_such.dump"), "--out", out1)
assert r.returncode == 2 and r.stderr.count("\n") == 1, (r.returncode, r.stderr)
r = run(dump, "--out", out1, "--method", "slow")
assert r.returncode == 2, r.returncode
print("analyze checks passed; FFT vs numpy reference: max relative error %.2e" % worst)
