#!/bin/sh
# Speed against error of the continuum solvers and their scipy peers (docs/benchmarks.md).
#   bench/continuum/run_bench.sh BUILD_DIR [transient]   (e.g. build/release)
# Writes bench/continuum/results/*.jsonl, then the table and docs/figures/continuum_speed.png.
# With `transient`, only the transient sweeps run (the steady results are kept) — C++ and scipy
# back to back, spectral pair first, then the finite-difference pair.
# OPENBLAS_DIR=DIR (a directory holding OpenBLAS's libblas.so.3 and liblapack.so.3) runs the
# scipy transient peers a second time on OpenBLAS (one thread), without touching the system's
# BLAS: e.g. `apt-get download libopenblas0-pthread && dpkg-deb -x libopenblas0-pthread_*.deb x`
# and DIR = x/usr/lib/x86_64-linux-gnu/openblas-pthread. numpy's default on Debian 12 is the
# reference BLAS/LAPACK (libblas3, liblapack3), 4.6x slower for the dense LU of 256 unknowns.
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
scipy_openblas() {
  if [ -n "$OPENBLAS_DIR" ]; then
    OPENBLAS_NUM_THREADS=1 LD_LIBRARY_PATH=$OPENBLAS_DIR \
      /usr/bin/python3 bench/continuum/scipy_peer.py $1 $OUT > $OUT/$2
  else
    rm -f $OUT/$2
  fi
}
$BIN transient-spectral $OUT > $OUT/cpp_transient_spectral.jsonl
/usr/bin/python3 bench/continuum/scipy_peer.py transient-spectral $OUT > $OUT/scipy_transient_spectral.jsonl
scipy_openblas transient-spectral scipy_transient_spectral_openblas.jsonl
$BIN transient $OUT > $OUT/cpp_transient.jsonl
/usr/bin/python3 bench/continuum/scipy_peer.py transient $OUT > $OUT/scipy_transient.jsonl
scipy_openblas transient scipy_transient_openblas.jsonl
/usr/bin/python3 bench/continuum/report.py $OUT docs/figures/continuum_speed.png
