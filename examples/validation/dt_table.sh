#!/usr/bin/env bash
# Time step against error at the paper's parameters (u = 2e-4, b = 2, N = 1000), for
# docs/validation.md: phi 0.70 and 0.84, rates 1e-4 and 1e-2, dt 0.01, 0.02, 0.05, 0.1,
# strain 1 + 2, seed 1, each run on one core; the fast rates 1e-2 and 1e-1 again with eight
# seeds; then the table (dt_table.py).
# Usage: examples/validation/dt_table.sh RHEOBAND OUTDIR   (about 8 CPU minutes)
set -eu
exe=$1
out=$2
mkdir -p "$out"
for phi in 0.70 0.84; do
  for dt in 0.01 0.02 0.05 0.1; do
    dir="$out/phi${phi}_dt${dt}"
    [ -f "$dir/summary.json" ] && continue
    "$exe" flowcurve --set system.n=1000 --set system.phi="$phi" --set system.u=2e-4 \
      --set system.damping=2 --set system.seed=1 --set integrator.dt="$dt" \
      --set integrator.threads=1 --set flowcurve.parallel=1 --set 'shear.rates=[1e-4,1e-2]' \
      --set shear.transient_strain=1 --set shear.measure_strain=2 --set output.progress=false \
      --out "$dir" > "$dir.log" 2>&1
  done
done
# The fast rates once more with eight seeds each (combined as flowcurve combines seeds): the
# statistical error of one short run hides a dt error of a few per cent there.
for phi in 0.70 0.84; do
  for dt in 0.01 0.02 0.05 0.1; do
    dir="$out/seeds_phi${phi}_dt${dt}"
    [ -f "$dir/summary.json" ] && continue
    "$exe" flowcurve --set system.n=1000 --set system.phi="$phi" --set system.u=2e-4 \
      --set system.damping=2 --set system.seed=1 --set integrator.dt="$dt" \
      --set integrator.threads=1 --set flowcurve.parallel=1 --set flowcurve.seeds=8 \
      --set 'shear.rates=[1e-2,1e-1]' --set shear.transient_strain=1 \
      --set shear.measure_strain=2 --set output.progress=false --out "$dir" > "$dir.log" 2>&1
  done
done
/usr/bin/python3 "$(dirname "$0")/dt_table.py" "$out"
