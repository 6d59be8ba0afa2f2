#include "image/image_writer_pool.h"

#include <memory>

namespace skinbake {

ImageWriterPool::ImageWriterPool(int threads, int max_queued, int png_compression)
    : max_queued_(static_cast<size_t>(std::max(1, max_queued))), png_compression_(png_compression) {
  for (int t = 0; t < std::max(1, threads); ++t) threads_.emplace_back([this] { work(); });
}

ImageWriterPool::~ImageWriterPool() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void ImageWriterPool::rethrow_locked(std::unique_lock<std::mutex>&) {
  if (error_) {
    std::exception_ptr error = error_;
    error_ = nullptr;
    std::rethrow_exception(error);
  }
}

void ImageWriterPool::write(std::filesystem::path path, ImageFormat format, Image image,
                            bool with_depth) {
  const int level = png_compression_;
  auto shared = std::make_shared<Image>(std::move(image));
  write(path, [path, format, shared, with_depth, level] {
    return write_image(path, format, *shared, with_depth, level);
  });
}

void ImageWriterPool::write(std::filesystem::path path, std::function<WrittenFile()> task) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < max_queued_ || error_; });
  rethrow_locked(lock);
  queue_.push_back(Job{std::move(path), std::move(task)});
  changed_.notify_all();
}

void ImageWriterPool::finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return (queue_.empty() && busy_ == 0) || error_; });
  rethrow_locked(lock);
}

void ImageWriterPool::work() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return !queue_.empty() || stopping_; });
      if (queue_.empty()) return;  // stopping, nothing left
      job = std::move(queue_.front());
      queue_.pop_front();
      ++busy_;
    }
    changed_.notify_all();
    std::exception_ptr error;
    WrittenFile file;
    try {
      file = job.task();
      job.task = nullptr;  // frees the pixels before the next job
    } catch (...) {
      error = std::current_exception();
    }
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!error) written_[job.path] = file;
      --busy_;
      if (error && !error_) error_ = error;
    }
    changed_.notify_all();
  }
}

}  // namespace skinbake
