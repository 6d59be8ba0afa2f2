// SHA-256 digests (OpenSSL), lowercase hex: asset identity in manifests, frame checks for --resume.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace skinbake {

std::string sha256_hex(const void* data, std::size_t size);

// Of a file's bytes; throws InputError naming the file when it cannot be read.
std::string sha256_of_file(const std::filesystem::path& path);

}  // namespace skinbake
