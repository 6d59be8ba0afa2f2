// A fixed set of worker threads that run one indexed job at a time: job(i) for every i in
// [0, count), spread over the workers. Started once and reused, so handing a frame's work to the
// threads costs a wake-up, not a thread creation (the fast CPU skinner's frames take tens of
// microseconds).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace skinbake {

class ThreadPool {
 public:
  // `threads` workers; 0 = one per hardware thread.
  explicit ThreadPool(int threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()); }

  // Starts job(0) ... job(count - 1) on the workers and returns at once; `job` must stay valid
  // until wait(). One job at a time: start() waits for the previous one first.
  void start(std::function<void(std::size_t)> job, std::size_t count);
  // Blocks until the started job is done; rethrows the first exception a job(i) threw.
  void wait();
  // start() then wait().
  void run(std::function<void(std::size_t)> job, std::size_t count);

 private:
  void work();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::function<void(std::size_t)> job_;
  std::size_t count_ = 0, next_ = 0, finished_ = 0;
  unsigned long generation_ = 0;
  bool stopping_ = false;
  std::exception_ptr error_;
};

}  // namespace skinbake
