#!/usr/bin/env bash
# Every command that writes an output folder holds it to a complete result or none, as `shear`
# does (output_folder.sh): --out that is a file or /dev/null, a busy folder, a read-only folder and
# an input that is one of the results are one-line refusals (exit 2) before any work; a run that
# fails on a full disk (exit 3) names the path and the reason, says the previous result is
# unchanged, leaves it byte for byte and leaves no temporary file.
# Usage: output_folder_commands.sh RHEOBAND FIXTURES (tests/observables/fixtures)
set -u
rheoband=$1
fixtures=$2
work=$(mktemp -d)
holder=""
cleanup() {
  [ -n "$holder" ] && kill "$holder" 2>/dev/null
  mountpoint -q "$work/disk" 2>/dev/null && umount "$work/disk"
  rm -rf "$work"
}
trap cleanup EXIT
failures=0 passed=0
pass() { echo "ok: $1"; passed=$((passed + 1)); }
fail() { echo "FAIL: $1"; [ -s "$work/stderr" ] && head -c 2000 "$work/stderr"; failures=$((failures + 1)); }
run() { nice "$rheoband" "$@" >"$work/stdout" 2>"$work/stderr"; }
# expect STATUS NEEDLE ARGS...: the exit status and one line on stderr that contains NEEDLE
expect() {
  local status=$1 needle=$2; shift 2
  run "$@"
  local got=$? lines
  lines=$(wc -l <"$work/stderr")
  if [ "$got" -eq "$status" ] && grep -qF -- "$needle" "$work/stderr" && [ "$lines" -eq 1 ]; then
    pass "$1 exit $status: $needle"
  else
    fail "rheoband $* -> exit $got (want $status, one line with '$needle')"
  fi
}

# tiny inputs for every command
cat >"$work/particles.toml" <<'TOML'
[system]
n = 100
phi = 0.72
u = 0.05
damping = 0.5
relax_steps = 200
[integrator]
dt = 0.05
threads = 1
[shear]
rates = [2e-3, 4e-3, 8e-3, 1.6e-2, 3.2e-2, 6.4e-2]
transient_strain = 0.2
measure_strain = 0.6
[surface]
phis = [0.70, 0.74]
[flowcurve]
parallel = 2
[band]
n = 300
rates = [4e-3]
transient_strain = 0.2
measure_strain = 1.0
[continuum]
kappa = 0.5
[predict]
draws = 2
[output]
progress = false
TOML
mkdir -p "$work/fc"
/usr/bin/python3 - "$work/fc/summary.json" <<'PY'
import json, sys
rates = [1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2]
points = [{"rate": r, "stress_xy": {"mean": 0.01 + 0.5 * r ** 0.5, "sem": 0.001}} for r in rates]
json.dump({"command": "flowcurve", "points": points}, open(sys.argv[1], "w"))
PY
dump="$fixtures/lammps_shear.dump"
scene="$work/particles.toml"
# name and arguments of each command (the output folder comes last, as --out)
commands=(flowcurve surface band pipeline fit predict compare analyze validate)
args_of() {
  case $1 in
    flowcurve|surface|band|pipeline) echo "$1 $scene" ;;
    fit) echo "fit $work/fc" ;;
    predict) echo "predict" ;;
    compare) echo "compare --predict $work/ref/pipeline/predict --band $work/ref/pipeline/band" ;;
    analyze) echo "analyze $dump --rate 1e-3" ;;
    validate) echo "validate --quick --quiet" ;;
  esac
}

# 1. a complete result of each command (validate's suite takes minutes: its refusals only)
mkdir -p "$work/ref"
for c in "${commands[@]}"; do
  [ "$c" = validate ] && continue
  # shellcheck disable=SC2046
  run $(args_of "$c") --out "$work/ref/$c" || fail "$c: the first run failed"
  [ -s "$work/ref/$c/summary.json" ] || fail "$c: no summary.json"
  [ -e "$work/ref/$c/run.partial" ] && fail "$c: a complete run left its staging folder"
done
grep -qF "\"$work/ref/predict/profile.h5\"" "$work/ref/predict/summary.json" \
  && pass "predict's summary names the committed profile file" || fail "predict's summary names another profile file"
grep -q 'run\.partial' -r "$work/ref/pipeline" --include='*.json' \
  && fail "a committed summary names a path in the staging folder" || pass "committed summaries name committed paths"

# an interrupted flowcurve keeps its staging folder and the previous result; the rerun resumes
# from the staged checkpoints to the numbers of an uninterrupted run, and commits them
long=(--set 'shear.rates=[1e-2, 3e-2]' --set shear.measure_strain=150)
run flowcurve "$scene" "${long[@]}" --out "$work/straight" || fail "the uninterrupted flowcurve failed"
cp -r "$work/ref/flowcurve" "$work/resumed"
cp -r "$work/resumed" "$work/resumed_before"
nice "$rheoband" flowcurve "$scene" "${long[@]}" --out "$work/resumed" >/dev/null 2>"$work/stderr" &
pid=$!
for _ in $(seq 400); do [ -d "$work/resumed/run.partial" ] && break; sleep 0.05; done
sleep 1
kill -INT "$pid"; wait "$pid"; status=$?
[ "$status" -eq 130 ] && [ -d "$work/resumed/run.partial" ] && pass "SIGINT: exit 130, the staging folder kept" \
  || fail "SIGINT: exit $status"
diff -r -x run.partial "$work/resumed_before" "$work/resumed" >/dev/null \
  && pass "an interrupted run left the previous result byte for byte" || fail "an interrupted run changed the previous result"
