// MDD (LightWave / Blender / Houdini), big-endian: int32 frames, int32 points,
// float32 times[frames] in seconds, then frames x points x xyz.
#include "cache/byte_order.h"
#include "cache/cache_writers.h"
#include "cache/flat_cache.h"

namespace skinbake {

std::unique_ptr<CacheWriter> open_mdd_writer(const std::filesystem::path& path,
                                             const CacheLayout& layout) {
  std::string header;
  put_i32(header, layout.frame_count, true);
  put_i32(header, static_cast<std::int32_t>(layout.vertices), true);
  for (int k = 0; k < layout.frame_count; ++k)
    put_f32(header, static_cast<float>((layout.first_frame + k) / layout.fps), true);
  return open_flat_cache_writer(path, header, layout.frame_count, /*big_endian=*/true);
}

}  // namespace skinbake
