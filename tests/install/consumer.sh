#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, checks the installed layout, then configures,
# builds and runs examples/consumer against that prefix only.
set -eu
cmake=$1
build=$2
consumer=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
"$cmake" --install "$build" --prefix "$prefix" >"$work/install.log"
for f in bin/rheoband include/rheoband/particle/simulation.hpp include/rheoband/continuum/steady.hpp \
         include/rheoband/coupling/fit.hpp share/rheoband/plot_pipeline.py share/rheoband/plot_flowcurve.py; do
  [ -e "$prefix/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done
for lib in particle continuum coupling; do
  ls "$prefix"/lib*/librheoband_$lib.* >/dev/null 2>&1 || { echo "FAIL: librheoband_$lib not installed"; exit 1; }
done
config=$(ls "$prefix"/lib*/cmake/rheoband/rheobandConfig.cmake 2>/dev/null || true)
[ -n "$config" ] || { echo "FAIL: rheobandConfig.cmake not installed"; exit 1; }
if ls "$prefix"/include/rheoband/coupling/cli >/dev/null 2>&1; then
  echo "FAIL: the command line's own headers are installed"; exit 1
fi
"$prefix/bin/rheoband" --help >/dev/null
"$cmake" -S "$consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  >"$work/configure.log" || { cat "$work/configure.log"; exit 1; }
nice "$cmake" --build "$work/build" >"$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
"$work/build/rheoband_consumer"
echo "1 passed, 0 failed"
