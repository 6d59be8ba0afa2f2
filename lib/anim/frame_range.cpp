#include "anim/frame_range.h"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace skinbake {
namespace {

std::string clip_list(const Scene& scene) {
  std::string list;
  for (size_t i = 0; i < scene.clips.size(); ++i)
    list += fmt::format("{}{} '{}'", i ? ", " : "", i, scene.clips[i].name);
  return list.empty() ? "none" : list;
}

bool parse_int(std::string_view text, int& value) {
  if (text.empty()) return false;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size();
}

}  // namespace

std::optional<int> select_clip(const Scene& scene, const std::string& name_or_index) {
  if (name_or_index.empty()) {
    if (scene.clips.empty()) return std::nullopt;
    return 0;
  }
  for (size_t i = 0; i < scene.clips.size(); ++i)
    if (scene.clips[i].name == name_or_index) return static_cast<int>(i);
  int index = -1;
  if (parse_int(name_or_index, index) && index >= 0 && index < static_cast<int>(scene.clips.size()))
    return index;
  throw InputError(
      fmt::format("{}: no clip '{}' (clips: {})", scene.source, name_or_index, clip_list(scene)));
}

FrameRange frame_range(double duration, double fps, const std::string& spec) {
  if (!(fps > 0.0) || !std::isfinite(fps) || fps > kMaxFps)
    throw InputError(
        fmt::format("--fps must be a number above 0 and at most {}, not {}", kMaxFps, fps));
  FrameRange range;
  range.fps = fps;
  auto check_count = [&] {
    if (range.last > kMaxFrameNumber || range.count() > kMaxFrames)
      throw InputError(fmt::format(
          "frames {}-{}: at most {} frames per run and frame numbers up to {} (split the range)",
          range.first, range.last, kMaxFrames, kMaxFrameNumber));
  };
  if (spec.empty()) {
    // Durations are float32 key times: 1e-3 of a frame absorbs their rounding so the frame that
    // sits on the last key is not lost (e.g. 1.9999999 s * 30).
    range.first = 0;
    const double last = std::floor(std::max(0.0, double(duration)) * fps + 1e-3);
    range.last = static_cast<int>(std::min(last, double(kMaxFrameNumber) + 1));
    check_count();
    return range;
  }
  // "A-B" with optional leading minus signs on A and B; "A" alone is one frame.
  const size_t dash = spec.find('-', 1);
  const std::string_view a = std::string_view(spec).substr(0, dash);
  const std::string_view b =
      dash == std::string::npos ? a : std::string_view(spec).substr(dash + 1);
  if (!parse_int(a, range.first) || !parse_int(b, range.last))
    throw InputError(fmt::format("--frames '{}' is not a frame range like 0-48 or 12", spec));
  if (range.first < 0 || range.last < 0)
    throw InputError(fmt::format("--frames '{}': frame numbers start at 0", spec));
  if (range.first > range.last)
    throw InputError(fmt::format("--frames '{}': the first frame is after the last", spec));
  check_count();
  return range;
}

FrameSelection select_frames(const Scene& scene, const std::string& clip, double fps,
                             const std::string& frames) {
  FrameSelection selection;
  selection.clip = select_clip(scene, clip);
  const double duration = selection.clip ? scene.clips[*selection.clip].duration : 0.0;
  selection.range = frame_range(duration, fps, frames);
  return selection;
}

}  // namespace skinbake
