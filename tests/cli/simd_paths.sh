#!/usr/bin/env bash
# RHEOBAND_SIMD: an unknown path and a path this CPU lacks are one-line errors with exit status
# 2; every path the CPU runs gives the same shear run (every measured mean and SEM of summary.json
# equal to the last bit) and names itself in the summary (simd_path). A path the CPU lacks is
# reported as skipped. Usage: simd_paths.sh RHEOBAND
set -u
rheoband=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

expect_error() {  # expect_error PATH needle
  RHEOBAND_SIMD=$1 "$rheoband" shear --set system.n=100 --out "$work/err" >"$work/stdout" 2>"$work/stderr"
  local status=$?
  if [ "$status" -ne 2 ] || ! grep -qF -- "$2" "$work/stderr" || [ "$(wc -l <"$work/stderr")" -ne 1 ]; then
    fail "RHEOBAND_SIMD=$1 -> exit $status, stderr: $(cat "$work/stderr")"
  else
    echo "ok: RHEOBAND_SIMD=$1 refused"
  fi
  [ -e "$work/err/summary.json" ] && fail "RHEOBAND_SIMD=$1 wrote a summary"
}
expect_error sse9 "RHEOBAND_SIMD=sse9 is not a SIMD path; allowed: scalar, avx2, avx512"

runs=()
for path in scalar avx2 avx512; do
  case $path in
    scalar) has=1 ;;
    avx2) grep -qw avx2 /proc/cpuinfo && has=1 || has=0 ;;
    avx512) grep -qw avx512f /proc/cpuinfo && grep -qw avx512vl /proc/cpuinfo && has=1 || has=0 ;;
  esac
  if [ "$has" -eq 0 ]; then
    echo "skipped: this CPU lacks the $path path"
    expect_error "$path" "this CPU lacks the instructions of that path"
    continue
  fi
  RHEOBAND_SIMD=$path "$rheoband" shear --set system.n=300 --set system.u=0.05 \
    --set shear.rate=3e-3 --set shear.transient_strain=0.3 --set shear.measure_strain=0.6 \
    --out "$work/$path" >/dev/null 2>"$work/stderr.$path" || fail "shear on $path: $(cat "$work/stderr.$path")"
  runs+=("$work/$path/summary.json")
done

/usr/bin/python3 - "${runs[@]}" <<'EOF' || failures=$((failures + 1))
import json, sys
summaries = [json.load(open(p)) for p in sys.argv[1:]]
def measured(s):  # every {mean, sem} of the summary
    return {k: v for k, v in s.items() if isinstance(v, dict) and set(v) >= {"mean", "sem"}}
ok = True
for path, s in zip(sys.argv[1:], summaries):
    name = path.split("/")[-2]
    if s.get("simd_path") != name:
        print(f"FAIL: {name} run names simd_path {s.get('simd_path')!r}"); ok = False
reference = measured(summaries[0])
if len(reference) < 8:
    print(f"FAIL: only {len(reference)} measured quantities in the summary"); ok = False
for path, s in zip(sys.argv[2:], summaries[1:]):
    if measured(s) != reference:
        diff = [k for k in reference if measured(s).get(k) != reference[k]]
        print(f"FAIL: {path.split('/')[-2]} differs from scalar in {diff}"); ok = False
if ok:
    print(f"ok: {len(summaries)} paths give the same {len(reference)} means and SEMs")
sys.exit(0 if ok else 1)
EOF
echo "$failures failed"
[ "$failures" -eq 0 ]
