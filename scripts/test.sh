#!/usr/bin/env bash
# Installs what is needed, builds, and runs the whole test suite with CTest.
#   scripts/test.sh             the suite, as CI runs it (build dir: build)
#   scripts/test.sh --sanitize  the same under AddressSanitizer + UBSan (build dir: build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
if [ "${1:-}" = "--sanitize" ]; then
  export BUILD_DIR=build-asan
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
  bash scripts/build.sh -DCMAKE_BUILD_TYPE=Debug -DSKINBAKE_SANITIZE=ON
else
  export BUILD_DIR=${BUILD_DIR:-build}
  bash scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)"
