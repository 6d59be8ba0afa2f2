#!/usr/bin/env bash
# The main job on the bundled example: installs what is needed, builds the skinbake binary alone
# (Release, in build-release/: the test suite's build/ is left alone), describes
# examples/tube/tube.gltf, renders its animation to out/frames/ and bakes it to out/tube.pc2.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build=${BUILD_DIR:-build-release}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSKINBAKE_BUILD_TESTS=OFF \
  -DSKINBAKE_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" --target skinbake
"$build/cli/skinbake" info examples/tube/tube.gltf
mkdir -p out
"$build/cli/skinbake" render examples/tube/tube.gltf out/frames --size 512x512 --verbose
"$build/cli/skinbake" bake examples/tube/tube.gltf out/tube.pc2 --verbose
