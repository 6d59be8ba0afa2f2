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
