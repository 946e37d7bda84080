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

# The GSD written on the way gives the same S(q) (positions in single precision).
r = run(gsd, "--out", out2)
assert r.returncode == 0, r.stderr
g = json.load(open(os.path.join(out2, "summary.json")))["structure_factor"]
assert len(g["S"]) == n
assert max(abs(a - b) / b for a, b in zip(g["S"], sf["S"])) < 1e-3, "GSD round trip"

# Bad input is a one-line error with exit status 2.
r = run(os.path.join(work, "no_such.dump"), "--out", out1)
assert r.returncode == 2 and r.stderr.count("\n") == 1, (r.returncode, r.stderr)
r = run(dump, "--out", out1, "--method", "slow")
assert r.returncode == 2, r.returncode
print("analyze checks passed")
