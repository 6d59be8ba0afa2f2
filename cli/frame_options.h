// The frame-stepping options every animation command shares: --clip, --fps, --frames.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "anim/frame_range.h"
#include "import/load_scene.h"

namespace skinbake::cli {

struct FrameOptions {
  std::string clip;  // name or index; empty = the first clip
  double fps = 30.0;
  std::string frames;              // "A-B" inclusive, "A", or empty = 0 .. last key
  std::size_t max_memory_mib = 0;  // the importer's memory budget; 0 = the default
};

// What load_scene needs from the options (the importer's memory budget).
inline LoadOptions load_options(const FrameOptions& options, bool strict = true) {
  LoadOptions load;
  load.strict = strict;
  load.max_memory = options.max_memory_mib << 20;
  return load;
}

// Registers --clip, --fps and --frames on `cmd`, writing into `options` (which must outlive
// parsing).
void add_frame_options(CLI::App& cmd, FrameOptions& options);

// The clip and frames the options select in `scene` (throws InputError for a bad choice).
inline FrameSelection select_frames(const Scene& scene, const FrameOptions& options) {
  return skinbake::select_frames(scene, options.clip, options.fps, options.frames);
}

}  // namespace skinbake::cli
