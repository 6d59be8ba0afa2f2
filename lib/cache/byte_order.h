// Appending 32-bit values to a byte buffer in a fixed byte order, whatever the host's: PC2 and
// NPY are little-endian, MDD is big-endian.
#pragma once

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

}  // namespace skinbake
