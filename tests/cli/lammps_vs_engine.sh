#!/usr/bin/env bash
# The same model in two engines: at two state points (N = 1000, two seeds each), rheoband's own
# `shear` run against the exported LAMMPS run of the same scene read back with `import lammps`.
# Stress, pressure, energy and contacts over the measurement window agree within 3 combined
# standard errors (seed means, each error the larger of the seed scatter and the runs' errors).
# Usage: lammps_vs_engine.sh RHEOBAND LMP MPIRUN [WORKDIR]
set -eu
rheoband=$1 lmp=$2 mpirun=$3
work=${4:-$(mktemp -d)}
[ $# -ge 4 ] || trap 'rm -rf "$work"' EXIT
mkdir -p "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMP_NUM_THREADS=1

# two state points: a dense attractive one at high damping, a looser one with low damping
points=("A:--set system.phi=0.82 --set system.u=0.05 --set system.damping=2 --set shear.rate=0.01"
        "B:--set system.phi=0.76 --set system.u=0.02 --set system.damping=0.5 --set shear.rate=0.02")
common=(--set system.n=1000 --set integrator.dt=0.05 --set shear.transient_strain=1
        --set shear.measure_strain=3 --set shear.sample_every=10 --set output.progress=false)
for p in "${points[@]}"; do
  name=${p%%:*}
  read -r -a set <<<"${p#*:}"
  for seed in 1 2; do
    run="$work/$name$seed"
    "$rheoband" shear "${common[@]}" "${set[@]}" --set system.seed=$seed --out "$run/engine" >/dev/null
    "$rheoband" export lammps "${common[@]}" "${set[@]}" --set system.seed=$seed --out "$run/export" >/dev/null
    # one LAMMPS run of each point under MPI: the decomposed run is the same model
    if [ $seed = 2 ]; then
      (cd "$run/export" && "$mpirun" -n 2 "$lmp" -in in.lammps >/dev/null)
    else
      (cd "$run/export" && "$lmp" -in in.lammps >/dev/null)
    fi
    "$rheoband" import lammps "$run/export" --out "$run/lammps" >/dev/null
  done
done

/usr/bin/python3 - "$work" <<'PY'
import json, math, sys
work = sys.argv[1]
keys = ["stress_xy", "stress_xy_virial", "pressure", "pressure_virial", "energy_per_particle",
        "z", "z_rep", "z_att"]
def seeds(point, engine):
    return [json.load(open(f"{work}/{point}{s}/{engine}/summary.json")) for s in (1, 2)]
def combine(values):  # coupling::combineSeeds: seed mean, the larger of scatter and run errors
    m = sum(v["mean"] for v in values) / len(values)
    scatter = math.sqrt(sum((v["mean"] - m) ** 2 for v in values) / (len(values) - 1) / len(values))
    runs = math.sqrt(sum(v["sem"] ** 2 for v in values)) / len(values)
    return m, max(scatter, runs)
bad = []
print(f"{'point':5} {'key':20} {'rheoband':>22} {'lammps':>22} {'diff/SEM':>8}")
for point in ("A", "B"):
    engine, lammps = seeds(point, "engine"), seeds(point, "lammps")
    for k in keys:
        me, se = combine([s[k] for s in engine])
        ml, sl = combine([s[k] for s in lammps])
        sigma = abs(me - ml) / math.hypot(se, sl)
        print(f"{point:5} {k:20} {me:12.6g} +- {se:7.2g} {ml:12.6g} +- {sl:7.2g} {sigma:8.2f}")
        if not sigma < 3:
            bad.append(f"{point} {k}: {sigma:.2f} combined SEM apart")
if bad:
    print("\n".join(bad))
    sys.exit(1)
PY
echo "lammps against the engine: ok"
