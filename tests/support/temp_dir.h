// A fresh temporary folder per test, removed when it goes out of scope, and reading files back.
#pragma once

#include <filesystem>
#include <string>

namespace skinbake::test {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// The whole content of a file ("" when it cannot be read).
std::string read_file(const std::filesystem::path& path);
// Writes `content` to `path`, replacing it; throws std::runtime_error when it cannot.
void write_file(const std::filesystem::path& path, const std::string& content);

}  // namespace skinbake::test
