#include "import/input_file.h"

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "core/error.h"

namespace skinbake {

void require_readable_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(fmt::format("{}: no such file", path));
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a directory, not an asset", path));
  if (!std::ifstream(path, std::ios::binary))
    throw InputError(fmt::format("{}: cannot be opened for reading", path));
}

}  // namespace skinbake
