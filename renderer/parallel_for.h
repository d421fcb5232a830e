// The renderer's one parallel loop (preprocessing's stages use it).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace oic {

// Runs fn(task, worker) for task in [0, tasks) on up to `threads` threads (the caller's among them); worker
// in [0, threads) names the thread, for scratch space that must not change any result.
template <class F>
void ParallelFor(size_t tasks, unsigned threads, const F& fn) {
  const size_t workers = std::min<size_t>(threads, tasks);
  if (workers <= 1) {
    for (size_t t = 0; t < tasks; ++t) fn(t, size_t{0});
    return;
  }
  std::atomic<size_t> next{0};
  auto work = [&](size_t worker) {
    for (size_t t = next.fetch_add(1); t < tasks; t = next.fetch_add(1)) fn(t, worker);
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (size_t i = 1; i < workers; ++i) pool.emplace_back(work, i);
  work(0);
  for (std::thread& t : pool) t.join();
}

}  // namespace oic
