#!/usr/bin/env bash
# The sanitizer options of scripts/test.sh --sanitize keep LeakSanitizer working with threads that
# hold dynamic TLS at exit (dynamic_tls_leak_check.cpp says why). Fails when the options the suite
# runs under ($ASAN_OPTIONS) crash the leak check; reports, without failing, whether this
# toolchain still has the bug that needs them.
# Usage: dynamic_tls_test.sh CHECK_BINARY MODULE.so
set -uo pipefail
check=$1 module=$2
log=$(mktemp)
trap 'rm -f "$log"' EXIT
"$check" "$module" >"$log" 2>&1
status=$?
if [ $status -ne 0 ]; then
  echo "with ASAN_OPTIONS=${ASAN_OPTIONS:-} the leak check failed (exit $status):"
  cat "$log"
  exit 1
fi
ASAN_OPTIONS=detect_leaks=1 "$check" "$module" >"$log" 2>&1
if grep -q "Tracer caught signal" "$log"; then
  echo "without intercept_tls_get_addr=0 this toolchain's leak check still crashes: keep the option"
else
  echo "without intercept_tls_get_addr=0 the leak check passes here: the option may be dropped"
fi
