// The frame-stepping options every animation command shares: --clip, --fps, --frames.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "anim/frame_range.h"
#include "import/load_scene.h"
#include "jobs/shard.h"

namespace skinbake::cli {

struct FrameOptions {
  std::string clip;  // name or index; empty = the first clip
  double fps = 30.0;
  std::string frames;   // "A-B" inclusive, "A", or empty = 0 .. last key
  std::string shard;    // --shard K/N or auto; empty = every frame
  int shard_count = 0;  // --shard-count N (with --shard auto); 0 = not given
};

// Registers --clip, --fps, --frames and --max-memory on `cmd`, writing into `options` (which must
// outlive parsing).
void add_frame_options(CLI::App& cmd, FrameOptions& options);

// Registers --shard and --shard-count (render, weights, bake).
void add_shard_options(CLI::App& cmd, FrameOptions& options);
// The shard the options and the environment select (throws InputError, exit 2).
inline Shard resolve_shard(const FrameOptions& options) {
  return skinbake::resolve_shard(options.shard, options.shard_count, process_environment());
}

// The clip and frames the options select in `scene` (throws InputError for a bad choice).
inline FrameSelection select_frames(const Scene& scene, const FrameOptions& options) {
  return skinbake::select_frames(scene, options.clip, options.fps, options.frames);
}

}  // namespace skinbake::cli
