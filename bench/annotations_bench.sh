#!/usr/bin/env bash
# The cost of render --annotations --coco, and of those plus every render pass, against a plain
# render, side by side in one run (issue 15's bench: at most 30 %): CesiumMan, 30 frames at
# 512x512, each variant run 5 times, alternating; prints the median wall times and overheads.
#   bench/annotations_bench.sh [BUILD_DIR [RENDER_OPTIONS...]]   (default build-release, from
#   scripts/example.sh; RENDER_OPTIONS, e.g. --msaa 1, go to every variant)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-release}
shift || true
extra=("$@")
skinbake=$PWD/$build/cli/skinbake
[ -x "$skinbake" ] || bash scripts/example.sh >/dev/null
cesium=../shared/assets/gltf/CesiumMan/CesiumMan.gltf
[ -f "$cesium" ] || { echo "needs ../shared/assets" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() {  # prints the wall time of one render with extra options "$@"
  rm -rf "$work/out"
  local t0 t1
  t0=$(date +%s.%N)
  "$skinbake" render "$cesium" "$work/out" --frames 0-29 --size 512x512 --quiet ${extra[@]+"${extra[@]}"} "$@" >/dev/null
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
plain=() labelled=() passes=()
for _ in 1 2 3 4 5; do
  plain+=("$(run)")
  labelled+=("$(run --annotations --coco "$work/coco.json")")
  passes+=("$(run --annotations --coco "$work/coco.json" --passes depth,normal,joint,mesh,uv)")
done
median() { printf '%s\n' "$@" | sort -g | sed -n 3p; }
p=$(median "${plain[@]}") a=$(median "${labelled[@]}") q=$(median "${passes[@]}")
echo "machine: $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg); options: ${extra[*]:-(defaults)}"
printf 'plain render %.2f s | --annotations --coco %.2f s (+%.1f %%) | and all 5 passes %.2f s (+%.1f %%)\n' \
  "$p" "$a" "$(echo "($a - $p) / $p * 100" | bc -l)" "$q" "$(echo "($q - $p) / $p * 100" | bc -l)"
