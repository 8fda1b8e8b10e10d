// glint and Mesa's llvmpipe on the same scenes in the same run:
//   glint_vs_mesa [--frames N] SCENE.json...
// prints each one's frame time, the ratio, glint on one thread, glint's
// scaling (its best round on one thread over its best round on all), and the
// pixel agreement (pixels per million differing by more than 2 levels).
// Before and after the scenes it prints the machine's own scaling on two
// threads-apart workloads, the ceiling that glint's scaling figure meets.
#include "reference/gl_reference.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

// glint's mean frame time on all threads and on one, measured in alternating
// rounds so that a busy neighbour slows both alike; and each one's best round,
// for the scaling figure, so that a neighbour busy in one round (which slows
// two threads more than one) does not decide it.
struct GlintTimes {
  double all_ms = 0, one_ms = 0;
  double best_all_ms = 1e300, best_one_ms = 1e300;
};
GlintTimes glint_ms(const glint::Scene& scene, int frames, glint::Image* all, glint::Image* one) {
  glint::Renderer all_renderer, one_renderer;  // like the GL context, each keeps its buffers between frames
  const glint::RenderOptions all_options{}, one_options{.threads = 1};
  all_renderer.render(scene, all_options, *all);  // warm-up
  one_renderer.render(scene, one_options, *one);
  const auto time = [&](glint::Renderer& renderer, const glint::RenderOptions& options, glint::Image* image, int n) {
    const auto start = std::chrono::steady_clock::now();
    for (int f = 0; f < n; ++f) renderer.render(scene, options, *image);
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  };
  // Rounds of two frames: a neighbour's bursts (which slow two threads more
  // than one) then spare some round of each.
  const int rounds = std::max(1, frames / 2);
  GlintTimes t;
  for (int r = 0; r < rounds; ++r) {
    const int n = frames / rounds + (r < frames % rounds ? 1 : 0);
    if (n == 0) continue;
    const double all_round = time(all_renderer, all_options, all, n), one_round = time(one_renderer, one_options, one, n);
    t.all_ms += all_round, t.one_ms += one_round;
    t.best_all_ms = std::min(t.best_all_ms, all_round / n), t.best_one_ms = std::min(t.best_one_ms, one_round / n);
  }
  t.all_ms /= frames, t.one_ms /= frames;
  return t;
}

// How much faster `threads` threads get through work than one, each thread
// running the same work alone (best of 5): the machine's own scaling, for
// arithmetic (independent float multiply-adds, no memory) and for memory
// streaming (each thread reading and writing 64 MiB of its own).
struct MachineScaling {
  double arithmetic = 0, memory = 0, frames = 0;
};
MachineScaling machine_scaling(int threads) {
  volatile float seed = 1e-7f;  // read at run time: no loop below is folded away
  const auto arithmetic = [&](int t) {
    float a[64];  // enough independent chains to keep every floating-point unit busy
    const float step = seed, scale = 1.0f - seed;
    for (int k = 0; k < 64; ++k) a[k] = 1.0f + 0.001f * float(k + t);
    for (int i = 0; i < 12000000; ++i)
      for (float& x : a) x = x * scale + step;
    float sum = 0;
    for (const float x : a) sum += x;
    return sum;
  };
  std::vector<std::vector<float>> buffers(static_cast<std::size_t>(threads),
                                          std::vector<float>(std::size_t{16} << 20, 1.0f));
  const auto memory = [&](int t) {
    float sum = 0;
    for (int pass = 0; pass < 3; ++pass)
      for (float& x : buffers[static_cast<std::size_t>(t)]) sum += x, x = sum * 1e-9f;
    return sum;
  };
  const auto best_ms = [&](auto work, int n) {
    double best = 1e300;
    for (int rep = 0; rep < 5; ++rep) {
      std::vector<float> sink(static_cast<std::size_t>(n));
      const auto start = std::chrono::steady_clock::now();
      std::vector<std::thread> pool;
      for (int t = 0; t < n; ++t) pool.emplace_back([&, t] { sink[static_cast<std::size_t>(t)] = work(t); });
      for (std::thread& th : pool) th.join();
      best =
          std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      if (sink[0] == 12345.0f) std::printf(" ");  // keeps the work
    }
    return best;
  };
  MachineScaling m;
  const double a1 = best_ms(arithmetic, 1), an = best_ms(arithmetic, threads);
  const double m1 = best_ms(memory, 1), mn = best_ms(memory, threads);
  m.arithmetic = threads * a1 / an;
  m.memory = threads * m1 / mn;
  // Frame-like: a fixed job of 512 tasks of arithmetic (about 10 ms on one
  // thread, no memory) through oneTBB, timed as glint is, in alternating
  // rounds of two jobs on all threads and on one, best of each: the scaling
  // that perfectly parallel work gets with the same thread pool and method.
  tbb::task_arena all(threads), one(1);
  std::vector<float> sums(512);
  const auto job = [&] {
    tbb::parallel_for(0, 512, [&](int task) {
      float a[16];
      const float step = seed, scale = 1.0f - seed;
      for (int k = 0; k < 16; ++k) a[k] = 1.0f + 0.001f * float(k + task);
      for (int i = 0; i < 12000; ++i)
        for (float& x : a) x = x * scale + step;
      sums[static_cast<std::size_t>(task)] = a[0] + a[15];
    });
  };
  const auto round_ms = [&](tbb::task_arena& arena) {
    const auto start = std::chrono::steady_clock::now();
    arena.execute([&] { job(), job(); });
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  };
  double best_all = 1e300, best_one = 1e300;
  for (int r = 0; r < 10; ++r)
    best_all = std::min(best_all, round_ms(all)), best_one = std::min(best_one, round_ms(one));
  m.frames = best_one / best_all;
  return m;
}

