// An output file written under a temporary name beside its destination and renamed into place
// by commit(), so that an interrupted or failed write never leaves a file that looks complete.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace skinbake {

class AtomicFile {
 public:
  // Opens "<path>.tmp-<pid>" for binary writing; throws OutputError naming `path`.
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();  // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Appends bytes; throws OutputError when the stream fails (disk full, ...).
  void write(const void* data, size_t size);
  void write(const std::string& text) { write(text.data(), text.size()); }
  // Flushes, closes and renames over `path`; throws OutputError on failure.
  void commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace skinbake
