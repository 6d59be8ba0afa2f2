// Frame and job shards: splitting one piece of work into N contiguous chunks for the schedulers
// studios already run (Slurm job arrays, Kubernetes Indexed Jobs, AWS Batch array jobs, GNU
// parallel). Shard K of N does chunk K; the N results merge into what one process would write.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "anim/frame_range.h"

namespace skinbake {

struct Shard {
  int index = 0;  // 0-based
  int count = 1;  // 1: the whole selection, no shard
  bool sharded() const { return count > 1; }
};

// Reads an environment variable; nullopt when unset. Injected so tests need not touch environ.
using EnvironmentLookup = std::function<std::optional<std::string>(const std::string&)>;
EnvironmentLookup process_environment();  // getenv()

// Resolves --shard SPEC: "K/N", or "auto" to read the scheduler's index (README "Scale-out"):
// SLURM_ARRAY_TASK_ID relative to SLURM_ARRAY_TASK_MIN (and _STEP) with SLURM_ARRAY_TASK_COUNT,
// else JOB_COMPLETION_INDEX, AWS_BATCH_JOB_ARRAY_INDEX or PARALLEL_SEQ (1-based) with the count
// from `count_option` (--shard-count; 0 = not given) or SKINBAKE_SHARD_COUNT. Empty SPEC: no
// shard. Throws InputError (exit 2) when nothing is set, a value is malformed or out of range.
Shard resolve_shard(const std::string& spec, int count_option, const EnvironmentLookup& env);

// The contiguous chunk of `total` items that shard `shard` does: [first, first + count), lengths
// differing by at most one, the longer chunks first.
struct Chunk {
  int first = 0, count = 0;
};
Chunk shard_chunk(int total, const Shard& shard);

// The frames of `range` that `shard` does (its chunk of them). Throws InputError naming the
// shard when the range has fewer frames than there are shards.
FrameRange shard_range(const FrameRange& range, const Shard& shard);

// "shard-K-of-N", the tag in shard file names.
std::string shard_tag(const Shard& shard);
// `path` with the tag before its extension ("out/a.pc2" -> "out/a.shard-1-of-4.pc2").
std::filesystem::path shard_path(const std::filesystem::path& path, const Shard& shard);

// Parses a shard tag ("shard-K-of-N") at the end of `stem`; nullopt when it has none.
std::optional<Shard> parse_shard_tag(const std::string& stem);

}  // namespace skinbake
