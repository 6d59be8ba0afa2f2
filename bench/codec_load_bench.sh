#!/usr/bin/env bash
# What dlopen() of the image codec module costs against dlopen() of OpenImageIO alone, side by
# side: each in a fresh process, alternating, 9 times; prints the medians and their ratio. Both
# map the same ~260 libraries; the module lists the ones with the most relocations first
# (cmake/heavy_libraries.sh), OpenImageIO alone takes them in its own order, where ld.so walks
# past up to two hundred libraries for each of their symbols.
#   bench/codec_load_bench.sh [BUILD_DIR]   (default build-release, from scripts/example.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-release}
module=$PWD/$build/lib/libskinbake_image_codec.so
[ -f "$module" ] || bash scripts/example.sh >/dev/null
oiio=$(ldd "$module" | awk '$1 ~ /^libOpenImageIO\.so/ { print $3 }')
[ -n "$oiio" ] || { echo "$module does not link OpenImageIO" >&2; exit 2; }
load() {  # seconds dlopen(RTLD_NOW | RTLD_LOCAL) of "$1" takes in a fresh process
  python3 -c '
import ctypes, os, sys, time
start = time.perf_counter()
ctypes.CDLL(sys.argv[1], mode=os.RTLD_NOW | os.RTLD_LOCAL)
print(time.perf_counter() - start)' "$1"
}
alone=() ordered=()
for _ in 1 2 3 4 5 6 7 8 9; do
  alone+=("$(load "$oiio")")
  ordered+=("$(load "$module")")
done
median() { printf '%s\n' "$@" | sort -g | sed -n 5p; }
a=$(median "${alone[@]}") m=$(median "${ordered[@]}")
echo "machine: $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
printf 'dlopen: OpenImageIO alone %.3f s | the codec module %.3f s | ratio %.2f\n' \
  "$a" "$m" "$(echo "$m / $a" | bc -l)"