run flowcurve "$scene" "${long[@]}" --out "$work/resumed" || fail "the rerun failed"
[ -e "$work/resumed/run.partial" ] && fail "the completed rerun left its staging folder"
/usr/bin/python3 - "$work/straight/summary.json" "$work/resumed/summary.json" <<'PY' \
  && pass "the resumed run's stresses equal the uninterrupted run's" || fail "the resumed run differs"
import json, sys
a, b = (json.load(open(f))["points"] for f in sys.argv[1:])
key = lambda p: [p["rate"], p["stress_xy"]["mean"], p["stress_xy"]["sem"]]
assert len(a) == 2 and [key(p) for p in a] == [key(p) for p in b], (a, b)
PY

# 2. refusals before any work: --out a file, /dev/null, a busy folder
touch "$work/plain"
mkdir -p "$work/busy"
# a process holding the lock (the sleep itself holds it, so killing it releases it; its output
# does not keep the test's pipes open)
( exec 9>"$work/busy/.rheoband.lock"; flock 9; exec sleep 600 ) >/dev/null 2>&1 &
holder=$!
for _ in $(seq 100); do flock -n "$work/busy/.rheoband.lock" true 2>/dev/null || break; sleep 0.05; done
for c in "${commands[@]}"; do
  # shellcheck disable=SC2046
  expect 2 "--out '$work/plain' is not a folder" $(args_of "$c") --out "$work/plain"
  # shellcheck disable=SC2046
  expect 2 "--out '/dev/null' is not a folder" $(args_of "$c") --out /dev/null
  # shellcheck disable=SC2046
  expect 2 "output folder '$work/busy' is in use by process" $(args_of "$c") --out "$work/busy"
done
kill "$holder"; wait "$holder" 2>/dev/null; holder=""
[ -s "$work/plain" ] && fail "a file given as --out was written"

# 3. an input that is one of the results is refused and stays as it was
mkdir -p "$work/own"
cp "$scene" "$work/own/summary.json"
for c in flowcurve surface band pipeline; do
  expect 2 "input file '$work/own/summary.json' is the result file" "$c" "$work/own/summary.json" --out "$work/own"
done
printf '[continuum]\nheight = 10.0\nrates = [2.0]\nkappa = 1e-2\n[continuum.flow_curve]\nmodel = "cubic"\nsigma_star = 1.0\na = 1.0\ndelta = 1.0\ng_m = 2.0\n' >"$work/own/summary.json"
cp "$work/own/summary.json" "$work/own_copy"
expect 2 "input file '$work/own/summary.json' is the result file" predict "$work/own/summary.json" --out "$work/own"
cmp -s "$work/own/summary.json" "$work/own_copy" && pass "the scene file is unchanged" || fail "the scene file changed"
expect 2 "input '$work/fc' is the output folder --out '$work/fc'" fit "$work/fc" --out "$work/fc"
expect 2 "is the result file" compare --predict "$work/ref/pipeline/predict" --band "$work/ref/pipeline/band" \
  --out "$work/ref/pipeline/band"
cp "$dump" "$work/own/summary.json"
expect 2 "input file '$work/own/summary.json' is the result file" analyze "$work/own/summary.json" --out "$work/own"

# 4. a full disk: every command's run fails with exit 3, naming the path and the reason, and
#    leaves its previous result byte for byte (a tmpfs, filled up to the one page of the lock)
mkdir -p "$work/disk"
if mount -t tmpfs -o size=64m tmpfs "$work/disk" 2>/dev/null; then
  for c in "${commands[@]}"; do
    [ "$c" = validate ] && continue
    cp -r "$work/ref/$c" "$work/disk/$c"
  done
  cp -r "$work/disk" "$work/disk_ref"
  dd if=/dev/zero of="$work/disk/fill" bs=64k 2>/dev/null
  truncate -s -4096 "$work/disk/fill"
  for c in "${commands[@]}"; do
    [ "$c" = validate ] && continue
    # shellcheck disable=SC2046
    run $(args_of "$c") --out "$work/disk/$c"
    status=$?
    # the error is one line (the pipeline's progress lines aside)
    grep '^rheoband: ' "$work/stderr" >"$work/error"
    if [ "$status" -eq 3 ] && grep -qF "No space left on device" "$work/error" &&
       grep -qF "any previous result in '$work/disk/$c' is unchanged" "$work/error" &&
       [ "$(wc -l <"$work/error")" -eq 1 ]; then
      pass "$c on a full disk: exit 3, one line with the reason and the unchanged result"
    else
      fail "$c on a full disk: exit $status"
    fi
    diff -r -x run.partial -x .rheoband.lock "$work/disk_ref/$c" "$work/disk/$c" >/dev/null \
      && pass "$c on a full disk left the previous result byte for byte" \
      || fail "$c on a full disk changed the previous result"
    if find "$work/disk/$c" -name '*.tmp' | grep -q .; then
      fail "$c on a full disk left a temporary file"
    fi
  done
  rm -f "$work/disk/fill"
  mount -o remount,ro "$work/disk"
  for c in "${commands[@]}"; do
    # shellcheck disable=SC2046
    expect 2 "output folder '$work/disk/predict' is not writable: Read-only file system" \
      $(args_of "$c") --out "$work/disk/predict"
    # shellcheck disable=SC2046
    expect 2 "cannot create output folder '$work/disk/new': Read-only file system" \
      $(args_of "$c") --out "$work/disk/new"
  done
  umount "$work/disk"
else
  echo "skip: cannot mount a tmpfs here (the full-disk and read-only cases are not tested)"
fi
echo "$passed passed, $failures failed"
[ "$failures" -eq 0 ]
