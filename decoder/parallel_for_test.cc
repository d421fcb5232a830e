#include "decoder/parallel_for.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <new>
#include <stdexcept>
#include <thread>
#include <vector>

namespace oic {
namespace {

TEST(ParallelFor, ThreadPolicy) {
  EXPECT_EQ(ResolveThreads(1), 1u);
  EXPECT_EQ(ResolveThreads(5), 5u);
  EXPECT_EQ(ResolveThreads(1000), kMaxThreads);
  EXPECT_EQ(ResolveThreads(0), std::clamp(std::thread::hardware_concurrency(), 1u, kMaxThreads));
  EXPECT_EQ(ParallelWorkers(0, 8), 1u);
  EXPECT_EQ(ParallelWorkers(3, 8), 3u);
  EXPECT_EQ(ParallelWorkers(100, 8), 8u);
}

TEST(ParallelFor, EveryTaskOnceOnAnyThreadCount) {
  for (const unsigned threads : {0u, 1u, 2u, 7u, 64u, 500u}) {
    for (const size_t tasks : {size_t{0}, size_t{1}, size_t{5}, size_t{1000}}) {
      std::vector<std::atomic<int>> runs(tasks);
      std::vector<std::atomic<int>> by_worker(ParallelWorkers(tasks, threads));
      ASSERT_TRUE(ParallelFor(tasks, threads, [&](size_t task, size_t worker) {
                    ++runs[task];
                    ASSERT_LT(worker, by_worker.size());
                    ++by_worker[worker];
                  }).ok());
      for (size_t t = 0; t < tasks; ++t)
        EXPECT_EQ(runs[t].load(), 1) << "task " << t << ", threads " << threads;
    }
  }
}

TEST(ParallelFor, ExceptionsComeBackAsStatus) {
  for (const unsigned threads : {1u, 4u}) {
    std::atomic<int> ran{0};
    const Status oom = ParallelFor(1000000, threads, [&](size_t task, size_t) {
      ++ran;
      if (task == 10) throw std::bad_alloc();
    });
    EXPECT_EQ(oom.code(), StatusCode::kOutOfMemory) << oom.ToString();
    if (threads == 1) {
      EXPECT_EQ(ran.load(), 11);  // the handing out stopped
    }
    EXPECT_LT(ran.load(), 1000000);
  }

  const Status internal = ParallelFor(100, 3, [](size_t task, size_t) {
    if (task == 50) throw std::logic_error("broken invariant");
  });
  EXPECT_EQ(internal.code(), StatusCode::kInternal);
  EXPECT_NE(internal.message().find("broken invariant"), std::string::npos) << internal.ToString();
  EXPECT_STREQ(StatusCodeName(StatusCode::kInternal), "internal error");
  EXPECT_STREQ(StatusCodeName(StatusCode::kOutOfMemory), "out of memory");
}

}  // namespace
}  // namespace oic
