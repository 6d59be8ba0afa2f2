#include "frame_options.h"

#include "memory_option.h"

namespace skinbake::cli {

void add_frame_options(CLI::App& cmd, FrameOptions& options) {
  cmd.add_option("--clip", options.clip,
                 "Clip to step, by name or index (default: the first clip)");
  cmd.add_option("--fps", options.fps, "Frames per second; frame k is sampled at t = k / fps")
      ->capture_default_str();
  cmd.add_option("--frames", options.frames,
                 "Inclusive frame range A-B, or one frame A (default: 0 to the last key)");
  add_memory_option(cmd);
}

}  // namespace skinbake::cli

namespace skinbake::cli {

void add_shard_options(CLI::App& cmd, FrameOptions& options) {
  cmd.add_option("--shard", options.shard,
                 "Do chunk K (0-based) of N contiguous chunks of the frames: K/N, or auto to read "
                 "the scheduler's index (Slurm, Kubernetes, AWS Batch, GNU parallel)");
  cmd.add_option("--shard-count", options.shard_count,
                 "With --shard auto: the number of shards, where the scheduler gives only an index "
                 "(default: $SKINBAKE_SHARD_COUNT)");
}

}  // namespace skinbake::cli
