#include "glint/threads.hpp"

#include "util/threads.hpp"

#include <tbb/task_arena.h>

namespace glint {

void run_on_threads(int threads, const std::function<void()>& fn) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  execute_in(arena, fn);
}

}  // namespace glint
