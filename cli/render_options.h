// The options `render` and `weights` share (image size and format, camera, background, GL, ...)
// and their translation into the library's RenderSequenceOptions.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "frame_options.h"
#include "render/render_sequence.h"

namespace skinbake::cli {

struct RenderCliOptions {
  std::string asset, output, size = "1024x1024", format = "png", pattern = "frame_%04d",
                             camera = "auto";
  std::string background = "0.46,0.46,0.46", shading = "lit", gl = "auto", skinning = "linear";
  FrameOptions frames;
  double fov = 40.0;
  int msaa = 4, device = -1, png_compression = kDefaultPngCompression;
  bool depth = false, resume = false, quiet = false, verbose = false;
  std::string video, contact_sheet, coco, keypoint_joints, camera_jitter, passes, cameras;
  bool annotations = false;
  double occlusion_epsilon = -1.0;
  bool video_only = false;
  int crf = -1, sheet_frames = 16;
};

// Registers the positionals (asset, outdir) and every shared option on `cmd`.
void add_render_options(CLI::App& cmd, RenderCliOptions& options);

// Checks and converts the parsed options (throws InputError for bad values).
RenderSequenceOptions to_sequence_options(const RenderCliOptions& options);

// Renders with a progress bar on stderr when it is a terminal; prints warnings, --verbose
// details and the one-line result. Returns the exit code.
int run_render(const Scene& scene, const RenderCliOptions& cli, RenderSequenceOptions& options,
               Diagnostics& diagnostics);

}  // namespace skinbake::cli
