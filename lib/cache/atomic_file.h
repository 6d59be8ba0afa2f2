// An output file written under a temporary name beside its destination and renamed into place
// by commit(), so that an interrupted or failed write never leaves a file that looks complete.
// Every write is checked, and the data reach the disk (fsync) before the rename, so a crash or a
// power cut after commit() cannot leave a torn file under the final name either.
//
// Temporaries are named ".<name>.skinbake-<host>-<pid>.tmp" in the destination's folder:
// recognisable, hidden, and tied to the process that writes them, so that the next run into the
// same folder can remove those whose process is gone (remove_stale_temporaries), e.g. after
// kill -9. The host name keeps shards on other machines, writing into the same shared folder,
// from removing each other's temporaries.
#pragma once

#include <filesystem>
#include <string>

namespace skinbake {

class AtomicFile {
 public:
  // Creates the temporary file; throws OutputError naming `path`.
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();  // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Appends bytes; throws OutputError when the write fails (disk full, file too large, ...).
  void write(const void* data, size_t size);
  void write(const std::string& text) { write(text.data(), text.size()); }
  // fsyncs, closes and renames over `path`; throws OutputError on failure.
  void commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_, temp_;
  int fd_ = -1;
  bool committed_ = false;
  size_t written_ = 0, handed_ = 0;  // bytes written; of those, handed to writeback
};

// The temporary name AtomicFile uses for `path` in process `pid`.
std::filesystem::path temporary_name(const std::filesystem::path& path, long pid);

// Removes skinbake temporaries in `folder` whose writing process, on this host, no longer runs;
// returns how many. Other hosts' temporaries are left alone.
// A missing folder is not an error.
int remove_stale_temporaries(const std::filesystem::path& folder);

}  // namespace skinbake
