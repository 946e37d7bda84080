#!/usr/bin/env bash
# An output folder holds a complete result or none: a failed run leaves a finished result byte for
# byte; a second run into a busy folder is refused and a dead run's lock is not; --out that is a
# file is refused; a scene file named like a result inside --out is never overwritten; a full disk
# and a read-only folder give one-line errors naming the path, and the old result stays.
# Usage: output_folder.sh RHEOBAND
set -u
rheoband=$1
work=$(mktemp -d)
cleanup() { mountpoint -q "$work/disk" 2>/dev/null && umount "$work/disk"; rm -rf "$work"; }
trap cleanup EXIT
failures=0 passed=0
pass() { echo "ok: $1"; passed=$((passed + 1)); }
fail() { echo "FAIL: $1"; [ -s "$work/stderr" ] && cat "$work/stderr"; failures=$((failures + 1)); }
small=(--set system.n=100 --set shear.rate=0.01 --set shear.transient_strain=0.2
       --set shear.measure_strain=0.5 --set output.progress=false --set integrator.threads=1)
run() { nice "$rheoband" "$@" >"$work/stdout" 2>"$work/stderr"; }
# expect STATUS NEEDLE ARGS...: the exit status, one line on stderr that contains NEEDLE
expect() {
  local status=$1 needle=$2; shift 2
  run "$@"
  local got=$? lines
  lines=$(wc -l <"$work/stderr")
  if [ "$got" -eq "$status" ] && grep -qF -- "$needle" "$work/stderr" && [ "$lines" -eq 1 ]; then
    pass "exit $status: $needle"
  else
    fail "rheoband $* -> exit $got (want $status, one line with '$needle')"
  fi
}
same() {  # same DIR REF: summary.json and shear.h5 byte-identical
  cmp -s "$1/summary.json" "$2/summary.json" && cmp -s "$1/shear.h5" "$2/shear.h5"
}

# 1. a run that blows up leaves the finished result byte-identical and names its partial output
run shear "${small[@]}" --out "$work/o" || fail "the first run failed"
cp -r "$work/o" "$work/ref"
expect 3 "partial output in $work/o/shear.h5.partial, $work/o/summary.json.partial" shear "${small[@]}" --set system.u=0.5 --out "$work/o"
grep -qF "blow-up" "$work/stderr" || fail "the failed run's message does not say blow-up"
same "$work/o" "$work/ref" && pass "a failed run left the finished result byte-identical" \
  || fail "a failed run changed the finished result"
grep -q '"error"' "$work/o/summary.json.partial" && pass "the failed run's summary is staged beside it" \
  || fail "no summary.json.partial with an error key"

# 2. a second run into a busy folder is refused, naming the folder and the owner's pid
nice "$rheoband" shear "${small[@]}" --set shear.measure_strain=200 --out "$work/busy" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 200); do [ -s "$work/busy/.rheoband.lock" ] && break; sleep 0.05; done
expect 2 "output folder '$work/busy' is in use by process $pid" shear "${small[@]}" --out "$work/busy"
kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
# the lock of a process that died is stale: the next run takes it over
[ -e "$work/busy/.rheoband.lock" ] || fail "kill -9 left no lock file (the stale case is not tested)"
run shear "${small[@]}" --fresh --out "$work/busy" && [ -s "$work/busy/summary.json" ] \
  && [ ! -e "$work/busy/.rheoband.lock" ] && pass "a dead process's lock is taken over and released" \
  || fail "a stale lock blocked the run"

# 3. --out that is a file, or /dev/null: exit 2 before any work
touch "$work/plain"
expect 2 "--out '$work/plain' is not a folder" shear "${small[@]}" --out "$work/plain"
expect 2 "--out '/dev/null' is not a folder" shear "${small[@]}" --out /dev/null
[ -s "$work/plain" ] && fail "the file given as --out was written"

# 4. a scene file named summary.json inside --out is refused, not overwritten
mkdir -p "$work/s"
printf '[system]\nn = 100\n[shear]\nrate = 0.01\ntransient_strain = 0.2\nmeasure_strain = 0.5\n' >"$work/s/summary.json"
cp "$work/s/summary.json" "$work/scene_copy"
expect 2 "input file '$work/s/summary.json' is the result file" shear "$work/s/summary.json" --out "$work/s"
cmp -s "$work/s/summary.json" "$work/scene_copy" && pass "the scene file is unchanged" || fail "the scene file changed"

# 5. a full disk (a 300 KB tmpfs) and a read-only folder
mkdir -p "$work/disk"
if mount -t tmpfs -o size=300k tmpfs "$work/disk" 2>/dev/null; then
  tiny=("${small[@]}" --set shear.sample_every=50)
  run shear "${tiny[@]}" --out "$work/disk/o" || fail "a small result does not fit the 300 KB disk"
  cp -r "$work/disk/o" "$work/disk_ref"
  # a run whose output does not fit: many samples and a larger system
  expect 3 "No space left on device" shear "${small[@]}" --set system.n=200 --set shear.measure_strain=3 --out "$work/disk/o"
  grep -qF "any previous result in '$work/disk/o' is unchanged" "$work/stderr" \
    || fail "the disk-full message does not say the previous result is unchanged"
  same "$work/disk/o" "$work/disk_ref" && pass "a full disk left the finished result byte-identical" \
    || fail "a full disk changed the finished result"
  ls "$work/disk/o" | grep -q '\.tmp$' && fail "a full disk left a temporary file"
  # a fresh folder on the full disk: no 0-byte summary
  dd if=/dev/zero of="$work/disk/fill" bs=1k count=1000 2>/dev/null
  expect 2 "output folder '$work/disk/fresh' is not writable: No space left on device" shear "${tiny[@]}" --out "$work/disk/fresh"
  [ -e "$work/disk/fresh/summary.json" ] && fail "a full disk left a summary.json in a fresh folder" \
    || pass "a full disk left no summary.json in a fresh folder"
  rm -f "$work/disk/fill"
  mount -o remount,ro "$work/disk"
  expect 2 "output folder '$work/disk/o' is not writable: Read-only file system" shear "${tiny[@]}" --out "$work/disk/o"
  umount "$work/disk"
else
  echo "skip: cannot mount a tmpfs here (the full-disk and read-only cases are not tested)"
fi
echo "$passed passed, $failures failed"
[ "$failures" -eq 0 ]
