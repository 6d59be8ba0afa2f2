#!/usr/bin/env bash
# GNU parallel runs 4 shards (PARALLEL_SEQ 1..4; -N0: the 1 2 3 4 only count the jobs) of a render and of an NPY bake, 2 at a time;
# merged, they equal one process's outputs byte for byte.
#   tests/scheduler/parallel_test.sh SKINBAKE_BINARY SOURCE_DIR
BIN=$1 SRC=$2
source "$(dirname "$0")/common.sh"
command -v parallel >/dev/null || skip "GNU parallel is not installed (scripts/setup.sh --test installs it)"
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT

# The two jobs, into folder $1, with more options after it.
render() { "$BIN" render "$TUBE" "$1/frames" --size 64x48 --frames 0-29 --msaa 1 --quiet "${@:2}"; }
bake() { "$BIN" bake "$TUBE" "$1/cache/tube.npy" --normals --fps 24 --quiet "${@:2}"; }
export -f render bake
export BIN TUBE

parallel --will-cite -N0 -j 2 --halt now,fail=1 render "$D/sharded" --shard auto --shard-count 4 ::: 1 2 3 4
SKINBAKE_SHARD_COUNT=4 parallel --will-cite -N0 -j 2 --halt now,fail=1 bake "$D/sharded" --shard auto ::: 1 2 3 4
"$BIN" merge "$D/sharded/frames" "$D/sharded/frames"
"$BIN" merge "$D/sharded/cache/tube.npy" "$D/sharded/cache"

render "$D/single"
bake "$D/single"
same_outputs "$D/sharded" "$D/single"
