#!/usr/bin/env bash
# Installs every Debian package rheoband needs to build, test and draw figures.
# Idempotent: apt-get skips what is already installed. Run as root (or with sudo).
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libsundials-dev libsuitesparse-dev
  libhdf5-dev libfftw3-dev libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-numpy python3-scipy python3-matplotlib python3-h5py
  # MPI ensembles and LAMMPS as the engine of large runs (docs/scaling.md; optional at build time)
  libopenmpi-dev openmpi-bin lammps
  clang libclang-rt-14-dev libomp-14-dev  # the fuzz preset: clang, libFuzzer and clang's OpenMP
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
