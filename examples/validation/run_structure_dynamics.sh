#!/usr/bin/env bash
# S(q) and non-affine dynamics against rate for docs/validation.md: N = 4000, phi 0.70, b 0.5,
# u = 0.02, 0.05, 0.1 on the grid rate/u = 0.006 ... 0.6, strain 2 + 5, one core each run.
# Usage: examples/validation/run_structure_dynamics.sh RHEOBAND OUTDIR   (about 25 CPU minutes)
set -eu
exe=$1
out=$2
mkdir -p "$out"
for u in 0.05 0.1 0.02; do
  for x in 0.006 0.02 0.06 0.2 0.6; do
    rate=$(/usr/bin/python3 -c "print(f'{$u * $x:.3g}')")
    dir="$out/u${u}_r${rate}"
    [ -f "$dir/summary.json" ] && continue
    "$exe" shear --set system.n=4000 --set system.phi=0.70 --set system.u="$u" \
      --set system.damping=0.5 --set system.seed=3 --set integrator.dt=0.05 \
      --set integrator.threads=1 --set shear.rate="$rate" --set shear.transient_strain=2 \
      --set shear.measure_strain=5 --set observables.structure_factor=true \
      --set observables.non_affine=true --set observables.every=5 --set output.progress=false \
      --out "$dir" > "$dir.log" 2>&1
  done
done
/usr/bin/python3 "$(dirname "$0")/plot_structure_dynamics.py" "$out" "$out/validation"
