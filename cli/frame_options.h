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
  std::string frames;  // "A-B" inclusive, "A", or empty = 0 .. last key
};

// Registers --clip, --fps, --frames and --max-memory on `cmd`, writing into `options` (which must
// outlive parsing).
void add_frame_options(CLI::App& cmd, FrameOptions& options);

// The clip and frames the options select in `scene` (throws InputError for a bad choice).
inline FrameSelection select_frames(const Scene& scene, const FrameOptions& options) {
  return skinbake::select_frames(scene, options.clip, options.fps, options.frames);
}

}  // namespace skinbake::cli
