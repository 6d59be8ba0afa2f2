#include "cache/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "core/error.h"

namespace skinbake {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const char* what, int error) {
  throw OutputError(fmt::format("{}: {}: {}", path.string(), what, std::strerror(error)));
}

}  // namespace

namespace {

// This machine's name, as temporaries record it: shards on several machines write into one
// shared folder (NFS, a Kubernetes volume), where a pid means nothing without its host.
const std::string& host_name() {
  static const std::string name = [] {
    char buffer[256] = {};
    if (::gethostname(buffer, sizeof buffer - 1) != 0) return std::string("localhost");
    std::string host(buffer);
    for (char& c : host)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-') c = '_';
    return host.empty() ? std::string("localhost") : host;
  }();
  return name;
}

}  // namespace

std::filesystem::path temporary_name(const std::filesystem::path& path, long pid) {
  return path.parent_path() /
         fmt::format(".{}.skinbake-{}-{}.tmp", path.filename().string(), host_name(), pid);
}

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  temp_ = temporary_name(path_, getpid());
  fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(path_, "cannot be written", errno);
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (fd_ >= 0) ::close(fd_);
  ::unlink(temp_.c_str());
}

void AtomicFile::write(const void* data, size_t size) {
  const char* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd_, bytes, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(path_, "write failed", n < 0 ? errno : ENOSPC);
    bytes += n;
    size -= static_cast<size_t>(n);
    written_ += static_cast<size_t>(n);
  }
  // Write-behind: hand each 8 MB to the kernel's writeback as soon as it is written, so that the
  // disk works while the caller computes the next frames and commit()'s fsync waits only for the
  // tail. A bake of BrainStem (123 MB of PC2) waited 0.16 s in fsync without, 0.10 s with; its
  // wall time went 0.30 -> 0.27 s (median of 10 alternating runs, bench/PERFORMANCE.md "Against
  // Blender"). Smaller files (frames, passes) never reach it. Only a hint: errors are fsync's to
  // report.
  constexpr size_t kWriteBehind = size_t{8} << 20;
  if (written_ - handed_ >= kWriteBehind) {
    ::sync_file_range(fd_, static_cast<off_t>(handed_), static_cast<off_t>(written_ - handed_),
                      SYNC_FILE_RANGE_WRITE);
    handed_ = written_;
  }
}

void AtomicFile::commit() {
  if (::fsync(fd_) != 0) fail(path_, "write failed", errno);
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) fail(path_, "write failed", errno);
  if (::rename(temp_.c_str(), path_.c_str()) != 0)
    fail(path_, "cannot be renamed into place", errno);
  committed_ = true;
}

namespace {

// The pid in a temporary's name `.NAME.skinbake-HOST-PID.tmp` (or `.NAME.skinbake-PID.tmp`, as
// earlier versions wrote), or -1 when `name` is not one or belongs to another host (names in
// the folder are anyone's: parsed by hand, every length bounded).
long temporary_owner(const std::string& name) {
  static const std::string kMarker = ".skinbake-", kSuffix = ".tmp";
  if (name.size() < 2 + kMarker.size() + 1 + kSuffix.size() || name[0] != '.' ||
      name.compare(name.size() - kSuffix.size(), kSuffix.size(), kSuffix) != 0)
    return -1;
  const size_t marker = name.rfind(kMarker, name.size() - kSuffix.size());
  if (marker == std::string::npos || marker < 2) return -1;
  std::string owner =
      name.substr(marker + kMarker.size(), name.size() - kSuffix.size() - marker - kMarker.size());
  if (const size_t dash = owner.rfind('-'); dash != std::string::npos) {
    if (owner.compare(0, dash, host_name()) != 0 || dash != host_name().size()) return -1;
    owner.erase(0, dash + 1);
  }
  const std::string& digits = owner;
  if (digits.empty() || digits.size() > 9 ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    return -1;
  return std::stol(digits);
}

}  // namespace

int remove_stale_temporaries(const std::filesystem::path& folder) {
  int removed = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder.empty() ? "." : folder, ec)) {
    const long pid = temporary_owner(entry.path().filename().string());
    if (pid <= 0 || pid == getpid()) continue;
    // kill(pid, 0) fails with ESRCH only when no such process exists.
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      if (std::filesystem::remove(entry.path(), rm)) ++removed;
    }
  }
  return removed;
}

}  // namespace skinbake
