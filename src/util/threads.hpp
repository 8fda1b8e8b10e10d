// Thread arenas of any size: oneTBB's pool keeps to the core count unless it
// is let grow, and then warns that an arena's extra threads are ignored.
#pragma once

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <optional>
#include <utility>

namespace glint {

// Runs fn in `arena`, the pool let grow to the arena's size while it runs.
template <class Fn>
void execute_in(tbb::task_arena& arena, Fn&& fn) {
  std::optional<tbb::global_control> pool;
  if (arena.max_concurrency() > tbb::info::default_concurrency())
    pool.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(arena.max_concurrency()));
  arena.execute(std::forward<Fn>(fn));
}

}  // namespace glint
