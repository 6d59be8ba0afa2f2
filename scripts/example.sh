#!/usr/bin/env bash
# The main job on the bundled example: installs what is needed, builds, and runs skinbake on
# examples/tube/tube.gltf.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build} bash scripts/build.sh -DCMAKE_BUILD_TYPE=Release
"${BUILD_DIR:-build}/cli/skinbake" info examples/tube/tube.gltf
