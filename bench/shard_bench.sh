#!/usr/bin/env bash
# Frame shards against one process, side by side in one run (issue 12): 4 shards run 2 at a time
# on the 2-core machine class, plus the merge, against one process doing every frame; then the
# 4 shards one after another, whose sum over the single run is what each extra shard costs
# (start-up, import, and the camera pass, which every shard repeats over the whole selection),
# and `info` (start-up + import alone) and a one-frame run (start-up, import, GL context where
# the command makes one, one frame) to split that cost.
#   bench/shard_bench.sh [BUILD_DIR]   (default build-release, from scripts/example.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-release}
skinbake=$PWD/$build/cli/skinbake
[ -x "$skinbake" ] || bash scripts/example.sh >/dev/null
assets=../shared/assets/gltf
brainstem=$assets/BrainStem/BrainStem.glb cesium=$assets/CesiumMan/CesiumMan.gltf
[ -f "$brainstem" ] && [ -f "$cesium" ] || { echo "needs ../shared/assets" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

now() { date +%s.%N; }
seconds() { echo "$2 - $1" | bc -l; }
# A case: NAME, the command's arguments up to the output, the output (relative to a run folder),
# more options.
run_case() {
  local name=$1 command=$2 asset=$3 output=$4
  shift 4
  local t0 t1 t2 t3 t4 t5 t6 t7
  rm -rf "$work"/{single,parallel,serial}
  mkdir -p "$work"/{single,parallel,serial}
  t0=$(now)
  "$skinbake" "$command" "$asset" "$work/single/$output" "$@" --quiet >/dev/null
  t1=$(now)
  printf '%s\n' 0 1 2 3 | xargs -P 2 -I K "$skinbake" "$command" "$asset" \
    "$work/parallel/$output" "$@" --shard K/4 --quiet >/dev/null
  t2=$(now)
  local parts=$work/parallel/$output
  [ "$command" = bake ] && parts=$work/parallel
  "$skinbake" merge "$work/parallel/$output" "$parts" --quiet
  t3=$(now)
  for k in 0 1 2 3; do
    "$skinbake" "$command" "$asset" "$work/serial/$output" "$@" --shard $k/4 --quiet >/dev/null
  done
  t4=$(now)
  "$skinbake" info "$asset" >/dev/null
  t5=$(now)
  "$skinbake" --version >/dev/null
  t6=$(now)
  rm -rf "$work/one"
  "$skinbake" "$command" "$asset" "$work/one/$output" --frames 0 --quiet >/dev/null
  t7=$(now)
  local single shards merge serial info version one
  single=$(seconds "$t0" "$t1") shards=$(seconds "$t1" "$t2") merge=$(seconds "$t2" "$t3")
  serial=$(seconds "$t3" "$t4") info=$(seconds "$t4" "$t5") version=$(seconds "$t5" "$t6")
  one=$(seconds "$t6" "$t7")
  printf '%-40s 1 process %6.2f s | 4 shards, 2 at a time %6.2f s + merge %5.2f s = %.2fx | ' \
    "$name" "$single" "$shards" "$merge" "$(echo "($shards + $merge) / $single" | bc -l)"
  printf 'per extra shard %5.3f s (start-up %5.3f s, import %5.3f s; a 1-frame run %5.3f s)\n' \
    "$(echo "($serial - $single) / 3" | bc -l)" "$version" "$(echo "$info - $version" | bc -l)" "$one"
}

echo "machine: $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg); $skinbake"
run_case "bake BrainStem 300 frames to PC2" bake "$brainstem" brainstem.pc2 --frames 0-299
run_case "render CesiumMan 30 frames at 512x512" render "$cesium" frames --frames 0-29 --size 512x512
