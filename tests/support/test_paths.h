// Where the tests find the project, the shared third-party assets and the built binaries.
#pragma once

#include <filesystem>
#include <string>

namespace skinbake::test {

inline std::filesystem::path source_dir() {
  return SKINBAKE_SOURCE_DIR;
}
inline std::filesystem::path shared_assets() {
  return SKINBAKE_SHARED_ASSETS;
}
inline std::string skinbake_binary() {
  return SKINBAKE_BINARY;
}
inline std::string make_tube_binary() {
  return SKINBAKE_MAKE_TUBE;
}
inline bool have_shared_assets() {
  return std::filesystem::is_directory(shared_assets());
}

}  // namespace skinbake::test

// Skips the current test when ../shared/assets is missing (e.g. a clone without it).
#define SKIP_WITHOUT_SHARED_ASSETS()                                                     \
  do {                                                                                   \
    if (!::skinbake::test::have_shared_assets())                                         \
      GTEST_SKIP() << "shared assets not found at " << ::skinbake::test::shared_assets() \
                   << " (they live beside the project in ../shared/assets)";             \
  } while (0)
