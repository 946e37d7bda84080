#!/usr/bin/env bash
# SIGTERM and SIGINT stop a run cleanly: a checkpoint at the next step boundary, one line
# "interrupted at step S; rerun the same command to resume", exit 143 or 130, no result in --out;
# the rerun resumes and ends with the uninterrupted run's numbers, bit for bit. A checkpoint
# damaged between the two is refused with exit 2, naming it. Usage: signals.sh RHEOBAND
set -u
rheoband=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0 passed=0
pass() { echo "ok: $1"; passed=$((passed + 1)); }
fail() { echo "FAIL: $1"; [ -s "$work/stderr" ] && cat "$work/stderr"; failures=$((failures + 1)); }
args=(shear --set system.n=200 --set shear.rate=0.01 --set shear.transient_strain=0.2
      --set shear.measure_strain=40 --set output.progress=false --set integrator.threads=1)
nice "$rheoband" "${args[@]}" --out "$work/full" >/dev/null 2>"$work/stderr" || fail "the uninterrupted run failed"

# interrupt ARGS...: starts the run into $work/b, sends $signal after a moment, waits
interrupt() {
  nice "$rheoband" "${args[@]}" "$@" --out "$work/b" >/dev/null 2>"$work/stderr" &
  local pid=$!
  for _ in $(seq 200); do [ -s "$work/b/.rheoband.lock" ] && break; sleep 0.02; done
  sleep 0.5
  kill "-$signal" "$pid"
  wait "$pid"
  status=$?
}
for signal in TERM INT; do
  rm -rf "$work/b"
  interrupt
  want=$([ "$signal" = TERM ] && echo 143 || echo 130)
  if [ "$status" -eq "$want" ] && [ "$(wc -l <"$work/stderr")" -eq 1 ] &&
     grep -qE '^rheoband: interrupted at step [0-9]+; rerun the same command to resume$' "$work/stderr"; then
    pass "SIG$signal: exit $want and the one line"
  else
    fail "SIG$signal: exit $status (want $want) or not the one line"
  fi
  [ -s "$work/b/checkpoint.bin" ] && pass "SIG$signal: a checkpoint is written" || fail "SIG$signal: no checkpoint"
  [ -e "$work/b/summary.json" ] && fail "SIG$signal: an interrupted run left a summary.json"
  [ -e "$work/b/.rheoband.lock" ] && fail "SIG$signal: the lock was not released"
done

# a damaged checkpoint is refused (exit 2, one line naming it), then the intact one resumes
cp "$work/b/checkpoint.bin" "$work/intact.bin"
printf '\x55' | dd of="$work/b/checkpoint.bin" bs=1 seek=200 conv=notrunc 2>/dev/null
nice "$rheoband" "${args[@]}" --out "$work/b" >/dev/null 2>"$work/stderr"
status=$?
[ "$status" -eq 2 ] && grep -qF "checkpoint '$work/b/checkpoint.bin' is damaged" "$work/stderr" &&
  [ "$(wc -l <"$work/stderr")" -eq 1 ] && pass "a damaged checkpoint: exit 2 naming it" ||
  fail "a damaged checkpoint: exit $status"
cp "$work/intact.bin" "$work/b/checkpoint.bin"
nice "$rheoband" "${args[@]}" --out "$work/b" >/dev/null 2>"$work/stderr" || fail "the rerun failed"
/usr/bin/python3 - "$work/full" "$work/b" <<'PY' && pass "the rerun resumed to the uninterrupted run's bits" || fail "the rerun differs"
import json, sys
a, b = (json.load(open(d + "/summary.json")) for d in sys.argv[1:])
assert b["resumed"] is True, "not resumed"
for k in ["stress_xy", "stress_xy_virial", "pressure", "energy_per_particle", "z", "z_rep", "z_att", "mu"]:
    assert a[k] == b[k], (k, a[k], b[k])
assert a["steps"] == b["steps"]
PY
echo "$passed passed, $failures failed"
[ "$failures" -eq 0 ]
