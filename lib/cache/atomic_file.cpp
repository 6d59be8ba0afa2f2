#include "cache/atomic_file.h"

#include <cerrno>
#include <cstring>

#include <fmt/format.h>
#include <unistd.h>

#include "core/error.h"

namespace skinbake {

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  temp_ = path_;
  temp_ += fmt::format(".tmp-{}", getpid());
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_)
    throw OutputError(
        fmt::format("{}: cannot be written: {}", path_.string(), std::strerror(errno)));
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(temp_, ec);
}

void AtomicFile::write(const void* data, size_t size) {
  out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out_)
    throw OutputError(fmt::format("{}: write failed: {}", path_.string(), std::strerror(errno)));
}

void AtomicFile::commit() {
  out_.flush();
  out_.close();
  if (!out_)
    throw OutputError(fmt::format("{}: write failed: {}", path_.string(), std::strerror(errno)));
  std::error_code ec;
  std::filesystem::rename(temp_, path_, ec);
  if (ec)
    throw OutputError(
        fmt::format("{}: cannot be renamed into place: {}", path_.string(), ec.message()));
  committed_ = true;
}

}  // namespace skinbake
