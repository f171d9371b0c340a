#!/usr/bin/env bash
# Configures and builds footfe in ./build (or $FF_BUILD_DIR). Extra arguments go to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${FF_BUILD_DIR:-build}"
cmake -S . -B "$dir" "$@" >/dev/null
cmake --build "$dir" -j "$(nproc)"
