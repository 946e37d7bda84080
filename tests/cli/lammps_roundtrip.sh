#!/usr/bin/env bash
# `rheoband export lammps` writes an input that stock LAMMPS runs unchanged, serially and under
# mpirun -n 2; `rheoband import lammps` reads the run back into the numbers an independent
# analysis of the run's own files gives (lammps_import_peer.py); scenes the export cannot
# express and folders without a finished run are one-line errors with exit status 2.
# Usage: lammps_roundtrip.sh RHEOBAND LMP MPIRUN PEER
set -eu
rheoband=$1 lmp=$2 mpirun=$3 peer=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1

expect_error() {  # expect_error WORD... -- command: exit status 2 and one line naming each WORD
  local words=()
  while [ "$1" != "--" ]; do words+=("$1"); shift; done
  shift
  set +e
  "$@" >"$work/out" 2>"$work/err"
  local status=$?
  set -e
  if [ $status -ne 2 ]; then echo "expected exit 2, got $status: $*"; cat "$work/err"; exit 1; fi
  if [ "$(wc -l <"$work/err")" -ne 1 ]; then echo "expected one line: $*"; cat "$work/err"; exit 1; fi
  for w in "${words[@]}"; do
    grep -q -- "$w" "$work/err" || { echo "error lacks '$w': $(cat "$work/err")"; exit 1; }
  done
}

scene=(--set system.n=200 --set system.phi=0.8 --set system.u=0.05 --set system.damping=2
       --set integrator.dt=0.05 --set shear.rate=0.02 --set shear.transient_strain=0.5
       --set shear.measure_strain=1.5 --set shear.sample_every=5 --set band.window_strain=1000
       --set output.progress=false)
"$rheoband" export lammps "${scene[@]}" --out "$work/export" >/dev/null
for f in in.lammps data.lammps potential.table rheoband_export.json; do
  [ -s "$work/export/$f" ] || { echo "export lacks $f"; exit 1; }
done
cp -r "$work/export" "$work/export_mpi"

# LAMMPS's own interpolation of the written table (pair_write) against eq. (1), 400 separations
# per pair of sizes from 0.1 d_ij to the cutoff, those within 0.1 u d_ij of the kink at 1 + u
# left out
cat >"$work/export/pair_write.in" <<'LMP'
units lj
dimension 2
atom_style sphere
region cell block 0 10 0 10 -0.5 0.5
create_box 2 cell
pair_style table linear 65536
pair_coeff 1 1 potential.table D_0_0
pair_coeff 1 2 potential.table D_0_1
pair_coeff 2 2 potential.table D_1_1
pair_write 1 1 400 r 0.1 1.1 pw_11.txt T
pair_write 1 2 400 r 0.12 1.32 pw_12.txt T
pair_write 2 2 400 r 0.14 1.54 pw_22.txt T
LMP
(cd "$work/export" && "$lmp" -in pair_write.in -log none -screen none)
/usr/bin/python3 - "$work/export" <<'PY'
import sys
u, worst = 0.05, 0.0
for name, d in (("11", 1.0), ("12", 1.2), ("22", 1.4)):
    rows = [l.split() for l in open(f"{sys.argv[1]}/pw_{name}.txt") if l[:1].isdigit() and len(l.split()) == 4]
    assert len(rows) == 400, len(rows)
    for _, r, e, f in rows:
        x = float(r) / d
        if abs(x - (1 + u)) < 0.1 * u:
            continue
        force = 2 * (1 - x) / d if x < 1 + u else -2 * (1 + 2 * u - x) / d
        energy = (1 - x) ** 2 - 2 * u * u if x < 1 + u else -(1 + 2 * u - x) ** 2
        worst = max(worst, abs(float(f) - force), abs(float(e) - energy))
assert worst < 1e-6, f"LAMMPS's table force or energy is {worst} off eq. (1)"
print(f"pair_write: largest deviation from eq. (1) {worst:.2g}")
PY
rm "$work"/export/pw_*.txt "$work/export/pair_write.in"

expect_error "import lammps" "series_00.dat" "lmp -in" -- "$rheoband" import lammps "$work/export" --out "$work/none"
(cd "$work/export" && "$lmp" -in in.lammps >/dev/null)
(cd "$work/export_mpi" && "$mpirun" -n 2 "$lmp" -in in.lammps >/dev/null)
grep -q "on 2 procs" "$work/export_mpi/log.lammps" || { echo "mpirun -n 2 did not run on 2 processes"; exit 1; }

"$rheoband" import lammps "$work/export" --out "$work/import" >/dev/null
"$rheoband" import lammps "$work/export_mpi" --out "$work/import_mpi" >/dev/null
/usr/bin/python3 "$peer" "$work/export" "$work/import/summary.json"
/usr/bin/python3 "$peer" "$work/export_mpi" "$work/import_mpi/summary.json"

# compare takes the imported run like one of `band`: a row at its rate with its stress
cat >"$work/predict.toml" <<'TOML'
[continuum]
height = 10.0
rates = [0.02]
kappa = 1e-2
[continuum.flow_curve]
model = "cubic"
sigma_star = 1.0
a = 1.0
delta = 1.0
g_m = 2.0
TOML
"$rheoband" predict "$work/predict.toml" --out "$work/predict" >/dev/null 2>&1
"$rheoband" compare --predict "$work/predict" --band "$work/import" --out "$work/compare" >/dev/null
/usr/bin/python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
rows = json.load(open(f"{w}/compare/summary.json"))["comparison"]
imported = json.load(open(f"{w}/import/summary.json"))
assert len(rows) == 1 and rows[0]["rate"] == 0.02, rows
assert rows[0]["measured_stress"]["mean"] == imported["points"][0]["stress_xy"]["mean"], rows[0]["measured_stress"]
PY

# the same scene and seed: the same export, byte for byte
"$rheoband" export lammps "${scene[@]}" --out "$work/again" >/dev/null
for f in in.lammps data.lammps potential.table rheoband_export.json; do
  cmp -s "$work/export_mpi/$f" "$work/again/$f" || { echo "export of the same scene differs in $f"; exit 1; }
done

# a run cut short is refused, naming the file and the step reached
head -n 40 "$work/export/series_00.dat" >"$work/short" && mv "$work/short" "$work/export/series_00.dat"
expect_error "series_00.dat" "incomplete" -- "$rheoband" import lammps "$work/export" --out "$work/cut"
expect_error "shear.rates" -- "$rheoband" export lammps --set "shear.rates=[0.01,0.02]" --out "$work/x"
expect_error "band.seeds" -- "$rheoband" export lammps --set band.seeds=2 --out "$work/x"
expect_error "flowcurve.seeds" -- "$rheoband" export lammps --set flowcurve.seeds=2 --out "$work/x"
expect_error "surface.phis" -- "$rheoband" export lammps --set "surface.phis=[0.7,0.8]" --out "$work/x"
expect_error "observables.structure_factor" -- "$rheoband" export lammps --set observables.structure_factor=true --out "$work/x"
expect_error "rheoband_export.json" -- "$rheoband" import lammps "$work" --out "$work/x"
echo "lammps round trip: ok"
