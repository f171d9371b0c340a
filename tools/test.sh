#!/usr/bin/env bash
# Builds footfe and runs the default test suite (everything except tests labelled slow).
# FF_SANITIZE=1 builds in ./build-asan with AddressSanitizer and UBSan instead.
# Extra arguments go to ctest, e.g. tools/test.sh -L slow
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${FF_SANITIZE:-0}" = "1" ]; then
  export FF_BUILD_DIR=build-asan
  tools/build.sh -DFF_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug
else
  tools/build.sh
fi
dir="${FF_BUILD_DIR:-build}"
if [ "$#" -eq 0 ]; then set -- -LE slow; fi
ctest --test-dir "$dir" --output-on-failure -j 2 "$@"
