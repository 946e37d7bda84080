#!/bin/sh
# Speed against error of the continuum solvers and their scipy peers (docs/benchmarks.md).
#   bench/continuum/run_bench.sh BUILD_DIR [transient]   (e.g. build/release)
# Writes bench/continuum/results/*.jsonl, then the table and docs/figures/continuum_speed.png.
# With `transient`, only the transient sweeps run (the steady results are kept) — C++ and scipy
# back to back, spectral pair first, then the finite-difference pair.
set -e
BIN=${1:-build/release}/bench/continuum/continuum_bench
OUT=bench/continuum/results
mkdir -p $OUT docs/figures
if [ "$2" != "transient" ]; then
  : > $OUT/cpp_steady_cubic.jsonl
  : > $OUT/cpp_steady_bump.jsonl
  # The uniform grid first (the bump run also writes the 40500-cell reference), then the
  # interface-clustered grid with strengths B = 10, 30 and widths 2 w, 5 w.
  $BIN steady-cubic - >> $OUT/cpp_steady_cubic.jsonl
  $BIN steady-bump $OUT >> $OUT/cpp_steady_bump.jsonl
  for B in 10 30; do
    for L in 2 5; do
      $BIN steady-cubic - $B $L >> $OUT/cpp_steady_cubic.jsonl
      $BIN steady-bump - $B $L >> $OUT/cpp_steady_bump.jsonl
    done
  done
  /usr/bin/python3 bench/continuum/scipy_peer.py steady-cubic $OUT > $OUT/scipy_steady_cubic.jsonl
  /usr/bin/python3 bench/continuum/scipy_peer.py steady-bump $OUT > $OUT/scipy_steady_bump.jsonl
fi
# The transient: the finite-difference reference (40500 cells, rtol 1e-12) is written by the
# first C++ run; every other run reads it.
rm -f $OUT/transient_reference.txt
$BIN transient-spectral $OUT > $OUT/cpp_transient_spectral.jsonl
/usr/bin/python3 bench/continuum/scipy_peer.py transient-spectral $OUT > $OUT/scipy_transient_spectral.jsonl
$BIN transient $OUT > $OUT/cpp_transient.jsonl
/usr/bin/python3 bench/continuum/scipy_peer.py transient $OUT > $OUT/scipy_transient.jsonl
/usr/bin/python3 bench/continuum/report.py $OUT docs/figures/continuum_speed.png
