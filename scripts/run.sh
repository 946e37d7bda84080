#!/usr/bin/env bash
# The main job: installs the dependencies, builds, and runs the default pipeline
# (small-N flow curve -> fit -> continuum prediction -> large runs -> comparison) into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target rheoband
exec ./build/release/coupling/rheoband pipeline --out "${1:-out/pipeline}"
