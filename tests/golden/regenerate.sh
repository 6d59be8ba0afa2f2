#!/usr/bin/env bash
# Regenerates the committed render goldens of the bundled example (tests/golden/tube_*.png):
# 128x128, frames 0-60 with the auto camera, of which frames 0, 20 and 40 are kept.
# Usage: tests/golden/regenerate.sh [BUILD_DIR]. Run it only for an accepted change in the look.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$build/cli/skinbake" render "$here/../../examples/tube/tube.gltf" "$tmp" --size 128x128 --frames 0-60 --quiet
for f in 0000 0020 0040; do cp "$tmp/frame_$f.png" "$here/tube_$f.png"; done
echo "wrote $here/tube_{0000,0020,0040}.png"
