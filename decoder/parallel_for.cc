#include "decoder/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <new>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

namespace oic {

unsigned ResolveThreads(unsigned requested) {
  const unsigned threads = requested == 0 ? std::thread::hardware_concurrency() : requested;
  return std::clamp(threads, 1u, kMaxThreads);
}

size_t ParallelWorkers(size_t tasks, unsigned threads) {
  return std::max<size_t>(1, std::min<size_t>(ResolveThreads(threads), tasks));
}

namespace parallel_internal {

namespace {

// What the workers share: the next task, and the first failure (which stops the handing out).
class TaskQueue {
 public:
  explicit TaskQueue(size_t tasks) : tasks_(tasks) {}

  void Work(const void* fn, TaskFunction call, size_t worker) {
    try {
      for (size_t t = next_.fetch_add(1); t < tasks_ && !failed_.load(std::memory_order_relaxed);
           t = next_.fetch_add(1)) {
        call(fn, t, worker);
      }
    } catch (const std::bad_alloc&) {
      Fail(OutOfMemory("the system refused an allocation in a parallel task"));
    } catch (const std::exception& e) {
      Fail(Internal("an unexpected exception in a parallel task: ", e.what()));
    } catch (...) {
      Fail(Internal("an unexpected exception in a parallel task"));
    }
  }

  Status status() {
    std::lock_guard<std::mutex> lock(mutex_);
    return status_;
  }

 private:
  void Fail(Status status) noexcept {
    failed_.store(true);
    std::lock_guard<std::mutex> lock(mutex_);
    if (status_.ok()) status_ = std::move(status);
  }

  const size_t tasks_;
  std::atomic<size_t> next_{0};
  std::atomic<bool> failed_{false};
  std::mutex mutex_;
  Status status_;
};

}  // namespace

Status Run(size_t tasks, unsigned threads, const void* fn, TaskFunction call) {
  if (tasks == 0) return Status::Ok();
  TaskQueue queue(tasks);
  const size_t workers = ParallelWorkers(tasks, threads);
  std::vector<std::thread> pool;
  try {
    pool.reserve(workers - 1);
    for (size_t w = 1; w < workers; ++w)
      pool.emplace_back([&queue, fn, call, w] { queue.Work(fn, call, w); });
  } catch (const std::system_error&) {  // no more threads: the ones started (and the caller) do the rest
  } catch (const std::bad_alloc&) {
  }
  queue.Work(fn, call, 0);
  for (std::thread& t : pool) t.join();
  return queue.status();
}

}  // namespace parallel_internal

}  // namespace oic
