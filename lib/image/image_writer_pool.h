// Encodes and writes images on worker threads, so that PNG/EXR compression does not serialize the
// GPU. The queue is bounded: write() blocks while `max_queued` images wait, keeping memory flat
// with the frame count. The first error is rethrown by write() or finish().
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "image/image_io.h"

namespace skinbake {

class ImageWriterPool {
 public:
  // PNG frames are deflated at `png_compression` (0-9).
  ImageWriterPool(int threads, int max_queued, int png_compression = kDefaultPngCompression);
  ~ImageWriterPool();  // waits for the queue; errors after finish() are dropped
  ImageWriterPool(const ImageWriterPool&) = delete;
  ImageWriterPool& operator=(const ImageWriterPool&) = delete;

  // Queues write_image(path, format, image, with_depth).
  void write(std::filesystem::path path, ImageFormat format, Image image, bool with_depth);
  // Queues any writer of the file `path` (render passes: image_io.h write_data_texture,
  // write_id_image); `task` owns what it writes.
  void write(std::filesystem::path path, std::function<WrittenFile()> task);
  // Waits until every queued image is written; rethrows the first error.
  void finish();
  // What each finished write put on disk, by path (complete after finish()).
  std::map<std::filesystem::path, WrittenFile> written() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return written_;
  }

 private:
  struct Job {
    std::filesystem::path path;
    std::function<WrittenFile()> task;
  };
  void work();
  void rethrow_locked(std::unique_lock<std::mutex>& lock);

  mutable std::mutex mutex_;
  std::map<std::filesystem::path, WrittenFile> written_;
  std::condition_variable changed_;
  std::deque<Job> queue_;
  int busy_ = 0;
  size_t max_queued_;
  int png_compression_;
  bool stopping_ = false;
  std::exception_ptr error_;
  std::vector<std::thread> threads_;
};

}  // namespace skinbake
