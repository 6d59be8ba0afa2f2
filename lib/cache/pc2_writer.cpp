// Point Cache 2 (Blender's Mesh Cache modifier, 3ds Max, Houdini), little-endian:
// char[12] "POINTCACHE2\0", int32 version 1, int32 points, float32 start frame,
// float32 sample rate (1 = one sample per frame), int32 samples; then samples x points x xyz.
#include "cache/byte_order.h"
#include "cache/cache_writers.h"
#include "cache/flat_cache.h"

namespace skinbake {

std::unique_ptr<CacheWriter> open_pc2_writer(const std::filesystem::path& path,
                                             const CacheLayout& layout) {
  std::string header("POINTCACHE2\0", 12);
  put_i32(header, 1, false);
  put_i32(header, static_cast<std::int32_t>(layout.vertices), false);
  put_f32(header, static_cast<float>(layout.first_frame), false);
  put_f32(header, 1.0f, false);
  put_i32(header, layout.frame_count, false);
  return open_flat_cache_writer(path, header, layout.frame_count, /*big_endian=*/false);
}

}  // namespace skinbake
