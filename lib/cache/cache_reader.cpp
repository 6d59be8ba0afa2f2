#include "cache/cache_reader.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "core/error.h"

namespace skinbake {
namespace {

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(fmt::format("{}: cannot be read", path.string()));
  // One read into a buffer of the file's size: merge reads whole caches of 100 MB and more.
  const std::streamoff size = in.tellg();
  std::string bytes(size > 0 ? static_cast<size_t>(size) : 0, '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size())))
    throw InputError(fmt::format("{}: cannot be read", path.string()));
  return bytes;
}

// (frames, points) from an NPY header's "'shape': (F, P, 3)", or nullopt. By hand, not std::regex:
// libstdc++'s regex recurses per character and overflows the stack on a long run of digits
// (found by fuzz_cache_reader).
std::optional<std::pair<long long, long long>> npy_shape(const std::string& header) {
  const std::string key = "'shape': (";
  size_t at = header.find(key);
  if (at == std::string::npos) return std::nullopt;
  at += key.size();
  auto number = [&](long long& out) {
    const size_t begin = at;
    while (at < header.size() && at - begin < 18 && header[at] >= '0' && header[at] <= '9') ++at;
    if (at == begin || (at < header.size() && header[at] >= '0' && header[at] <= '9')) return false;
    out = std::stoll(header.substr(begin, at - begin));
    return true;
  };
  auto literal = [&](const char* text) {
    const size_t n = std::strlen(text);
    if (header.compare(at, n, text) != 0) return false;
    at += n;
    return true;
  };
  long long frames = 0, points = 0;
  if (number(frames) && literal(", ") && number(points) && literal(", 3)"))
    return std::make_pair(frames, points);
  return std::nullopt;
}

std::uint32_t u32(const std::string& b, size_t at, bool big_endian) {
  if (at + 4 > b.size()) throw std::out_of_range("short");
  const auto* p = reinterpret_cast<const unsigned char*>(b.data() + at);
  return big_endian ? (std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 |
                       std::uint32_t(p[2]) << 8 | p[3])
                    : (std::uint32_t(p[3]) << 24 | std::uint32_t(p[2]) << 16 |
                       std::uint32_t(p[1]) << 8 | p[0]);
}

float f32(const std::string& b, size_t at, bool big_endian) {
  const std::uint32_t bits = u32(b, at, big_endian);
  float v;
  std::memcpy(&v, &bits, 4);
  return v;
}

CacheData read_points(const std::string& bytes, size_t offset, int frames, int points,
                      bool big_endian, const std::filesystem::path& path) {
  // Checked by division, so that a hostile header cannot overflow the product; a frame of no
  // points must not multiply either (2^31 empty frames are 48 GB of vectors).
  const size_t room = bytes.size() >= offset ? bytes.size() - offset : 0;
  const bool fits = frames >= 0 && points >= 0 && bytes.size() >= offset &&
                    (frames == 0 || (points > 0 && size_t(points) <= room / 12 / size_t(frames) &&
                                     size_t(frames) * size_t(points) * 12 == room)) &&
                    (frames > 0 || room == 0);
  if (!fits)
    throw InputError(fmt::format("{}: {} frames of {} points do not fill the file ({} bytes)",
                                 path.string(), frames, points, bytes.size()));
  CacheData data;
  data.points = points;
  for (int f = 0; f < frames; ++f) {
    std::vector<glm::vec3>& frame = data.frames.emplace_back(points);
    for (int p = 0; p < points; ++p)
      for (int c = 0; c < 3; ++c)
        frame[p][c] = f32(bytes, offset + (size_t(f) * points + p) * 12 + c * 4, big_endian);
  }
  return data;
}

}  // namespace

CacheData read_cache(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  const std::string bytes = slurp(path);
  try {
    if (ext == ".pc2") {
      if (bytes.compare(0, 12, std::string("POINTCACHE2\0", 12)) != 0)
        throw InputError(fmt::format("{}: not a PC2 file (no POINTCACHE2 header)", path.string()));
      return read_points(bytes, 32, int(u32(bytes, 28, false)), int(u32(bytes, 16, false)), false,
                         path);
    }
    if (ext == ".mdd") {
      const int frames = int(u32(bytes, 0, true)), points = int(u32(bytes, 4, true));
      return read_points(bytes, 8 + size_t(std::max(frames, 0)) * 4, frames, points, true, path);
    }
    if (ext == ".npy") {
      if (bytes.compare(0, 6, "\x93NUMPY") != 0)
        throw InputError(fmt::format("{}: not a NumPy file", path.string()));
      const size_t length =
          static_cast<unsigned char>(bytes.at(8)) | (static_cast<unsigned char>(bytes.at(9)) << 8);
      const std::string header = bytes.substr(10, length);
      const auto shape = npy_shape(header);
      if (header.find("'<f4'") == std::string::npos || !shape)
        throw InputError(fmt::format("{}: not a float32 (frames, points, 3) array", path.string()));
      const auto [frames, points] = *shape;
      if (frames > INT32_MAX || points > INT32_MAX)
        throw InputError(
            fmt::format("{}: shape ({}, {}, 3) is too large", path.string(), frames, points));
      return read_points(bytes, 10 + length, int(frames), int(points), false, path);
    }
    if (ext == ".obj") {
      CacheData data;
      std::vector<glm::vec3>& frame = data.frames.emplace_back();
      std::istringstream in(bytes);
      for (std::string line; std::getline(in, line);) {
        if (line.rfind("v ", 0) != 0) continue;
        glm::vec3 v;
        if (std::sscanf(line.c_str() + 2, "%f %f %f", &v.x, &v.y, &v.z) != 3)
          throw InputError(fmt::format("{}: malformed vertex line '{}'", path.string(), line));
        frame.push_back(v);
      }
      data.points = static_cast<int>(frame.size());
      return data;
    }
  } catch (const std::out_of_range&) {
    throw InputError(fmt::format("{}: truncated", path.string()));
  }
  throw InputError(fmt::format("{}: not a vertex cache (.pc2, .mdd, .npy, .obj)", path.string()));
}

}  // namespace skinbake
