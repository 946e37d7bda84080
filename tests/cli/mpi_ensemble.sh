#!/usr/bin/env bash
# `mpirun -n K rheoband flowcurve|surface` writes the single process's files, bit for bit: every
# dataset and attribute of the HDF5 files with the same bits (the files' bytes differ between any
# two runs by HDF5's object modification times), and the same summaries once the timings
# (wall_seconds, cpu_seconds, ns_per_particle_step) and the MPI record (mpi_ranks, run_ranks,
# rank) are set aside. K = 2, and K = 3 oversubscribed on fewer cores. Other commands under mpirun -n 2 are a
# one-line error (exit 2).
# Usage: mpi_ensemble.sh RHEOBAND MPIRUN
set -eu
rheoband=$1 mpirun=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMP_NUM_THREADS=1

flow=(flowcurve --set system.n=150 --set system.u=0.05 --set system.damping=0.5 --set integrator.dt=0.05
      --set "shear.rates=[0.01,0.02,0.05]" --set flowcurve.seeds=2 --set shear.transient_strain=0.2
      --set shear.measure_strain=0.4 --set flowcurve.parallel=2 --set output.progress=false)
surf=(surface --set system.n=150 --set system.u=0.05 --set system.damping=0.5 --set integrator.dt=0.05
      --set "shear.rates=[0.02,0.05]" --set "surface.phis=[0.7,0.75]" --set shear.transient_strain=0.2
      --set shear.measure_strain=0.4 --set flowcurve.parallel=1 --set output.progress=false)
for c in flow surf; do
  declare -n args=$c
  "$rheoband" "${args[@]}" --out "$work/$c/serial" >/dev/null 2>&1
  "$mpirun" -n 2 "$rheoband" "${args[@]}" --out "$work/$c/n2" >/dev/null 2>&1
  "$mpirun" -n 3 "$rheoband" "${args[@]}" --out "$work/$c/n3" >/dev/null 2>&1
done

/usr/bin/python3 - "$work" <<'PY'
import json, os, sys
import h5py, numpy as np
work = sys.argv[1]
timing = {"wall_seconds", "cpu_seconds", "ns_per_particle_step"}
record = {"mpi_ranks", "run_ranks", "rank"}
def strip(j):
    if isinstance(j, dict):
        return {k: strip(v) for k, v in j.items() if k not in timing | record}
    if isinstance(j, list):
        return [strip(v) for v in j]
    return j
def h5_content(path):  # every dataset and attribute, as raw bytes
    out = {}
    def visit(name, obj):
        for k, v in obj.attrs.items():
            out[f"{name}@{k}"] = np.asarray(v).tobytes()
        if isinstance(obj, h5py.Dataset):
            out[name] = np.asarray(obj[()]).tobytes()
    with h5py.File(path) as f:
        for k, v in f.attrs.items():
            out[f"@{k}"] = np.asarray(v).tobytes()
        f.visititems(visit)
    return out
bad = []
for c, expected_runs in (("flow", 6), ("surf", 4)):
    serial = f"{work}/{c}/serial"
    files = sorted(os.path.relpath(os.path.join(d, f), serial)
                   for d, _, fs in os.walk(serial) for f in fs if not f.startswith("."))
    runs = [f for f in files if f.endswith("summary.json") and "/" in f]
    assert len(runs) == expected_runs, runs
    for k in (2, 3):
        other = f"{work}/{c}/n{k}"
        top = json.load(open(f"{other}/summary.json"))
        if top.get("mpi_ranks") != k or len(top.get("run_ranks", [])) != expected_runs:
            bad.append(f"{c} n{k}: summary records mpi_ranks {top.get('mpi_ranks')}, run_ranks {top.get('run_ranks')}")
        for f in files:
            a, b = f"{serial}/{f}", f"{other}/{f}"
            if not os.path.exists(b):
                bad.append(f"{c} n{k}: {f} missing")
            elif f.endswith(".json"):
                if strip(json.load(open(a))) != strip(json.load(open(b))):
                    bad.append(f"{c} n{k}: {f} differs beyond timings")
            elif f.endswith(".h5"):
                if h5_content(a) != h5_content(b):
                    bad.append(f"{c} n{k}: {f} differs in a dataset or attribute")
            else:
                bad.append(f"{c} n{k}: unexpected file {f}")
        print(f"{c}: mpirun -n {k}: {len(files)} files as the single process's")
if bad:
    print("\n".join(bad))
    sys.exit(1)
PY

# a run that fails on rank 1 (its folder in the staging folder cannot be made: a file of that
# name) is reported by rank 0 with its run and rank; the other runs finish and keep their
# folders in the staging folder, where a rerun resumes them
mkdir -p "$work/fail/run.partial"
touch "$work/fail/run.partial/rate_00_seed_1"
set +e
"$mpirun" -n 2 "$rheoband" "${flow[@]}" --out "$work/fail" >"$work/out" 2>"$work/err"
status=$?
set -e
[ $status -ne 0 ] || { echo "a failed run gave exit status 0"; exit 1; }
grep -q "rate 0.01: on rank 1: " "$work/err" || { echo "failure not reported with its run and rank:"; cat "$work/err"; exit 1; }
for run in rate_00_seed_0 rate_01_seed_0 rate_01_seed_1 rate_02_seed_0 rate_02_seed_1; do
  cmp -s "$work/fail/run.partial/$run/summary.json" "$work/flow/n2/$run/summary.json" ||
    [ "$(/usr/bin/python3 -c "import json,sys; a,b=(json.load(open(p)) for p in sys.argv[1:]); [d.pop(k,None) for d in (a,b) for k in ('wall_seconds','ns_per_particle_step')]; print(a==b)" \
         "$work/fail/run.partial/$run/summary.json" "$work/flow/n2/$run/summary.json")" = True ] ||
    { echo "run $run of the failed ensemble lacks its result"; exit 1; }
done
[ ! -e "$work/fail/summary.json" ] || { echo "a failed ensemble wrote summary.json"; exit 1; }

set +e
"$mpirun" -n 2 "$rheoband" shear --set system.n=100 --out "$work/shear" >"$work/out" 2>"$work/err"
status=$?
set -e
[ $status -ne 0 ] || { echo "shear under mpirun -n 2 was accepted"; exit 1; }
grep -q "runs in one process" "$work/err" || { echo "no one-line error: $(cat "$work/err")"; exit 1; }
[ "$(grep -c "runs in one process" "$work/err")" -eq 1 ] || { echo "more than one error line"; exit 1; }
echo "mpi ensembles: ok"
