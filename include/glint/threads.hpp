// How many threads glint's parallel work (loading, rendering, encoding) gets.
#pragma once

#include <functional>

namespace glint {

// Runs fn with glint's parallel work inside it on `threads` threads (one per
// core where 0; more than the cores is allowed); rethrows what fn throws.
// Renders take RenderOptions::threads instead.
void run_on_threads(int threads, const std::function<void()>& fn);

}  // namespace glint
