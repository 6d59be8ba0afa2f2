// Which frames of a range the every-frame comparisons against the CPU reference check.
#pragma once

#include <vector>

#include "anim/frame_range.h"

namespace skinbake::test {

// 1 in the plain suite: every frame. Under AddressSanitizer (scripts/test.sh --sanitize, a Debug
// build) 4: there the nine every-asset, every-frame comparisons took 1,300 s of the sanitizer
// suite's 1,927 s of test time (Zen 3), and CI ran 86 of its 90 minutes on a slower host. The
// sanitizer looks for memory errors and undefined behaviour, which every fourth frame reaches
// through the same code; the plain suite, in the same CI run, still checks every frame's values.
int checked_frame_stride();

// range.first, then every checked_frame_stride()-th frame, and always range.last.
std::vector<int> checked_frames(const FrameRange& range);

}  // namespace skinbake::test
