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
# no exit 0 without a result: no steps, an absurd step count, too few samples for the blocks
expect "is 5e-05 steps: at least one step is needed" shear --set shear.measure_strain=1e-9
expect "particle-steps (system.n = 1000, shear.rate = 1e-19, integrator.dt = 0.02)" shear --set shear.rate=1e-19
expect "CPU hours at 20 ns per particle-step; at most 1e+12 are allowed" shear --set shear.rate=1e-17
expect "gives 5 samples (one every 1000 steps) for shear.blocks = 10" shear --set shear.measure_strain=0.1 --set shear.sample_every=1000
expect "integrator.dt = 1e-300 is outside the allowed range [1e-06" shear --set integrator.dt=1e-300
expect "scene file '$work' is a folder" shear "$work"
# an inline table merges key by key (its unknown key is caught) or is refused
expect "system.phy is unknown" shear --set 'system={n=100, phy=1}'
expect "shear.rate is not a table" shear --set 'shear.rate={a=1}'
# fit: negative stresses are refused; a degenerate fit (a parameter at its bound) is not converged
mkdir -p "$work/fc_neg" "$work/fc_lin"
/usr/bin/python3 - "$work" <<'PY'
import json, sys
rates = [1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2]
def write(d, f):
    pts = [{"rate": r, "stress_xy": {"mean": f(r), "sem": 0.01 * abs(f(r))}} for r in rates]
    json.dump({"command": "flowcurve", "points": pts}, open(sys.argv[1] + "/" + d + "/summary.json", "w"))
write("fc_neg", lambda r: -(0.01 + 0.5 * r ** 0.5))
write("fc_lin", lambda r: 2.0 * r)
PY
expect "points[0].stress_xy.mean = -0.015 is negative" fit "$work/fc_neg"
if "$rheoband" fit "$work/fc_lin" --out "$work/fit_lin" >/dev/null 2>&1 &&
   /usr/bin/python3 -c 'import json,sys; m=json.load(open(sys.argv[1]))["models"]; b=[x for x in m if x["at_bound"]]; assert b and not any(x["converged"] for x in b), m' "$work/fit_lin/summary.json"; then
  echo "ok: fits with a parameter at its bound are not converged"
else
  echo "FAIL: a fit with a parameter at its bound is reported converged"; failures=$((failures + 1))
fi
# the merge keeps the table's other keys: phi and u of the scene file stay
printf '[system]\nn = 300\nphi = 0.75\nu = 0.0625\n[shear]\nrate = 0.01\ntransient_strain = 0.1\nmeasure_strain = 0.3\n' >"$work/merge.toml"
if "$rheoband" shear "$work/merge.toml" --set 'system={n=100}' --set output.progress=false --out "$work/merged" >/dev/null 2>&1 &&
   /usr/bin/python3 -c 'import json,sys; s=json.load(open(sys.argv[1]))["scene"]; assert "n = 100" in s and "phi = 0.75" in s and "u = 0.0625" in s, s' "$work/merged/summary.json"; then
  echo "ok: --set 'system={n=100}' merged key by key"
else
  echo "FAIL: --set 'system={n=100}' did not keep phi and u"; failures=$((failures + 1))
fi
# the paper-parameter campaign's options
expect "validate --workers 0 is outside the allowed range [1, 256]" validate --paper --workers 0
expect "validate --dry-run needs --paper" validate --dry-run
expect "validate --quick and --paper are exclusive" validate --paper --quick
expect "validate --paper --only nope is not a check; allowed: bagnold," validate --paper --only nope
[ -e "$work/out/summary.json" ] && { echo "FAIL: a rejected scene wrote a summary"; failures=$((failures + 1)); }
echo "$(grep -c '^expect ' "$0") checks, $failures failed"
[ "$failures" -eq 0 ]
