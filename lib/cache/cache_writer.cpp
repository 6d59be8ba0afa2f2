#include "cache/cache_writer.h"

#include <algorithm>

#include <fmt/format.h>

#include "cache/cache_writers.h"
#include "core/error.h"

namespace skinbake {

CacheFormat parse_cache_format(const std::string& name) {
  if (name == "pc2") return CacheFormat::kPc2;
  if (name == "mdd") return CacheFormat::kMdd;
  if (name == "npy") return CacheFormat::kNpy;
  if (name == "obj") return CacheFormat::kObj;
  if (name == "usda") return CacheFormat::kUsda;
  throw InputError(fmt::format("--format must be pc2, mdd, npy, obj or usda, not '{}'", name));
}

CacheFormat cache_format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext.size() > 1) {
    const std::string name = ext.substr(1);
    if (name == "pc2" || name == "mdd" || name == "npy" || name == "obj" || name == "usda")
      return parse_cache_format(name);
  }
  throw InputError(fmt::format(
      "{}: cannot tell the cache format from the extension; use .pc2, .mdd, .npy, .obj or "
      ".usda, "
      "or --format",
      path.string()));
}

const char* cache_format_name(CacheFormat format) {
  switch (format) {
    case CacheFormat::kPc2:
      return "pc2";
    case CacheFormat::kMdd:
      return "mdd";
    case CacheFormat::kNpy:
      return "npy";
    case CacheFormat::kObj:
      return "obj";
    case CacheFormat::kUsda:
      return "usda";
  }
  return "?";
}

std::unique_ptr<CacheWriter> open_cache_writer(CacheFormat format,
                                               const std::filesystem::path& path,
                                               const CacheLayout& layout) {
  switch (format) {
    case CacheFormat::kPc2:
      return open_pc2_writer(path, layout);
    case CacheFormat::kMdd:
      return open_mdd_writer(path, layout);
    case CacheFormat::kNpy:
      return open_npy_writer(path, layout);
    case CacheFormat::kObj:
      return open_obj_writer(path, layout);
    case CacheFormat::kUsda:
      return open_usda_writer(path, layout);
  }
  throw std::logic_error("unknown cache format");
}

}  // namespace skinbake
