#!/usr/bin/env bash
# How fast is each CPU of this machine alone? bench_particle on one thread pinned to each CPU in
# turn (taskset), at N particles (default 2e4), best of REPS runs. Prints the ns per
# particle-step of each CPU and the ceiling of a T-thread speed-up over the fastest CPU alone,
# sum over the CPUs of fastest / that CPU's time: on a machine whose CPUs differ in speed, no
# engine can scale past it.
#   bash bench/particle/cpu_speeds.sh build/release/bench/particle/bench_particle [N] [REPS]
set -euo pipefail
bench=${1:?usage: cpu_speeds.sh BENCH_PARTICLE [N] [REPS]}
n=${2:-20000}
reps=${3:-2}
cpus=$(nproc)
times=()
for ((c = 0; c < cpus; ++c)); do
  best=""
  for ((r = 0; r < reps; ++r)); do
    v=$(taskset -c "$c" "$bench" --threads 1 --work 40000000 --warmup 2000 "$n" |
      grep -o '"ns_per_particle_step": [0-9.]*' | grep -o '[0-9.]*$')
    if [[ -z $best ]] || awk -v a="$v" -v b="$best" 'BEGIN { exit !(a < b) }'; then best=$v; fi
  done
  times+=("$best")
  echo "cpu $c: $best ns per particle-step (N = $n, one thread, best of $reps)"
done
printf '%s\n' "${times[@]}" | awk '{ t[NR] = $1; if (NR == 1 || $1 < fast) fast = $1 }
  END { s = 0; for (i = 1; i <= NR; ++i) s += fast / t[i];
        printf "ceiling of the %d-thread speed-up over the fastest CPU: %.2fx\n", NR, s }'
