#!/usr/bin/env bash
# Hostile and careless input to the readers and the number options: each case is exit 2 and one
# line naming the field, the value and what is allowed; the line quotes input only as a short
# printable excerpt (no raw bytes, no megabyte echo). Also predict's kappa that would make an
# interface wider than the domain.
# Usage: hostile_input.sh RHEOBAND FIXTURES (tests/observables/fixtures)
set -u
rheoband=$1
fixtures=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0 passed=0
# expect NEEDLE ARGS...: exit 2, one printable line of at most 600 bytes that contains NEEDLE
expect() {
  local needle=$1; shift
  nice "$rheoband" "$@" --out "$work/out" >"$work/stdout" 2>"$work/stderr"
  local status=$? lines bytes
  lines=$(wc -l <"$work/stderr")
  bytes=$(wc -c <"$work/stderr")
  if [ "$status" -eq 2 ] && grep -qF -- "$needle" "$work/stderr" && [ "$lines" -eq 1 ] &&
     [ "$bytes" -le 600 ] && ! LC_ALL=C grep -q '[^[:print:]]' "$work/stderr"; then
    echo "ok: $needle"; passed=$((passed + 1))
  else
    echo "FAIL: rheoband $* -> exit $status, $lines lines, $bytes bytes:"; head -c 1000 "$work/stderr"
    failures=$((failures + 1))
  fi
  [ -e "$work/out/summary.json" ] && { echo "FAIL: a refused input wrote a result"; failures=$((failures + 1)); }
}
frame() {  # frame ATOMS LINE...: a dump frame of the given atom count with the given atom lines
  local atoms=$1; shift
  printf 'ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n%s\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n-0.5 0.5\nITEM: ATOMS id type x y radius\n' "$atoms"
  printf '%s\n' "$@"
}

# the LAMMPS dump reader: positions finite and within 1e6 box lengths, counts that are integers
frame 2 "1 1 nan 2.0 0.5" "2 1 3.0 4.0 0.5" >"$work/nan.dump"
expect "line 10: atom column 3 = nan is not a finite number within 1e+07 (1e6 box lengths)" analyze "$work/nan.dump"
frame 2 "1 1 1e300 2.0 0.5" "2 1 3.0 4.0 0.5" >"$work/huge.dump"
expect "line 10: atom column 3 = 1e+300 is not a finite number within" analyze "$work/huge.dump"
frame 100000000000 "1 1 1.0 2.0 0.5" >"$work/atoms_big.dump"
expect "NUMBER OF ATOMS = '100000000000' is not an integer in [0, 2147483647]" analyze "$work/atoms_big.dump"
frame 1e11 "1 1 1.0 2.0 0.5" >"$work/atoms_float.dump"
expect "NUMBER OF ATOMS = '1e11' is not an integer in [0, 2147483647]" analyze "$work/atoms_float.dump"
frame many "1 1 1.0 2.0 0.5" >"$work/atoms_word.dump"
expect "NUMBER OF ATOMS = 'many' is not an integer in [0, 2147483647]" analyze "$work/atoms_word.dump"
frame 2000000000 "1 1 1.0 2.0 0.5" >"$work/atoms_short.dump"
expect "NUMBER OF ATOMS = 2000000000 is more than the file's" analyze "$work/atoms_short.dump"
frame 1 "1.5 1 1.0 2.0 0.5" >"$work/id.dump"
expect "atom id = 1.5 is not an integer in [0, 2147483647]" analyze "$work/id.dump"
# binary junk and a megabyte line: quoted as a short escaped excerpt
{ printf 'ITEM: \x01\x02\xff\x1b[31m'; head -c 2000 /dev/zero; printf '\n'; } >"$work/binary.dump"
expect "expected 'ITEM: TIMESTEP', found 'ITEM: \\x01\\x02\\xff\\x1b[31m" analyze "$work/binary.dump"
{ head -c 1000000 /dev/zero | tr '\0' 'a'; printf '\n'; } >"$work/long.dump"
expect "found 'aaaaaaaaaa" analyze "$work/long.dump"
grep -qF "... (1000000 bytes)" "$work/stderr" && { echo "ok: the excerpt gives the line's length"; passed=$((passed + 1)); } \
  || { echo "FAIL: the excerpt does not give the line's length"; failures=$((failures + 1)); }

