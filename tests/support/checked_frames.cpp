#include "support/checked_frames.h"

namespace skinbake::test {

int checked_frame_stride() {
#if defined(__SANITIZE_ADDRESS__)  // as the other tests tell the sanitizer build (GCC's macro)
  return 4;
#else
  return 1;
#endif
}

std::vector<int> checked_frames(const FrameRange& range) {
  std::vector<int> frames;
  for (int f = range.first; f <= range.last; f += checked_frame_stride()) frames.push_back(f);
  if (frames.empty() || frames.back() != range.last) frames.push_back(range.last);
  return frames;
}

}  // namespace skinbake::test
