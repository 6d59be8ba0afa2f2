#include "core/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace skinbake {
namespace {

TEST(ThreadPool, RunsEveryIndexOnceAndIsReusable) {
  ThreadPool pool(3);
  EXPECT_EQ(pool.threads(), 3);
  for (int round = 0; round < 50; ++round) {
    std::vector<std::atomic<int>> hits(1000);
    pool.run([&](std::size_t i) { ++hits[i]; }, hits.size());
    for (const auto& h : hits) ASSERT_EQ(h.load(), 1) << "round " << round;
  }
  pool.run([](std::size_t) { FAIL() << "no index to run"; }, 0);
}

TEST(ThreadPool, StartReturnsAndWaitJoinsTheJob) {
  ThreadPool pool(2);
  std::atomic<long> sum = 0;
  pool.start([&](std::size_t i) { sum += static_cast<long>(i); }, 10000);
  pool.wait();
  EXPECT_EQ(sum.load(), 10000L * 9999 / 2);
}

TEST(ThreadPool, AJobsExceptionReachesWait) {
  ThreadPool pool(2);
  std::atomic<int> ran = 0;
  EXPECT_THROW(pool.run(
                   [&](std::size_t i) {
                     ++ran;
                     if (i == 7) throw std::runtime_error("seven");
                   },
                   100),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 100);  // the other indices still ran: no half-done frame is reused
  EXPECT_NO_THROW(pool.run([](std::size_t) {}, 10));
}

}  // namespace
}  // namespace skinbake
