#!/usr/bin/env bash
# Builds footfe and runs the default test suite (everything except tests labelled slow or fuzz).
# FF_SANITIZE=1 builds in ./build-asan with AddressSanitizer and UBSan instead.
# Extra arguments go to ctest, e.g. tools/test.sh -L slow
# tools/test.sh -L fuzz runs the fuzz targets' short runs (docs/fuzzing.md): it builds ./build-fuzz
# with clang and -DFF_FUZZ=ON (or, without clang, the plain build, whose fuzz tests skip).
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz=0
prev=""
for a in "$@"; do
  if [ "$prev" = "-L" ] && [ "$a" = "fuzz" ]; then fuzz=1; fi
  prev="$a"
done
if [ "$fuzz" = "1" ] && command -v clang > /dev/null; then
  export FF_BUILD_DIR=build-fuzz
  CC=clang tools/build.sh -DFF_FUZZ=ON -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo
elif [ "${FF_SANITIZE:-0}" = "1" ]; then
  export FF_BUILD_DIR=build-asan
  tools/build.sh -DFF_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug
else
  tools/build.sh
fi
dir="${FF_BUILD_DIR:-build}"
if [ "$#" -eq 0 ]; then set -- -LE "slow|fuzz"; fi
if [ "$fuzz" = "1" ]; then
  # One target at a time (each runs FF_FUZZ_SECONDS, both cores' worth of work for libFuzzer).
  exec ctest --test-dir "$dir" --output-on-failure -j 1 "$@"
fi
ctest --test-dir "$dir" --output-on-failure -j 2 "$@"
