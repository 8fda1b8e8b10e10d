#include "glint/threads.hpp"

#include "util/threads.hpp"

namespace glint {

void run_on_threads(int threads, const std::function<void()>& fn) {
  Arena arena(threads);
  arena.execute(fn);
}

}  // namespace glint
