# Helpers the scheduler tests share. Sourced, with BIN (the skinbake binary) and SRC (the source
# tree) set.
set -euo pipefail
TUBE=$SRC/examples/tube/tube.gltf

# Exit code 77 is CTest's "skipped" for these tests (SKIP_RETURN_CODE in tests/CMakeLists.txt).
skip() {
  echo "SKIPPED: $*"
  exit 77
}

fail() {
  echo "FAILED: $*" >&2
  exit 1
}

# No scheduler variables from the environment the test itself runs in.
unset SLURM_ARRAY_TASK_ID SLURM_ARRAY_TASK_MIN SLURM_ARRAY_TASK_MAX SLURM_ARRAY_TASK_COUNT \
  SLURM_ARRAY_TASK_STEP JOB_COMPLETION_INDEX AWS_BATCH_JOB_ARRAY_INDEX PARALLEL_SEQ \
  SKINBAKE_SHARD_COUNT 2>/dev/null || true

# Two folders hold the same files byte for byte, shard manifests and shard caches left out.
same_outputs() {
  diff -r --exclude='*.shard-*' "$1" "$2" >/dev/null || {
    diff -r --exclude='*.shard-*' -q "$1" "$2" | head -20 >&2
    fail "$1 and $2 differ"
  }
  local n
  n=$(find "$2" -type f | wc -l)
  [ "$n" -gt 0 ] || fail "$2 is empty"
  echo "ok: $1 = $2 ($n files)"
}
