// glint and Mesa's llvmpipe on the same scenes in the same run:
//   glint_vs_mesa [--frames N] [--rounds R] SCENE.json...
//   glint_vs_mesa --multisample [--frames N] SCENE.json...  (1 and 4 samples)
// llvmpipe draws each mesh from buffer objects uploaded once (as an OpenGL
// application keeps its meshes: reference::render_gl_timed), glint through
// one Renderer that keeps its buffers. It prints each one's mean frame time
// over N frames, the ratio, glint on one
// thread, glint's scaling (its best of R rounds on one thread over its best
// on all, the rounds going over every scene in turn; and the median of the
// rounds' own ratios) beside what frame-like jobs (arithmetic, streaming in
// each core's caches, streaming memory) got in the same rounds, and the
// pixel agreement (pixels per million differing by more than 2 levels).
// Before and after the scenes it prints the machine's own scaling on
// arithmetic, memory streaming and those frame-like jobs: yardsticks for
// glint's scaling figure.
#include "reference/gl_reference.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace {

// Keeps every floating-point unit of a core busy: 256 independent
// multiply-add chains (16 AVX-512 vectors: twice what it takes to cover the
// units' latency), vectorized for the widest SIMD the CPU has (AVX-512, AVX2,
// or SSE2), so that two threads on one core's units (two hardware threads
// of one physical core) get no more done than one. Returns the sum of every
// chain, so that none is left out.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
float busy_units(float scale, float step, int seed, int steps) {
  float a[256];
  for (int k = 0; k < 256; ++k) a[k] = 1.0f + 0.001f * float(k + seed);
  for (int i = 0; i < steps; ++i)
    for (float& x : a) x = x * scale + step;
  float sum = 0;
  for (const float x : a) sum += x;
  return sum;
}

// x[i] = x[i] * scale + step over n floats, `passes` times: independent loads
// and stores, in the same SIMD as busy_units.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
void scale_in_place(float* x, std::size_t n, float scale, float step, int passes) {
  for (int p = 0; p < passes; ++p)
    for (std::size_t i = 0; i < n; ++i) x[i] = x[i] * scale + step;
}

// One round's times (ms) of the same work on all threads and on one.
struct RoundTimes {
  double all, one;
};

// Frame-like jobs for the pool, timed as glint's frames are, each about 10
// ms on one thread: 512 tasks that keep the floating-point units busy (no
// memory); 512 tasks that each stream through their thread's own 256 KiB
// four times (held in its core's caches, as glint's tiles are); or 256
// tasks that each stream 1 MiB of a 256 MiB buffer in place (as many loads
// and stores as the memory system takes; far more than the caches hold).
// Their scaling is what perfectly parallel work of each kind gets from the
// same threads at the same moment: yardsticks for glint's.
class FrameProbe {
 public:
  enum Kind { arithmetic, cache, memory };
  FrameProbe(Kind kind, int threads)
      : kind_(kind),
        all_(threads),
        one_(1),
        data_(kind == memory  ? std::size_t{64} << 20
              : kind == cache ? cache_floats * static_cast<std::size_t>(threads)
                              : 512,
              1.0f) {}
  // One round: two jobs on all threads, then two on one.
  RoundTimes round() { return {time(all_), time(one_)}; }