void print_machine_scaling(int threads, const char* when) {
  const MachineScaling m = machine_scaling(threads);
  std::printf(
      "machine scaling %s (%d threads over 1): arithmetic %.2fx and memory %.2fx (each thread the same work), "
      "frame-like oneTBB jobs %.2fx\n",
      when, threads, m.arithmetic, m.memory, m.frames);
  std::fflush(stdout);
}

double ppm_over(const glint::Image& a, const glint::Image& b, int tolerance) {
  std::size_t over = 0;
  const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
  for (std::size_t p = 0; p < n; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(a.rgb[3 * p + c]) - int(b.rgb[3 * p + c])));
    over += worst > tolerance;
  }
  return 1e6 * double(over) / double(n);
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 10;
  std::vector<std::string> scenes;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc)
      frames = std::max(1, std::atoi(argv[++i]));
    else
      scenes.emplace_back(argv[i]);
  }
  if (scenes.empty()) {
    std::fprintf(stderr, "usage: glint_vs_mesa [--frames N] SCENE.json...\n");
    return 2;
  }
  const char* lp = std::getenv("LP_NUM_THREADS");
  std::printf("machine: %u hardware threads; llvmpipe LP_NUM_THREADS=%s; %d frames after a warm-up\n",
              std::thread::hardware_concurrency(), lp ? lp : "(default)", frames);
  std::printf(
      "times are means; 2thr/1thr is glint's best of %d alternating rounds on one thread over its best on all\n",
      std::max(1, frames / 2));
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  print_machine_scaling(threads, "before");
  std::printf("%-24s %9s %9s %9s %8s %8s %10s %9s\n", "scene", "triangles", "mesa_ms", "glint_ms", "ratio", "1thr_ms",
              "2thr/1thr", "ppm>2");
  for (const std::string& path : scenes) {
    try {
      const glint::Scene scene = glint::load_scene(path);
      std::size_t triangles = 0;
      for (const auto& o : scene.objects) triangles += o.mesh->triangle_count();
      double mesa = 0;
      const glint::Image reference = glint::reference::render_gl_timed(scene, {}, frames, &mesa);
      glint::Image ours, single;
      const GlintTimes times = glint_ms(scene, frames, &ours, &single);
      const double fast = times.all_ms, one = times.one_ms;
      std::string name = path.substr(path.find_last_of('/') + 1);
      name = name.substr(0, name.rfind(".json"));
      std::printf("%-24s %9zu %9.2f %9.2f %7.1fx %8.2f %9.2fx %9.1f\n", name.c_str(), triangles, mesa, fast,
                  mesa / fast, one, times.best_one_ms / times.best_all_ms, ppm_over(ours, reference, 2));
      std::fflush(stdout);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "glint_vs_mesa: %s: %s\n", path.c_str(), e.what());
      return 1;
    }
  }
  print_machine_scaling(threads, "after");
}
