#!/usr/bin/env bash
# Regenerates the bundled example assets from their generators. Usage: examples/regenerate.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
cmake --build "$build" --target make_tube
"$build/examples/make_tube" "$here/tube/tube.gltf"
echo "wrote $here/tube/tube.gltf"
