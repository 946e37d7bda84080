#!/usr/bin/env bash
# The engine against stock LAMMPS, side by side in one run, one core each (pinned to the same
# CPU), at the benchmark state point (phi 0.75, u 2e-4, b 2, rate 1e-4, dt 0.02): ns per
# particle-step for every SIMD path this CPU runs, then LAMMPS's, as a Markdown table headed by
# the CPU's model and SIMD flags (docs/benchmarks.md). Each figure is the best of ROUNDS runs
# (default 3), the engines taking turns, so that both see the same minutes of a machine whose
# speed drifts.
# usage: bench/speed_table.sh [N ...]         (default 1000 20000; needs the release build and
#                                               `apt-get install lammps`)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bench=$root/build/release/bench/particle/bench_particle
[ -x "$bench" ] || { echo "speed_table: build first: cmake --preset release && cmake --build --preset release" >&2; exit 2; }
command -v lmp >/dev/null || { echo "speed_table: install LAMMPS first: apt-get install -y lammps" >&2; exit 2; }
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(1000 20000)
cpu=${SPEED_TABLE_CPU:-1}  # the core both engines run on
rounds=${ROUNDS:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

model=$(grep -m1 "model name" /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')
flags=$(grep -m1 "^flags" /proc/cpuinfo | tr ' ' '\n' | grep -E '^(avx|avx2|fma|avx512f|avx512vl|avx512dq|avx512bw)$' | tr '\n' ' ')
paths=(scalar)
grep -qw avx2 /proc/cpuinfo && paths+=(avx2)
grep -qw avx512f /proc/cpuinfo && grep -qw avx512vl /proc/cpuinfo && paths+=(avx512)

lammps_ns() {  # N -> ns per particle-step of LAMMPS's production run (after a short warm-up)
  local n=$1 steps
  steps=$(( 40000000 / n )); [ "$steps" -ge 1000 ] || steps=1000
  /usr/bin/python3 "$root/bench/lammps/make_table.py" 2e-4 "$work/soft.table" 262144 0.2 >/dev/null
  local strain
  strain=$(/usr/bin/python3 -c "print($steps*0.02*1e-4)")
  (cd "$work" && taskset -c "$cpu" lmp -in "$root/bench/lammps/in.shear" -var N "$n" -var phi 0.75 \
    -var u 2e-4 -var gdot 1e-4 -var seed 12345 -var table "$work/soft.table" -var style table \
    -var skin 0.2 -var eqstrain 0 -var measstrain "$strain" -var nsamp 100000 -var dumpfinal 0 \
    -var tag speed -log lmp.log -screen none)
  local loop
  loop=$(grep "Loop time" "$work/lmp.log" | tail -1 | awk '{print $4}')
  /usr/bin/python3 -c "print('%.1f' % ($loop/$steps/$n*1e9))"
}

echo "CPU: $model; flags: $flags; one core (CPU $cpu)"
echo
header="| N |"; rule="|---|"
for p in "${paths[@]}"; do header+=" rheoband $p |"; rule+="---|"; done
header+=" LAMMPS | LAMMPS / rheoband (${paths[-1]}) |"; rule+="---|---|"
echo "$header"; echo "$rule"
min() { /usr/bin/python3 -c "import sys; print(min(float(a) for a in sys.argv[1:]))" "$@"; }
for n in "${sizes[@]}"; do
  declare -A runs=()
  lmp_runs=()
  for round in $(seq "$rounds"); do
    for p in "${paths[@]}"; do
      runs[$p]+=" $(RHEOBAND_SIMD=$p taskset -c "$cpu" "$bench" "$n" --threads 1 | tail -1 |
        /usr/bin/python3 -c "import json,sys; print(json.load(sys.stdin)['ns_per_particle_step'])")"
    done
    lmp_runs+=("$(lammps_ns "$n")")
  done
  row="| $n |"
  for p in "${paths[@]}"; do best=$(min ${runs[$p]}); row+=" $best |"; done
  lmp_ns=$(min "${lmp_runs[@]}")
  ratio=$(/usr/bin/python3 -c "print('%.1f' % ($lmp_ns/$best))")
  echo "$row $lmp_ns | ${ratio}x |"
  unset runs
done
echo
echo "ns per particle-step, best of $rounds; bench_particle at phi 0.75, u 2e-4, b 2, rate 1e-4, dt 0.02, skin 0.3;"
echo "LAMMPS (Debian's lammps) with bench/lammps/in.shear, pair_style table + granular, skin 0.2."
