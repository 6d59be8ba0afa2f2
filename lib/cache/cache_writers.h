// The writers behind open_cache_writer(), one file each.
#pragma once

#include "cache/cache_writer.h"

namespace skinbake {

std::unique_ptr<CacheWriter> open_pc2_writer(const std::filesystem::path& path,
                                             const CacheLayout& layout);
std::unique_ptr<CacheWriter> open_mdd_writer(const std::filesystem::path& path,
                                             const CacheLayout& layout);
std::unique_ptr<CacheWriter> open_npy_writer(const std::filesystem::path& path,
                                             const CacheLayout& layout);
std::unique_ptr<CacheWriter> open_obj_writer(const std::filesystem::path& path,
                                             const CacheLayout& layout);
std::unique_ptr<CacheWriter> open_usda_writer(const std::filesystem::path& path,
                                              const CacheLayout& layout);

}  // namespace skinbake
