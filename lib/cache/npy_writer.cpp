// NumPy .npy, format 1.0: "\x93NUMPY", version 1.0, uint16 header length, a Python dict literal
// padded with spaces to a 64-byte boundary and ended by '\n'; then float32 little-endian data,
// C order, shape (frames, points, 3). Normals, when asked, go to a second array beside it.
#include <stdexcept>

#include <fmt/format.h>

#include "cache/atomic_file.h"
#include "cache/byte_order.h"
#include "cache/cache_writers.h"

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
      : positions_(path), layout_(layout) {
    positions_.write(npy_header(layout.frame_count, layout.vertices));
    if (layout.normals) {
      std::filesystem::path normals_path =
          path.parent_path() / (path.stem().string() + "_normals.npy");
      normals_ = std::make_unique<AtomicFile>(normals_path);
      normals_->write(npy_header(layout.frame_count, layout.vertices));
    }
  }
  void write_frame(int, double, std::span<const glm::vec3> positions,
                   std::span<const glm::vec3> normals) override {
    write(positions_, positions);
    if (normals_) write(*normals_, normals);
    ++written_;
  }
  void finish() override {
    if (written_ != layout_.frame_count)
      throw std::logic_error("NPY: frame count differs from the header");
    positions_.commit();
    if (normals_) normals_->commit();
  }

 private:
  void write(AtomicFile& file, std::span<const glm::vec3> values) {
    buffer_.clear();
    for (const glm::vec3& v : values)
      for (int c = 0; c < 3; ++c) put_f32(buffer_, v[c], false);
    file.write(buffer_);
  }
  AtomicFile positions_;
  std::unique_ptr<AtomicFile> normals_;
  CacheLayout layout_;
  std::string buffer_;
  int written_ = 0;
};

}  // namespace

std::unique_ptr<CacheWriter> open_npy_writer(const std::filesystem::path& path,
                                             const CacheLayout& layout) {
  return std::make_unique<NpyWriter>(path, layout);
}

}  // namespace skinbake
