// NumPy .npy, format 1.0: "\x93NUMPY", version 1.0, uint16 header length, a Python dict literal
// padded with spaces to a 64-byte boundary and ended by '\n'; then float32 little-endian data,
// C order, shape (frames, points, 3). Normals, when asked, go to a second array beside it.
#include <fmt/format.h>

#include "cache/cache_writers.h"
#include "cache/flat_cache.h"

namespace skinbake {
namespace {

std::string npy_header(int frames, size_t points) {
  std::string dict = fmt::format(
      "{{'descr': '<f4', 'fortran_order': False, 'shape': ({}, {}, 3), }}", frames, points);
  const size_t unpadded = 10 + dict.size() + 1;  // magic(6) + version(2) + length(2) + dict + '\n'
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict.push_back('\n');
  std::string header("\x93NUMPY\x01\x00", 8);
  header.push_back(static_cast<char>(dict.size() & 0xff));
  header.push_back(static_cast<char>(dict.size() >> 8));
  return header + dict;
}

class NpyWriter : public CacheWriter {
 public:
  NpyWriter(const std::filesystem::path& path, const CacheLayout& layout)
      : positions_(open_flat_cache_writer(path, npy_header(layout.frame_count, layout.vertices),
                                          layout.frame_count, false)) {
    if (layout.normals)
      normals_ = open_flat_cache_writer(
          path.parent_path() / (path.stem().string() + "_normals.npy"),
          npy_header(layout.frame_count, layout.vertices), layout.frame_count, false);
  }
  void write_frame(int frame, double time, std::span<const glm::vec3> positions,
                   std::span<const glm::vec3> normals) override {
    positions_->write_frame(frame, time, positions, {});
    if (normals_) normals_->write_frame(frame, time, normals, {});
  }
  void finish() override {
    positions_->finish();
    if (normals_) normals_->finish();
  }

 private:
  std::unique_ptr<CacheWriter> positions_, normals_;
};

}  // namespace

std::unique_ptr<CacheWriter> open_npy_writer(const std::filesystem::path& path,
                                             const CacheLayout& layout) {
  return std::make_unique<NpyWriter>(path, layout);
}

}  // namespace skinbake
