#!/usr/bin/env bash
# Two builds of a Google Benchmark program side by side, in alternating pairs: ABBA order
# (A then B, then B then A, ...), so that a slow spell of the shared machine falls on both.
# Prints per case the two medians, the two bests, and the median of the per-pair ratios B/A with
# their range. On the 2-core machines a build compared with a copy of itself scattered 0.71-1.35
# in single pairs and 0.955-1.018 in the median of eight (bench/PERFORMANCE.md "What bounds the
# 4-influence loop on Zen 2"), so read the median over eight or more pairs, and compare a build
# with a copy of itself first to see the day's noise.
#   bench/ab_compare.sh A_BINARY B_BINARY [FILTER] [PAIRS]
# e.g. cp build-bench/bench/skinner_bench /tmp/before (then rebuild):
#   bench/ab_compare.sh /tmp/before build-bench/bench/skinner_bench 'Generated/fast_2' 10
set -euo pipefail
[ $# -ge 2 ] || { sed -n 2,11p "$0" >&2; exit 2; }
a=$1 b=$2 filter=${3:-.} pairs=${4:-8}
for binary in "$a" "$b"; do [ -x "$binary" ] || { echo "$binary: not executable" >&2; exit 2; }; done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# One run of BINARY into FILE: a line "case value" per case, the value its first rate counter
# (skinner_bench's vertex·frames/s) or else 1 / its real time, so that larger is faster.
run() {
  "$1" --benchmark_filter="$filter" --benchmark_format=json 2>/dev/null |
    python3 -c '
import json, sys
for b in json.load(sys.stdin)["benchmarks"]:
    if b.get("error_occurred") or not b.get("real_time"):
        continue  # skipped (no GPU, no shared assets)
    rate = next((v for k, v in b.items() if k.endswith("_per_s")), None)
    print(b["name"], rate if rate is not None else 1 / b["real_time"])
' >>"$2"
}
for ((i = 1; i <= pairs; i++)); do
  if ((i % 2)); then run "$a" "$work/a"; run "$b" "$work/b"; else run "$b" "$work/b"; run "$a" "$work/a"; fi
done
python3 - "$work/a" "$work/b" <<'EOF'
import collections, statistics, sys
def load(path):
    runs = collections.defaultdict(list)
    for line in open(path):
        name, value = line.split()
        runs[name].append(float(value))
    return runs
a, b = load(sys.argv[1]), load(sys.argv[2])
# B/A > 1: B is faster.
def show(v):
    return f"{v / 1e6:.1f} M" if v >= 1e6 else f"{v:.4g}"
for name in a:
    if name not in b:
        continue
    ratios = [y / x for x, y in zip(a[name], b[name])]
    print(f"{name}: median {show(statistics.median(a[name]))} -> "
          f"{show(statistics.median(b[name]))}, best {show(max(a[name]))} -> {show(max(b[name]))}, "
          f"pair ratio B/A median {statistics.median(ratios):.3f} "
          f"[{min(ratios):.2f}, {max(ratios):.2f}] over {len(ratios)} pairs")
EOF
