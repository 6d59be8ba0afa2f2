// Reading the JSON files users hand skinbake (batch jobs, camera rigs, keypoint mappings,
// manifests), with the one-line errors every command gives for them.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

namespace skinbake {

// The parsed file. Throws InputError "PATH: cannot be opened" or "PATH: is not valid JSON".
nlohmann::json read_json_file(const std::filesystem::path& path);

}  // namespace skinbake
