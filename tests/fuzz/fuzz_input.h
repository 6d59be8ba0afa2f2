// Shared by the libFuzzer harnesses: each input is written to a file with the extension its
// reader expects (the CLI's entry points take paths), and only skinbake::Error may come out.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace skinbake::fuzz {

// A per-process file, rewritten for each input.
inline std::filesystem::path input_file(const std::string& extension, const std::uint8_t* data,
                                        size_t size) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("skinbake-fuzz-" + std::to_string(getpid()) + extension);
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace skinbake::fuzz
