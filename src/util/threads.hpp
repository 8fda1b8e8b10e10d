// glint's parallel work, in one place: thread arenas of any size and the
// loops the stages run in them. Built on oneTBB where GLINT_THREADS is on; with
// it off (WebAssembly, embedding) every loop runs in order on the calling
// thread, and the results are the same: no stage's output depends on how its
// work was split.
#pragma once

#if GLINT_THREADS
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <optional>
#endif

#include <cstddef>
#include <exception>
#include <utility>

namespace glint {

// Threads glint's parallel work gets where it runs now (1 without threads).
inline int current_concurrency() noexcept {
#if GLINT_THREADS
  return tbb::this_task_arena::max_concurrency();
#else
  return 1;
#endif
}

// A set of worker threads that parallel work runs on; `threads` 0 means one
// per core. oneTBB's pool keeps to the core count unless it is let grow, and
// then warns that an arena's extra threads are ignored: execute lets it grow
// to the arena's size while it runs.
class Arena {
 public:
  explicit Arena(int threads) noexcept : threads_(threads) {}
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;

  // The threads asked for (0: one per core).
  int threads() const noexcept { return threads_; }

  // Runs fn with the parallel work inside it on this arena's threads.
  template <class Fn>
  void execute(Fn&& fn) {
#if GLINT_THREADS
    std::optional<tbb::global_control> pool;
    if (arena_.max_concurrency() > tbb::info::default_concurrency())
      pool.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(arena_.max_concurrency()));
    arena_.execute(std::forward<Fn>(fn));
#else
    std::forward<Fn>(fn)();
#endif
  }

 private:
  int threads_;
#if GLINT_THREADS
  tbb::task_arena arena_{threads_ > 0 ? threads_ : tbb::task_arena::automatic};
#endif
};

// fn(b, e) over subranges of [begin, end) of at least about `grain` items,
// split as the scheduler sees fit.
template <class Fn>
void parallel_ranges(std::size_t begin, std::size_t end, std::size_t grain, Fn&& fn) {
#if GLINT_THREADS
  tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) { fn(r.begin(), r.end()); });
#else
  (void)grain;
  if (begin < end) fn(begin, end);
#endif
}

// fn(i) for each i in [begin, end), each its own task: for items of widely
// different cost, such as tiles.
template <class Fn>
void parallel_each(std::size_t begin, std::size_t end, Fn&& fn) {
#if GLINT_THREADS
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(begin, end, 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) fn(i);
      },
      tbb::simple_partitioner());
#else
  for (std::size_t i = begin; i < end; ++i) fn(i);
#endif
}

// Tasks run beside the calling thread's own work; wait() rethrows the first
// exception a task threw. Without threads each task runs when it is given.
class TaskGroup {
 public:
  template <class Fn>
  void run(Fn&& fn) {
#if GLINT_THREADS
    group_.run(std::forward<Fn>(fn));
#else
    try {
      fn();
    } catch (...) {
      if (!error_) error_ = std::current_exception();
    }
#endif
  }
  void wait() {
#if GLINT_THREADS
    group_.wait();
#else
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
#endif
  }

 private:
#if GLINT_THREADS
  tbb::task_group group_;
#else
  std::exception_ptr error_;
#endif
};

}  // namespace glint
