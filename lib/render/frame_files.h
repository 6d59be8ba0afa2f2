// The files a render manifest's frame entry names (README "Manifest"), for the code that checks
// them: --resume (render_sequence.cpp) and `skinbake merge` (jobs/merge.cpp).
#pragma once

namespace skinbake {

// Calls f(entry, file_key, bytes_key, sha_key) for each file a manifest's frame entry may name:
// the frame, its --weights-pass image, and each render pass (entries of "passes"). `f` checks
// that `entry` holds `file_key`.
template <typename Json, typename F>
void for_each_frame_file(Json& frame, F&& f) {
  if (!frame.is_object()) return;
  f(frame, "file", "bytes", "sha256");
  f(frame, "second_pass_file", "second_pass_bytes", "second_pass_sha256");
  if (frame.contains("passes") && frame["passes"].is_object())
    for (auto& pass : frame["passes"].items())
      if (pass.value().is_object()) f(pass.value(), "file", "bytes", "sha256");
}

}  // namespace skinbake
