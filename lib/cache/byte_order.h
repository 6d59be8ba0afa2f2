// Appending 32-bit values to a byte buffer in a fixed byte order, whatever the host's: PC2 and
// NPY are little-endian, MDD is big-endian.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace skinbake {

inline void put_u32(std::string& out, std::uint32_t v, bool big_endian) {
  const unsigned char b[4] = {static_cast<unsigned char>(v), static_cast<unsigned char>(v >> 8),
                              static_cast<unsigned char>(v >> 16),
                              static_cast<unsigned char>(v >> 24)};
  if (big_endian) {
    out.push_back(static_cast<char>(b[3])), out.push_back(static_cast<char>(b[2]));
    out.push_back(static_cast<char>(b[1])), out.push_back(static_cast<char>(b[0]));
  } else {
    out.append(reinterpret_cast<const char*>(b), 4);
  }
}

inline void put_i32(std::string& out, std::int32_t v, bool big_endian) {
  put_u32(out, static_cast<std::uint32_t>(v), big_endian);
}

inline void put_f32(std::string& out, float v, bool big_endian) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, 4);
  put_u32(out, bits, big_endian);
}

// Appends `count` floats at once: a frame is 100 k floats and more, and appending them one by
// one cost more than skinning them.
inline void put_f32s(std::string& out, const float* values, std::size_t count, bool big_endian) {
  const std::size_t at = out.size();
  out.resize(at + 4 * count);
  char* to = out.data() + at;
  if (big_endian == (std::endian::native == std::endian::big)) {
    std::memcpy(to, values, 4 * count);
    return;
  }
  for (std::size_t i = 0; i < count; ++i) {
    std::uint32_t bits;
    std::memcpy(&bits, values + i, 4);
    bits = __builtin_bswap32(bits);
    std::memcpy(to + 4 * i, &bits, 4);
  }
}

}  // namespace skinbake
