#!/usr/bin/env bash
# Installs what is needed, builds, and runs the tests.
#   scripts/test.sh             everything CI runs, in this order: the suite (build dir: build),
#                               the same suite under AddressSanitizer + UBSan (build-asan), and each
#                               libFuzzer harness for 60 s over its corpus (build-fuzz)
#   scripts/test.sh --suite     the suite only
#   scripts/test.sh --sanitize  the sanitizer suite only
#   scripts/test.sh --fuzz      the 60-second fuzz run only (scripts/fuzz.sh 60)
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-all}
case $mode in
  all | --suite | --sanitize | --fuzz) ;;
  *) echo "usage: scripts/test.sh [--suite|--sanitize|--fuzz]" >&2; exit 2 ;;
esac
bash scripts/setup.sh --test

suite() {
  BUILD_DIR=build bash scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo
  ctest --test-dir build --output-on-failure -j"$(nproc)"
}

sanitized_suite() {
  # intercept_tls_get_addr=0: GCC 12's runtime misreads some heap-allocated dynamic TLS blocks
  # (Mesa's, in llvmpipe's threads) and LeakSanitizer's tracer then crashes at exit;
  # tests/sanitizer/dynamic_tls_leak_check.cpp reproduces it and says why.
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:intercept_tls_get_addr=0
  export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
  # No benchmarks: no test runs them, and the suite's build above already compiles them.
  BUILD_DIR=build-asan bash scripts/build.sh -DCMAKE_BUILD_TYPE=Debug -DSKINBAKE_SANITIZE=ON \
    -DSKINBAKE_BUILD_BENCH=OFF
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)"
}

timed() {
  local start=$SECONDS
  "$@"
  echo "test.sh: $1 took $((SECONDS - start)) s"
}

case $mode in
  --suite) timed suite ;;
  --sanitize) timed sanitized_suite ;;
  --fuzz) timed bash scripts/fuzz.sh 60 ;;
  all)
    timed suite
    (timed sanitized_suite)
    timed bash scripts/fuzz.sh 60
    ;;
esac
