// Frame stepping shared by every command: which clip, which frames, and the time of each frame
// (frame k is sampled at t = k / fps seconds; SPEC.md "Time and frames").
#pragma once

#include <optional>
#include <string>

#include "scene/scene.h"

namespace skinbake {

// Picks a clip by exact name or by index ("" = the first clip). Returns nullopt when the scene
// has no clips and none was asked for (commands then use the rest pose). Throws InputError
// listing the available clips when the request matches none.
std::optional<int> select_clip(const Scene& scene, const std::string& name_or_index);

// Limits that keep every frame count and file name representable; a larger job is split into
// several runs (or shards). Documented in README ("Frame options").
inline constexpr double kMaxFps = 1000.0;
inline constexpr int kMaxFrames = 1'000'000;       // frames in one run
inline constexpr int kMaxFrameNumber = 9'999'999;  // largest frame number

struct FrameRange {
  int first = 0;
  int last = 0;  // inclusive
  double fps = 30.0;
  int count() const { return last - first + 1; }
  double time(int frame) const { return frame / fps; }  // seconds
};

// The frames to step: `spec` is "A-B" (inclusive), "A", or "" for 0 .. floor(duration * fps),
// the frame on the last key included. Throws InputError for a malformed spec, a negative frame,
// fps outside (0, kMaxFps], or a range past the limits above.
FrameRange frame_range(double duration, double fps, const std::string& spec);

// What a command steps: the selected clip (nullopt: the rest pose, one frame unless `frames`
// says otherwise) and its frames. Combines select_clip() and frame_range().
struct FrameSelection {
  std::optional<int> clip;
  FrameRange range;
};
FrameSelection select_frames(const Scene& scene, const std::string& clip, double fps,
                             const std::string& frames);

}  // namespace skinbake
