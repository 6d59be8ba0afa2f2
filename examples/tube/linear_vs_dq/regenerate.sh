#!/usr/bin/env bash
# Regenerates the README's linear-vs-dual-quaternion pair of the bundled example: frame 30 of the
# tube (its joints bent furthest), 256x256, the same auto camera for both (framed over all frames
# of the linear bake).
# Usage: examples/tube/linear_vs_dq/regenerate.sh [BUILD_DIR].
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../../build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for method in linear dq; do
  "$build/cli/skinbake" render "$here/../tube.gltf" "$tmp/$method" --size 256x256 --frames 30 \
    --camera front --skinning "$method" --quiet
  cp "$tmp/$method/frame_0030.png" "$here/$method.png"
done
echo "wrote $here/linear.png and $here/dq.png"
