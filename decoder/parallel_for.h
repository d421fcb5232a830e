// The one way oic runs work in parallel: ParallelFor, with one thread-count policy (ResolveThreads). The
// decoder, the encoders, the renderer and the tools all use it; nothing else in oic starts a thread, apart
// from the tools' progress bar.
#pragma once

#include <cstddef>

#include "decoder/status.h"

namespace oic {

// More threads than this never pay on the work oic splits (tasks of a few milliseconds).
inline constexpr unsigned kMaxThreads = 64;

// The policy: `requested` threads, 0 meaning one per core; at least 1, at most kMaxThreads.
unsigned ResolveThreads(unsigned requested);

// The number of workers ParallelFor(tasks, threads, ...) uses at most: its `worker` argument stays below it,
// so per-worker scratch of this size is enough.
size_t ParallelWorkers(size_t tasks, unsigned threads);

namespace parallel_internal {
using TaskFunction = void (*)(const void* fn, size_t task, size_t worker);
Status Run(size_t tasks, unsigned threads, const void* fn, TaskFunction call);
}  // namespace parallel_internal

// Runs fn(task, worker) for every task in [0, tasks), handed out in order to up to ParallelWorkers(tasks,
// threads) threads, the caller's among them; `worker` names the thread, for scratch space that must not
// change any result. A thread the system cannot start leaves its share to the others (at worst the caller
// runs every task). An exception from fn stops the handing out and comes back as a status, never as an
// exception: std::bad_alloc as OutOfMemory, anything else as Internal.
template <class F>
[[nodiscard]] Status ParallelFor(size_t tasks, unsigned threads, const F& fn) {
  return parallel_internal::Run(tasks, threads, &fn, [](const void* f, size_t task, size_t worker) {
    (*static_cast<const F*>(f))(task, worker);
  });
}

}  // namespace oic
