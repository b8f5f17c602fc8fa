// Parallel loops over an index range, for every module (renderer, detection, DICOM loading,
// phantoms): oneTBB's parallel_for (in an arena of `threads` when > 0). In ThreadSanitizer
// builds plain std::threads take indices from an atomic counter instead, because Debian's oneTBB
// is not instrumented and TSan would not see its synchronisation (every tile would be reported
// as a race). An exception thrown by `fn` is rethrown to the caller in both.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__SANITIZE_THREAD__)
#define IDV_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define IDV_TSAN 1
#endif
#endif

#ifndef IDV_TSAN
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace idv {

/// How many threads a parallel loop started here may use (the current arena's, in TBB).
inline int parallelThreads() {
#ifndef IDV_TSAN
  return tbb::this_task_arena::max_concurrency();
#else
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
#endif
}

template <typename Index, typename Fn>
void parallelFor(Index begin, Index end, Fn fn, int threads = 0) {
  if (end <= begin) {
    return;
  }
#ifndef IDV_TSAN
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute([&] { tbb::parallel_for(begin, end, fn); });
  } else {
    tbb::parallel_for(begin, end, fn);
  }
#else
  const int n = threads > 0 ? threads : parallelThreads();
  std::atomic<Index> next{begin};
  std::exception_ptr error;
  std::mutex errorMutex;
  auto work = [&] {
    for (Index i = next++; i < end; i = next++) {
      try {
        fn(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(errorMutex);
        if (!error) {
          error = std::current_exception();
        }
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) {
    pool.emplace_back(work);
  }
  work();
  for (std::thread& t : pool) {
    t.join();
  }
  if (error) {
    std::rethrow_exception(error);
  }
#endif
}

/// parallelFor over chunks: fn(lo, hi) for consecutive sub-ranges [lo, hi) that tile
/// [begin, end), so a body can keep scratch buffers (or a rolling window) across the indices of
/// its chunk. oneTBB's blocked_range chunks; in ThreadSanitizer builds about four chunks per
/// thread, handed out in order.
template <typename Index, typename Fn>
void parallelForChunks(Index begin, Index end, Fn fn, int threads = 0) {
  if (end <= begin) {
    return;
  }
#ifndef IDV_TSAN
  const auto body = [&] {
    tbb::parallel_for(tbb::blocked_range<Index>(begin, end),
                      [&](const tbb::blocked_range<Index>& r) { fn(r.begin(), r.end()); });
  };
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute(body);
  } else {
    body();
  }
#else
  const int n = threads > 0 ? threads : parallelThreads();
  const Index count = end - begin;
  const Index chunk = std::max<Index>(Index{1}, count / static_cast<Index>(4 * n));
  const Index chunks = (count + chunk - 1) / chunk;
  parallelFor(
      Index{0}, chunks,
      [&](Index c) {
        const Index lo = begin + c * chunk;
        fn(lo, std::min<Index>(end, lo + chunk));
      },
      threads);
#endif
}

}  // namespace idv