 private:
  static constexpr std::size_t cache_floats = 64 << 10;  // 256 KiB a thread
  double time(tbb::task_arena& arena) {
    const auto start = std::chrono::steady_clock::now();
    arena.execute([&] { job(), job(); });
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  void job() {
    const float step = seed_, scale = 1.0f - seed_;
    if (kind_ == memory) {
      tbb::parallel_for(0, 256, [&](int task) {
        const std::size_t slice = data_.size() / 256;
        scale_in_place(&data_[slice * static_cast<std::size_t>(task)], slice, scale, step, 1);
      });
    } else if (kind_ == cache) {
      tbb::parallel_for(0, 512, [&](int) {
        const auto slot = static_cast<std::size_t>(tbb::this_task_arena::current_thread_index());
        scale_in_place(&data_[slot * cache_floats], cache_floats, scale, step, 4);
      });
    } else {
      tbb::parallel_for(0, 512,
                        [&](int task) { data_[static_cast<std::size_t>(task)] = busy_units(scale, step, task, 2500); });
    }
  }
  Kind kind_;
  tbb::task_arena all_, one_;
  std::vector<float> data_;
  volatile float seed_ = 1e-7f;  // read at run time: no loop is folded away
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Rounds of the same work on all threads and on one: the scaling of the best
// rounds, and the median of the rounds' own.
class Rounds {
 public:
  void add(RoundTimes t) {
    best_all_ = std::min(best_all_, t.all), best_one_ = std::min(best_one_, t.one);
    scalings_.push_back(t.one / t.all);
  }
  double scaling() const { return best_one_ / best_all_; }
  double median_scaling() const { return median(scalings_); }

 private:
  double best_all_ = 1e300, best_one_ = 1e300;
  std::vector<double> scalings_;
};

// The three frame probes, run in turn in each round.
struct Probes {
  static constexpr int kinds = 3;
  explicit Probes(int threads)
      : arithmetic(FrameProbe::arithmetic, threads),
        cache(FrameProbe::cache, threads),
        memory(FrameProbe::memory, threads) {}
  FrameProbe& operator[](int k) { return k == 0 ? arithmetic : k == 1 ? cache : memory; }
  FrameProbe arithmetic, cache, memory;
};

// glint on one scene: its renderers on all threads and on one, like the GL
// context each keeping its buffers from frame to frame.
class GlintBench {
 public:
  explicit GlintBench(const glint::Scene& scene) : scene_(scene) {
    all_.render(scene_, all_options_, all_image_);  // warm-up
    one_.render(scene_, one_options_, one_image_);
  }
  const glint::Image& image() const { return all_image_; }

  // Mean frame times over `frames` frames in a row on all threads (after a
  // warm-up frame, as llvmpipe's are timed: one renderer drawing frame after
  // frame, as an application draws), then on one thread likewise.
  void means(int frames) {
    frame(all_, all_options_, all_image_);
    for (int f = 0; f < frames; ++f) all_ms += frame(all_, all_options_, all_image_);
    frame(one_, one_options_, one_image_);
    for (int f = 0; f < frames; ++f) one_ms += frame(one_, one_options_, one_image_);
    all_ms /= frames, one_ms /= frames;
  }

  // One round of the scaling: two frames on all threads, two on one, the
  // faster of each pair kept (the first may find the caches holding another
  // scene), then the frame probes in the same round.
  void round(Probes& probes) {
    const double all = std::min(frame(all_, all_options_, all_image_), frame(all_, all_options_, all_image_));
    const double one = std::min(frame(one_, one_options_, one_image_), frame(one_, one_options_, one_image_));
    rounds_.add({all, one});
    for (int k = 0; k < Probes::kinds; ++k) probe_rounds_[k].add(probes[k].round());
  }
  const Rounds& rounds() const { return rounds_; }
  // Probe k's rounds (Probes' order: arithmetic, cache, memory).
  const Rounds& probe(int k) const { return probe_rounds_[k]; }

  // Each stage's best over `rounds` rounds of two frames with the stages timed
  // (one thread, all): vertex stage, setup and binning, tiles (raster and shading).
  void time_stages(int rounds) {
    for (int r = 0; r < rounds; ++r)
      for (int all_threads = 0; all_threads < 2; ++all_threads)
        for (int f = 0; f < 2; ++f) {
          glint::RenderTimings timings;
          if (all_threads)
            all_.render(scene_, all_options_, all_image_, &timings);
          else
            one_.render(scene_, one_options_, one_image_, &timings);
          const double stage[3] = {timings.geometry, timings.binning, timings.raster + timings.shading};
          for (int k = 0; k < 3; ++k) stages[all_threads][k] = std::min(stages[all_threads][k], stage[k]);
        }
  }

  double all_ms = 0, one_ms = 0;
  double stages[2][3] = {{1e300, 1e300, 1e300}, {1e300, 1e300, 1e300}};

 private:
  double frame(glint::Renderer& renderer, const glint::RenderOptions& options, glint::Image& image) {
    const auto start = std::chrono::steady_clock::now();
    renderer.render(scene_, options, image);
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  const glint::Scene& scene_;
  glint::Renderer all_, one_;
  const glint::RenderOptions all_options_{}, one_options_{.threads = 1};
  glint::Image all_image_, one_image_;
  Rounds rounds_, probe_rounds_[Probes::kinds];
};

// The machine's own scaling on `threads` threads over one, each thread running
// the same work alone (best of 5): arithmetic (busy_units: SIMD multiply-adds,
// no memory) and memory streaming (each thread scaling its own 64 MiB of
// floats in place, three passes); and the frame probes (best of 10 rounds).
struct MachineScaling {
  double arithmetic = 0, memory = 0, frames[Probes::kinds] = {};
};
MachineScaling machine_scaling(int threads) {
  volatile float seed = 1e-7f;  // read at run time: no loop below is folded away
  const auto arithmetic = [&](int t) { return busy_units(1.0f - seed, seed, t, 8000000); };
  std::vector<std::vector<float>> buffers(static_cast<std::size_t>(threads),
                                          std::vector<float>(std::size_t{16} << 20, 1.0f));
  const auto memory = [&](int t) {
    std::vector<float>& b = buffers[static_cast<std::size_t>(t)];
    scale_in_place(b.data(), b.size(), 1.0f - seed, seed, 3);
    return b[b.size() / 2];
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
  Probes probes(threads);
  Rounds rounds[Probes::kinds];
  for (int r = 0; r < 10; ++r)
    for (int k = 0; k < Probes::kinds; ++k) rounds[k].add(probes[k].round());
  for (int k = 0; k < Probes::kinds; ++k) m.frames[k] = rounds[k].scaling();
  return m;
}

void print_machine_scaling(int threads, const char* when) {
  const MachineScaling m = machine_scaling(threads);
  std::printf(
      "machine scaling %s (%d threads over 1): arithmetic %.2fx and memory %.2fx (each thread the same work), "
      "frame-like oneTBB jobs %.2fx, %.2fx and %.2fx (arithmetic, cache, memory)\n",
      when, threads, m.arithmetic, m.memory, m.frames[0], m.frames[1], m.frames[2]);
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

// Multisampling: each scene at 1 and at 4 samples, glint and llvmpipe (a 4x
// multisample framebuffer object resolved by glBlitFramebuffer), the means of
// `frames` frames; glint's two interleaved over 5 rounds (its best round each).
int multisample(const std::vector<std::string>& scenes, int frames) {
  std::printf(
      "multisampling: ms per frame at 1 and 4 samples; 4x/1x is the 4-sample frame over the 1-sample one;\n"
      "glint's are the best of 5 interleaved rounds of %d frames, llvmpipe's the mean of %d frames (buffer "
      "objects)\n",
      frames, frames);
  std::printf("%-24s %9s %9s %7s %9s %9s %7s %10s %9s\n", "scene", "glint_1x", "glint_4x", "4x/1x", "mesa_1x",
              "mesa_4x", "4x/1x", "mesa/glint", "ppm>2");
  for (const std::string& path : scenes) {
    try {
      const glint::Scene scene = glint::load_scene(path);
      double mesa[2] = {0, 0}, ours[2] = {1e300, 1e300};
      glint::Image mesa4 = glint::reference::render_gl_timed(scene, {.samples = 4}, frames, &mesa[1]);
      glint::reference::render_gl_timed(scene, {.samples = 1}, frames, &mesa[0]);
      glint::Renderer renderer;
      glint::Image image;
      for (int round = 0; round < 5; ++round)
        for (int k = 0; k < 2; ++k) {
          const glint::RenderOptions o{.samples = k ? 4 : 1};
          renderer.render(scene, o, image);  // warm-up
          const auto start = std::chrono::steady_clock::now();
          for (int f = 0; f < frames; ++f) renderer.render(scene, o, image);
          ours[k] = std::min(
              ours[k],
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / frames);
        }
      std::string name = path.substr(path.find_last_of('/') + 1);
      name = name.substr(0, name.rfind(".json"));
      std::printf("%-24s %9.2f %9.2f %6.2fx %9.2f %9.2f %6.2fx %9.1fx %9.1f\n", name.c_str(), ours[0], ours[1],
                  ours[1] / ours[0], mesa[0], mesa[1], mesa[1] / mesa[0], mesa[1] / ours[1], ppm_over(image, mesa4, 2));
      std::fflush(stdout);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "glint_vs_mesa: %s: %s\n", path.c_str(), e.what());
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 10, rounds = 20;
  bool multisampled = false;
  std::vector<std::string> scenes;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--multisample"))
      multisampled = true;
    else if (!std::strcmp(argv[i], "--frames") && i + 1 < argc)
      frames = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--rounds") && i + 1 < argc)
      rounds = std::max(1, std::atoi(argv[++i]));
    else
      scenes.emplace_back(argv[i]);
  }
  if (scenes.empty()) {
    std::fprintf(stderr, "usage: glint_vs_mesa [--multisample] [--frames N] [--rounds R] SCENE.json...\n");
    return 2;
  }
  if (multisampled) return multisample(scenes, frames);
  const char* lp = std::getenv("LP_NUM_THREADS");
  std::printf("machine: %u hardware threads; llvmpipe LP_NUM_THREADS=%s; %d frames after a warm-up\n",
              std::thread::hardware_concurrency(), lp ? lp : "(default)", frames);
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::printf(
      "times are means; mesa_ms is llvmpipe drawing each mesh from buffer objects uploaded once, arrays_ms the\n"
      "same re-sending client-side arrays every frame; ratio is glint against the faster of the two;\n"
      "%dthr/1thr is glint's best of %d rounds (each over every scene in turn, the faster of two frames) on one\n"
      "thread over its best on all, median the median of the rounds' own ratios; arith, cache and memory: the\n"
      "same (best/median) for frame-like oneTBB jobs in those rounds (SIMD multiply-adds keeping a core's\n"
      "floating-point units busy; streaming 256 KiB a thread, in its caches; streaming memory)\n",
      threads, rounds);
  print_machine_scaling(threads, "before");
  // Every scene first, with llvmpipe's frames and glint's means; then the
  // scaling rounds, each going over every scene in turn, so that a neighbour
  // busy for a stretch of the run does not decide one scene's figure.
  struct Row {
    std::string name;
    std::size_t triangles = 0;
    double mesa_ms = 0, arrays_ms = 0, ppm = 0;  // llvmpipe from buffer objects; from client arrays
    std::unique_ptr<glint::Scene> scene;
    std::unique_ptr<GlintBench> glint;
  };
  std::vector<Row> rows;
  for (const std::string& path : scenes) {
    try {
      Row row;
      row.scene = std::make_unique<glint::Scene>(glint::load_scene(path));
      for (const auto& o : row.scene->objects) row.triangles += o.mesh->triangle_count();
      const glint::Image reference = glint::reference::render_gl_timed(*row.scene, {}, frames, &row.mesa_ms);
      glint::reference::render_gl_timed(*row.scene, {}, frames, &row.arrays_ms, nullptr,
                                        glint::reference::MeshStorage::client_arrays);
      row.glint = std::make_unique<GlintBench>(*row.scene);
      row.glint->means(frames);
      row.ppm = ppm_over(row.glint->image(), reference, 2);
      row.name = path.substr(path.find_last_of('/') + 1);
      row.name = row.name.substr(0, row.name.rfind(".json"));
      rows.push_back(std::move(row));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "glint_vs_mesa: %s: %s\n", path.c_str(), e.what());
      return 1;
    }
  }
  Probes probes(threads);
  for (int r = 0; r < rounds; ++r)
    for (Row& row : rows) row.glint->round(probes);
  for (Row& row : rows) row.glint->time_stages(std::max(1, rounds / 4));

  const std::string scaling = std::to_string(threads) + "thr/1thr";
  std::printf("%-24s %9s %9s %9s %9s %8s %8s %10s %7s %12s %12s %12s %9s\n", "scene", "triangles", "mesa_ms",
              "arrays_ms", "glint_ms", "ratio", "1thr_ms", scaling.c_str(), "median", "arith", "cache", "memory",
              "ppm>2");
  for (const Row& row : rows) {
    const GlintBench& g = *row.glint;
    std::printf("%-24s %9zu %9.2f %9.2f %9.2f %7.1fx %8.2f %9.2fx %6.2fx", row.name.c_str(), row.triangles, row.mesa_ms,
                row.arrays_ms, g.all_ms, std::min(row.mesa_ms, row.arrays_ms) / g.all_ms, g.one_ms,
                g.rounds().scaling(), g.rounds().median_scaling());
    for (int k = 0; k < Probes::kinds; ++k) {
      char cell[32];
      std::snprintf(cell, sizeof cell, "%.2fx/%.2fx", g.probe(k).scaling(), g.probe(k).median_scaling());
      std::printf(" %12s", cell);
    }
    std::printf(" %9.1f\n", row.ppm);
  }
  std::printf("\nstages, best of %d rounds of two frames timed by stage (ms; 1 thread / %d):\n",
              std::max(1, rounds / 4), threads);
  std::printf("%-24s %17s %17s %17s\n", "scene", "vertex", "setup+binning", "tiles");
  for (const Row& row : rows) {
    std::printf("%-24s", row.name.c_str());
    for (int k = 0; k < 3; ++k) {
      const double one = row.glint->stages[0][k], all = row.glint->stages[1][k];
      char cell[64];
      std::snprintf(cell, sizeof cell, "%.2f/%.2f %.2fx", one, all, one / all);
      std::printf(" %17s", cell);
    }
    std::printf("\n");
  }
  print_machine_scaling(threads, "after");
}
