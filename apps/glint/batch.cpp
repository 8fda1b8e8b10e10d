// glint batch: a manifest's items rendered in one process, a pool of threads
// sharing their meshes; progress on standard error, a report in the output
// folder.
#include "cli.hpp"

#include "glint/batch.hpp"
#include "glint/image.hpp"
#include "platform/platform.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace glint::cli {

namespace {

std::string clock_time(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

// Items done, their rate and the time left: a bar redrawn in place on a
// terminal, a line per item elsewhere (a log keeps them all).
class Progress {
 public:
  explicit Progress(std::size_t total) : total_(total), terminal_(platform::is_terminal(stderr)) {}

  void done(const batch::Item& item, const batch::Result& r) {
    ++done_;
    const double elapsed = seconds();
    if (!terminal_) {
      const std::string what = item.output.empty() ? "line " + std::to_string(item.line) : item.output;
      std::fprintf(stderr, "glint: batch: [%zu/%zu] %s %s%s%s\n", done_, total_,
                   std::string(to_string(r.status)).c_str(), what.c_str(), r.error.empty() ? "" : ": ",
                   r.error.c_str());
      return;
    }
    if (r.status == batch::Status::failed) std::fprintf(stderr, "\r\033[Kglint: error: %s\n", r.error.c_str());
    if (done_ == total_ || elapsed - drawn_ >= 0.1 || r.status == batch::Status::failed) {
      drawn_ = elapsed;
      const int width = 30;
      const int filled = static_cast<int>(width * done_ / std::max<std::size_t>(total_, 1));
      const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0;
      std::fprintf(stderr, "\r\033[K[%s%s] %zu/%zu  %.1f items/s  %s left", std::string(filled, '#').c_str(),
                   std::string(width - filled, ' ').c_str(), done_, total_, rate,
                   rate > 0 ? clock_time(static_cast<double>(total_ - done_) / rate).c_str() : "?");
      if (done_ == total_) std::fputc('\n', stderr);
      std::fflush(stderr);
    }
  }

  void end() {
    if (terminal_ && done_ != total_) std::fputc('\n', stderr);
  }

  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::size_t total_;
  std::size_t done_ = 0;
  bool terminal_;
  double drawn_ = -1;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

int run_batch(const Flags& f) {
  namespace fs = std::filesystem;
  if (f.output.empty()) input_error("batch: -o OUTDIR is required (the folder the images go to)");
  (void)render_options(f);  // the flags' values, checked before any item runs
  if (f.up && !glint::axis_from_string(*f.up))
    input_error("--up: '" + *f.up + "' is not an axis (+X, -X, +Y, -Y, +Z, -Z)");
  if (f.view && !glint::view_from_string(*f.view))
    input_error("--view: unknown view '" + *f.view + "' (iso, front, back, left, right, top, bottom)");
  std::optional<std::pair<std::size_t, std::size_t>> part;
  if (f.shard) try {
      part = batch::parse_shard(*f.shard);
    } catch (const glint::InputError& e) {
      input_error(e.what());
    }
  const fs::path outdir(f.output);
  std::error_code ec;
  fs::create_directories(outdir, ec);
  if (!fs::is_directory(outdir, ec)) input_error(f.output + ": cannot make the output folder");
  if (!platform::writable_directory(outdir)) input_error(f.output + ": the output folder is not writable");

  const batch::Manifest manifest = batch::read_manifest(f.input, outdir);
  const std::vector<batch::Item> items =
      part ? batch::shard(manifest.items, part->first, part->second) : manifest.items;

  batch::RunOptions run;
  run.defaults.width = f.width, run.defaults.height = f.height;
  run.defaults.model = f.model, run.defaults.shading = f.shading, run.defaults.color = f.color;
  run.defaults.up = f.up, run.defaults.view = f.view, run.defaults.crease = f.crease;
  run.defaults.max_memory = render_options(f).max_memory;
  run.threads = f.threads.value_or(0);
  run.force = f.force;
  run.stop = &interrupted;
  Progress progress(items.size());
  run.on_done = [&](std::size_t i, const batch::Result& r) { progress.done(items[i], r); };
  const std::vector<batch::Result> results = batch::run(items, run);
  progress.end();
  batch::remove_stale_temporaries(items);

  const std::string shard_text = part ? std::to_string(part->first) + "/" + std::to_string(part->second) : "";
  const fs::path report = outdir / batch::report_name(part);
  glint::write_file(report, batch::report(manifest, items, results, shard_text, progress.seconds()));
  std::size_t count[4] = {};
  for (const batch::Result& r : results) ++count[static_cast<int>(r.status)];
  std::fprintf(stderr, "glint: batch: %zu ok, %zu skipped, %zu failed, %zu not run in %.2f s; report %s\n", count[0],
               count[1], count[2], count[3], progress.seconds(), report.string().c_str());
  if (interrupted) {
    std::cerr << "glint: interrupted; the items in flight were finished, the rest not run\n";
    return 130;
  }
  return count[2] > 0 ? 1 : 0;
}

}  // namespace glint::cli
