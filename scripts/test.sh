#!/usr/bin/env bash
# Installs the dependencies, builds with warnings as errors and runs the test suite
# (all tests but the slow `validation` ones). This is what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release
ctest --preset release
