#include "core/json_file.h"

#include <fstream>

#include <fmt/format.h>

#include "core/error.h"

namespace skinbake {

nlohmann::json read_json_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot be opened", path.string()));
  nlohmann::json json = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded()) throw InputError(fmt::format("{}: is not valid JSON", path.string()));
  return json;
}

}  // namespace skinbake
