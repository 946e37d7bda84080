#!/usr/bin/env bash
# `rheoband fit` end to end on a synthetic flow curve, the plotting script, and bad input: each
# bad input must fail with exit status 2 and one line on stderr, leaving earlier outputs intact.
# Usage: fit_cli.sh RHEOBAND PLOT_FLOWCURVE_PY
set -u
rheoband=$1
plot=$2
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
checks=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# A good run: summary.json, flow_curve.json, a figure.
checks=$((checks + 1))
$py "$plot" --make-synthetic "$work/fc" >/dev/null || fail "make-synthetic"
if "$rheoband" fit "$work/fc" --out "$work/fit" --set fit.draws=200 fit.require_window=true \
    >"$work/stdout" 2>"$work/stderr"; then
  [ -s "$work/fit/summary.json" ] && [ -s "$work/fit/flow_curve.json" ] || fail "outputs missing"
  grep -q '"best": "attractive_bagnold"' "$work/fit/summary.json" || fail "best model is not the true form"
  $py "$plot" "$work/fc" "$work/fit" --out "$work/fit.png" >/dev/null 2>"$work/plot_err" \
    || { fail "plot script"; cat "$work/plot_err"; }
  [ -s "$work/fit.png" ] || fail "no PNG"
  echo "ok: fit and plot"
  checks=$((checks + 1))
  $py "$(dirname "$0")/scipy_peer.py" "$work/fc" "$work/fit" || fail "scipy peer disagrees"
else
  fail "good run exited $?"; cat "$work/stderr"
fi

# Bad inputs against the same output directory: nothing there may change.
cp "$work/fit/summary.json" "$work/summary.before"
cp "$work/fit/flow_curve.json" "$work/curve.before"
expect() {  # expect "needle" args...
  local needle=$1; shift
  checks=$((checks + 1))
  "$rheoband" fit "$@" --out "$work/fit" >"$work/stdout" 2>"$work/stderr"
  local status=$?
  if [ "$status" -ne 2 ] || ! grep -qF -- "$needle" "$work/stderr" || [ "$(wc -l <"$work/stderr")" -ne 1 ]; then
    echo "FAIL: rheoband fit $* -> exit $status, stderr:"; cat "$work/stderr"
    failures=$((failures + 1))
  else
    echo "ok: $needle"
  fi
}
mkdir -p "$work/corrupt" "$work/few" "$work/nan" "$work/flat"
echo '{"points": [' >"$work/corrupt/summary.json"
$py - "$work" <<'PY'
import json, sys
w = sys.argv[1]
d = json.load(open(w + "/fc/summary.json"))
json.dump({"points": d["points"][:5]}, open(w + "/few/summary.json", "w"))
d["points"][4]["stress_xy"]["mean"] = None
json.dump(d, open(w + "/nan/summary.json", "w"))
# A monotonic (Herschel-Bulkley) curve: no unstable window.
pts = [{"rate": g, "stress_xy": {"mean": 2e-3 + 5e-2 * g ** 0.5, "sem": 4e-5 + 1e-3 * g ** 0.5}}
       for g in [1e-4 * 10 ** (i / 4) for i in range(13)]]
json.dump({"points": pts}, open(w + "/flat/summary.json", "w"))
PY
expect "is missing or unreadable" "$work/nothing"
expect "is not valid JSON" "$work/corrupt"
expect "5 distinct rates are too few: model attractive_bagnold has 5 parameters and needs at least 6" "$work/few"
expect "points[4].stress_xy.mean = null is not a finite number" "$work/nan"
expect "has no unstable window" "$work/flat" --set fit.require_window=true fit.draws=50
expect "scene key fit.modls is unknown" "$work/fc" --set fit.modls=bagnold
expect "unknown model 'cross'" "$work/fc" --set fit.models=bagnold,cross
checks=$((checks + 1))
cmp -s "$work/summary.before" "$work/fit/summary.json" && cmp -s "$work/curve.before" "$work/fit/flow_curve.json" \
  && echo "ok: earlier outputs untouched" || fail "a rejected input changed the earlier outputs"
checks=$((checks + 1))
cp "$work/fc/summary.json" "$work/fc.before"
"$rheoband" fit "$work/fc" --out "$work/fc" >/dev/null 2>"$work/stderr"
[ $? -eq 2 ] && grep -qF "would overwrite" "$work/stderr" && cmp -s "$work/fc.before" "$work/fc/summary.json" \
  && echo "ok: --out = input refused" || fail "--out = input"
echo "$((checks - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
