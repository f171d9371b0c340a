#!/usr/bin/env bash
# Installs the Debian 12 packages footfe needs to build, test and benchmark. Run as root (or
# with sudo). Safe to run again.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
pkgs=(
  build-essential cmake pkg-config
  libsuitesparse-dev   # CHOLMOD sparse Cholesky, UMFPACK sparse LU (the linear-solver backends)
  libassimp-dev        # surface mesh import (STL, OBJ, PLY, ...)
  libgomp1             # OpenMP runtime
  libopenblas0-pthread # optimised BLAS for the supernodal factorisation (reference BLAS is ~10x slower)
  libyaml-dev          # foot model and case files
  libcjson-dev         # summary.json and reports
  zlib1g-dev           # compressed VTU
  libpng-dev           # pictures
  libcairo2-dev fonts-dejavu-core # plantar pressure, charts and surface views drawn to PNG (src/post)
  calculix-ccx         # peer solver for verification tests and benchmarks
  python3-vtk9 xvfb    # VTU files checked with VTK's own reader; rendering to PNG
  python3-yaml         # tools/derive_tendons.py and tools/render_tendons.py read foot.yaml and tendons.yaml
  clang libclang-rt-14-dev libomp-14-dev  # fuzzing the readers (libFuzzer, tools/test.sh -L fuzz, docs/fuzzing.md)
)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
