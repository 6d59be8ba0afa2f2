#!/usr/bin/env bash
# The main job on the bundled example: installs what is needed, builds, describes
# examples/tube/tube.gltf, renders its animation to out/frames/ and bakes it to out/tube.pc2.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build} bash scripts/build.sh -DCMAKE_BUILD_TYPE=Release
"${BUILD_DIR:-build}/cli/skinbake" info examples/tube/tube.gltf
mkdir -p out
"${BUILD_DIR:-build}/cli/skinbake" render examples/tube/tube.gltf out/frames --size 512x512 --verbose
"${BUILD_DIR:-build}/cli/skinbake" bake examples/tube/tube.gltf out/tube.pc2 --verbose
