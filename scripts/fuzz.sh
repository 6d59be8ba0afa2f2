#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz with clang (ASan + UBSan, in build-fuzz/) and runs
# each for SECONDS (default 60) over a seed corpus made from tests/data, the example, what
# skinbake writes itself, and ../shared/assets when present. Crashes go to
# build-fuzz/findings/<harness>/; the script fails when there is one. Minimise a finding with
# `build-fuzz/tests/fuzz/<harness> -minimize_crash=1 FILE`, fix it where the data is read, and
# commit the input under tests/fuzz/regressions/<harness>/ (replayed by CTest).
# Usage: scripts/fuzz.sh [SECONDS]
#   FUZZ_HARNESSES="fuzz_gltf ..."  run only these
#   FUZZ_PARALLEL=1                 run the harnesses side by side instead of one after another
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
bash scripts/setup.sh
build=${FUZZ_BUILD_DIR:-build-fuzz}
CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSKINBAKE_FUZZ=ON -DSKINBAKE_BUILD_TESTS=OFF -DSKINBAKE_BUILD_BENCH=OFF -DSKINBAKE_WERROR=OFF \
  >/dev/null
read -r -a harnesses <<<"${FUZZ_HARNESSES:-fuzz_gltf fuzz_collada_file fuzz_collada_import fuzz_cache_reader fuzz_image_reader}"
cmake --build "$build" --target skinbake "${harnesses[@]}"

# Seeds (rebuilt each run; libFuzzer adds what it finds beside them).
seeds=$build/seeds
rm -rf "$seeds"
mkdir -p "$seeds"/{gltf,collada,cache,image}
cp examples/tube/tube.gltf "$seeds/gltf/"
cp tests/data/*.dae "$seeds/collada/"
if [ -d ../shared/assets ]; then
  find ../shared/assets/gltf -name '*.gltf' -size -2M -exec cp {} "$seeds/gltf/" \; 2>/dev/null || true
  find ../shared/assets/gltf -name '*.glb' -size -2M -exec cp {} "$seeds/gltf/" \; 2>/dev/null || true
  find ../shared/assets/collada -name '*.dae' -size -1M -exec cp {} "$seeds/collada/" \; 2>/dev/null || true
fi
export ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1
# Each input goes through a file (the readers take paths): keep those writes in memory.
[ -d /dev/shm ] && [ -w /dev/shm ] && export TMPDIR=/dev/shm
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
i=0
for format in pc2 mdd npy obj; do  # the first byte picks the reader (fuzz_cache_reader.cpp)
  "$build/cli/skinbake" bake examples/tube/tube.gltf "$scratch/seed.$format" --frames 0-1 \
    --skinner cpu --quiet
  file=$scratch/seed.$format
  [ "$format" = obj ] && file=$(ls "$scratch"/seed_*.obj | head -1)
  { printf "\\x$(printf %02x $i)"; cat "$file"; } >"$seeds/cache/seed_$format"
  i=$((i + 1))
done
"$build/cli/skinbake" render examples/tube/tube.gltf "$scratch/img" --size 16x16 --frames 0 \
  --format png --quiet >/dev/null
i=0
for format in png exr tif jpg; do  # the first byte picks the extension (fuzz_image_reader.cpp)
  "$build/cli/skinbake" render examples/tube/tube.gltf "$scratch/$format" --size 16x16 \
    --frames 0 --format "$format" --quiet >/dev/null
  { printf "\\x$(printf %02x $i)"; cat "$scratch/$format/frame_0000.$format"; } >"$seeds/image/seed_$format"
  i=$((i + 1))
done

run_harness() {
  local harness=$1 seed dict
  case $harness in
    fuzz_gltf) seed=gltf dict=tests/fuzz/dictionaries/gltf.dict ;;
    fuzz_collada_*) seed=collada dict=tests/fuzz/dictionaries/collada.dict ;;
    fuzz_cache_reader) seed=cache dict= ;;
    fuzz_image_reader) seed=image dict= ;;
  esac
  local corpus=$build/corpus/$harness findings=$build/findings/$harness status=0
  mkdir -p "$corpus" "$findings"
  if ! "$build/tests/fuzz/$harness" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 \
      -max_len=262144 -print_final_stats=1 ${dict:+-dict=$dict} \
      -artifact_prefix="$findings/" "$corpus" "$seeds/$seed" 2>"$build/$harness.log"; then
    status=1
  fi
  {
    echo "== $harness: ${seconds}s"
    grep -E "^stat::number_of_executed_units|Done [0-9]+ runs" "$build/$harness.log" || true
    if ls "$findings"/crash-* "$findings"/leak-* "$findings"/timeout-* "$findings"/oom-* >/dev/null 2>&1; then
      echo "FINDINGS in $findings:"; ls "$findings"; status=1
    fi
  }
  return $status
}

status=0
if [ -n "${FUZZ_PARALLEL:-}" ]; then
  pids=()
  for harness in "${harnesses[@]}"; do run_harness "$harness" & pids+=($!); done
  for pid in "${pids[@]}"; do wait "$pid" || status=1; done
else
  for harness in "${harnesses[@]}"; do run_harness "$harness" || status=1; done
fi
exit $status
