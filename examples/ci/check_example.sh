#!/usr/bin/env bash
# A CI job in plain shell: build skinbake, render the bundled example and check it against the
# committed goldens; exit 1 (with a JUnit report in out/ci/) when a frame drifts.
#   examples/ci/check_example.sh                   check
#   examples/ci/check_example.sh --update-goldens  accept the new look (commit the result)
set -euo pipefail
cd "$(dirname "$0")/../.."
bash scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build} bash scripts/build.sh -DCMAKE_BUILD_TYPE=Release
mkdir -p out/ci
# The tolerance absorbs llvmpipe's CPU-to-CPU shading differences (2-3 levels of 255) and still
# catches a 1 degree joint change (tests/e2e/render_golden_test.cpp, cli_diff_test.cpp).
"${BUILD_DIR:-build}/cli/skinbake" render examples/tube/tube.gltf out/ci/frames --size 128x128 --frames 0-60 --quiet \
  --check examples/ci/goldens --fail 0.047 --failpercent 0.1 \
  --keep-actual out/ci/actual --diff-dir out/ci/diff --junit out/ci/junit.xml --report out/ci/report.json "$@"
