#!/usr/bin/env bash
# Each bad scene must fail with exit status 2 and one line on stderr that names the key (or
# file) and the value. Usage: bad_input.sh RHEOBAND
set -u
rheoband=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
expect() {  # expect "needle" args...
  local needle=$1; shift
  "$rheoband" "$@" --out "$work/out" >"$work/stdout" 2>"$work/stderr"
  local status=$?
  local lines
  lines=$(wc -l <"$work/stderr")
  if [ "$status" -ne 2 ] || ! grep -qF -- "$needle" "$work/stderr" || [ "$lines" -ne 1 ]; then
    echo "FAIL: rheoband $* -> exit $status, stderr:"; cat "$work/stderr"
    failures=$((failures + 1))
  else
    echo "ok: $needle"
  fi
}
printf '[system]\nphy = 0.7\n' >"$work/typo.toml"
expect "system.phy is unknown" shear "$work/typo.toml"
expect "system.n = 1" shear --set system.n=1
expect "system.phi = 1.5 is outside the allowed range (0, 1.2]" shear --set system.phi=1.5
expect "system.phi = 0 is outside" shear --set system.phi=0
expect "system.u = -0.1 is outside" shear --set system.u=-0.1
expect "system.damping = -1 is outside" shear --set system.damping=-1
expect "integrator.dt = 0.3 is outside the allowed range" shear --set integrator.dt=0.3
expect "shear.rate = -0.001 is outside" shear --set shear.rate=-1e-3
expect "shear.rate = \"fast\" must be a number" shear --set 'shear.rate="fast"'
expect "missing.toml' cannot be read" shear "$work/missing.toml"
printf '[system\nn = 3\n' >"$work/broken.toml"
expect "is not valid TOML" shear "$work/broken.toml"
printf '[shear]\nrate = 1e-3\n' >"$work/one_rate.toml"
expect "flowcurve needs scene key shear.rates" flowcurve "$work/one_rate.toml"
expect "scene keys shear.rate and shear.rates are exclusive" flowcurve --set shear.rate=1e-3
expect "surface needs scene key surface.phis" surface --set 'shear.rates=[1e-3, 2e-3]'
expect "surface.phis = [0.7, 0.6] must be increasing" surface --set 'surface.phis=[0.7, 0.6]' --set 'shear.rates=[1e-3, 2e-3]'
expect "surface.phis has the value 1 outside the allowed range (0, 1)" surface --set 'surface.phis=[0.7, 1]' --set 'shear.rates=[1e-3, 2e-3]'
expect "surface.phis = [0.7] must hold at least 2 values" surface --set 'surface.phis=[0.7]' --set 'shear.rates=[1e-3, 2e-3]'
expect "shear.rates = [0.002, 0.001] must be increasing" surface --set 'surface.phis=[0.6, 0.7]' --set 'shear.rates=[2e-3, 1e-3]'
[ -e "$work/out/summary.json" ] && { echo "FAIL: a rejected scene wrote a summary"; failures=$((failures + 1)); }
echo "$((18 - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