# inputs the fuzz targets found (tests/fuzz/regressions): each a one-line refusal
regressions="$fixtures/../../fuzz/regressions"
expect "ATOMS column 'vx' appears twice" analyze "$regressions/lammps_dump/duplicate_column.dump"
expect "is not valid JSON: [json.exception.out_of_range.406] number overflow parsing" \
  fit "$regressions/flow_curve_json/number_overflow.json"
printf '[continuum]\nheight = 10.0\nrate = 1e-2\nkappa = 1e-2\n' >"$work/curve_file.toml"
expect "parameters.model = \"herschel\x7fbulkley\" is not one of: bagnold, bump" \
  predict "$work/curve_file.toml" --set "continuum.flow_curve.file=\"$regressions/flow_curve_json/model_name_raw_byte.json\""
printf '[continuum]\nheight = 10.0\nrate = 1e-2\nphi = 0.72\nkappa = 1e-2\n[continuum.flow_curve]\nmodel = "surface"\n' >"$work/surface.toml"
expect "is not valid JSON: [json.exception.out_of_range.406] number overflow parsing" \
  predict "$work/surface.toml" --set "continuum.flow_curve.file=\"$regressions/surface_json/number_overflow.json\""

# the GSD reader: a NaN position (the fixture with its first coordinate replaced)
/usr/bin/python3 - "$fixtures/hoomd_frames.gsd" "$work/nan.gsd" <<'PY'
import struct, sys
data = bytearray(open(sys.argv[1], "rb").read())
at = data.find(struct.pack("<3f", -4.0, -4.5, 0.0))
assert at >= 0, "the fixture's first position is not in the file"
data[at:at + 4] = struct.pack("<f", float("nan"))
open(sys.argv[2], "wb").write(data)
PY
expect "frame 0 particle 0 has the position (nan, -4.5): not finite numbers within 1e+07" analyze "$work/nan.gsd"

# analyze's number options
dump="$fixtures/lammps_shear.dump"
expect "--rate = -0.001 is not allowed: give the imposed shear rate, a positive finite number" analyze "$dump" --rate -1e-3
expect "--rate = 0 is not allowed" analyze "$dump" --rate 0
expect "--rate = nan is not allowed" analyze "$dump" --rate nan
expect "--peak-qmin = 5 and --peak-qmax = 1 are not a window: need 0 <= --peak-qmin < --peak-qmax" \
  analyze "$dump" --peak-qmin 5 --peak-qmax 1

# scenes: a megabyte string and binary bytes are quoted as excerpts
{ printf '[system]\nphi = "'; head -c 1000000 /dev/zero | tr '\0' 'x'; printf '"\n'; } >"$work/long.toml"
expect "scene key system.phi = \"xxxxxxxx" shear "$work/long.toml"
grep -qF "... (1000002 bytes) must be a number" "$work/stderr" && { echo "ok: the scene excerpt gives the value's length"; passed=$((passed + 1)); } \
  || { echo "FAIL: the scene excerpt does not give the value's length"; failures=$((failures + 1)); }
printf '[system]\nn = \x01\xfe\xff\n' >"$work/binary.toml"
expect "is not valid TOML" shear "$work/binary.toml"
expect "--set 'xxxxxxxx" shear --set "$(head -c 100000 /dev/zero | tr '\0' x)"

# predict: an interface wider than the domain is refused with the width and the largest kappa
# (the default cubic: band rates 1 and 3, sigma' = 2 there, so w = sqrt(2 kappa) and L = 10
# allows kappa < 50)
expect "continuum.kappa = 1e+300 gives an interface width of 1.414e+150 at rate 1.6" predict --set continuum.kappa=1e300
grep -qF "wider than the domain continuum.height = 10: allowed continuum.kappa < 50" "$work/stderr" \
  && { echo "ok: the refusal gives the domain and the largest kappa"; passed=$((passed + 1)); } \
  || { echo "FAIL: the refusal lacks the domain or the largest kappa"; failures=$((failures + 1)); }
echo "$passed passed, $failures failed"
[ "$failures" -eq 0 ]
