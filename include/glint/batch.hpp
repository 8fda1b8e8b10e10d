// Many renders in one process: a manifest of items read and checked, split
// into shards for many machines, and run on a pool of threads that share the
// meshes they load. `glint batch` and the Python module's glint.batch are
// built on it.
#pragma once

#include "glint/error.hpp"
#include "glint/render.hpp"
#include "glint/scene.hpp"

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace glint::batch {

// What an item may set, as the CLI's render flags do (its manifest key).
struct ItemOptions {
  std::optional<int> width, height;       // "width", "height"
  std::optional<int> samples;             // "samples": 1, or 4 (multisampling)
  std::optional<std::string> model;       // "model": emissive, ambient, lambert, blinn-phong, phong
  std::optional<std::string> shading;     // "shading": flat, gouraud, phong, normals
  std::optional<std::string> color;       // "color": rgb, spectral
  std::optional<std::string> up, view;    // "up", "view": a bare model's framing
  std::optional<float> crease;            // "crease": a bare model's crease angle, degrees
  std::optional<std::size_t> max_memory;  // "maxMemory": bytes ("512MiB" or a number)
};

// Whether a path names a model (rendered framed, as a bare model) rather
// than a scene file: by its extension, one of glint::model_formats().
bool is_model(const std::filesystem::path& path);

// "512MiB", "4GiB", "1024" (bytes): a size in bytes, or nothing.
std::optional<std::size_t> parse_size(std::string_view text);

// `below` filled in where `above` leaves a value unset.
ItemOptions merged(const ItemOptions& above, const ItemOptions& below);

// Sets `r`'s samples, model, shading and color from their names, as the CLI's
// flags, a manifest's options and the Python keywords give them; throws
// InputError for a value that is none of them, naming the option with
// `prefix` before it ("--" for a flag, "options." in a manifest, "" in Python).
void set_render_options(const ItemOptions& o, const std::string& prefix, RenderOptions& r);

// One render: an input (a scene file or a model) to an image.
struct Item {
  std::size_t line = 0;               // the manifest's line, 1-based
  std::string input;                  // as the manifest gives it
  std::filesystem::path input_path;   // resolved against the manifest's folder
  std::string output;                 // relative to the output folder, '/'-separated
  std::filesystem::path output_path;  // under the output folder
  std::filesystem::path outdir;       // the output folder
  ItemOptions options;
  std::vector<SceneOverride> overrides;
  std::string error;  // why the item cannot run (a malformed line, an output refused); empty: it can
};

// A manifest read: its items in order, each glob's matches sorted.
struct Manifest {
  std::filesystem::path file;
  std::filesystem::path outdir;
  std::vector<Item> items;
};

// Reads a manifest: JSON lines ({"input": ..., "output": ..., "options":
// {...}, "overrides": {"PATH": value}}) or plain lines of files and globs;
// blank lines and lines starting with '#' are skipped. Inputs are relative to
// the manifest's folder, outputs to `outdir` (a plain line's output is its
// input's path, from the manifest's folder where it is inside it, as .png).
// A line that cannot be used becomes an item with its error (and the line
// and column); an output that would leave `outdir` (absolute, `..`) or that
// another item writes is refused the same way. Throws InputError for a
// manifest that cannot be read at all: missing, not text, or without items.
Manifest read_manifest(const std::filesystem::path& manifest, const std::filesystem::path& outdir);

// The same from text in memory, named `file` (its folder the base of
// inputs); `expand` gives a glob's matches (nullptr: the file system's).
Manifest parse_manifest(std::string_view text, const std::filesystem::path& file, const std::filesystem::path& outdir,
                        const std::function<std::vector<std::string>(const std::string&)>& expand = nullptr);

// "K/N" as shard K of N (0 <= K < N); throws InputError otherwise.
std::pair<std::size_t, std::size_t> parse_shard(std::string_view text);

// Shard k of n: the items whose position in the manifest is k modulo n, so
// that n machines given the same manifest render each item exactly once.
std::vector<Item> shard(const std::vector<Item>& items, std::size_t k, std::size_t n);

// Options as a manifest's "options" object gives them; throws InputError.
ItemOptions options_from_json(std::string_view json);

// An item as one line of JSON, and back (the form Dask's tasks carry).
std::string to_json(const Item& item);
Item item_from_json(std::string_view json);

enum class Status {
  ok,       // rendered and written
  skipped,  // its output was newer than its inputs
  failed,   // an error, in Result::error
  not_run,  // stopped before it started
};
std::string_view to_string(Status status) noexcept;

struct Result {
  Status status = Status::not_run;
  double ms = 0;      // wall time of the item
  std::string error;  // a failed item's one-line error
  Warnings warnings;
};

// Meshes by file, loaded once for all the items and threads that use them.
class MeshStore {
 public:
  MeshStore();
  ~MeshStore();
  MeshStore(const MeshStore&) = delete;
  MeshStore& operator=(const MeshStore&) = delete;

  // The mesh of `path` with these normals, loaded by the first caller while
  // the others wait for it (a failure is each caller's InputError).
  std::shared_ptr<const Mesh> get(const std::filesystem::path& path, Warnings* warnings, std::size_t max_bytes,
                                  const NormalOptions& normals);
  // How many files were loaded.
  std::size_t loads() const noexcept;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Whether the item's output is at least as new as its inputs (the input
// file and the mesh files a scene names).
bool up_to_date(const Item& item);

// Renders one item (one thread; `threads` for the render's own parallel
// work, 0 for one per core) unless `force` is false and its output is newer
// than its inputs (the input file and the mesh files a scene names). The
// output is written atomically; errors are the result's, never thrown.
// `renderer`, where given, keeps its buffers for the next item.
Result run_item(const Item& item, const ItemOptions& defaults, bool force, MeshStore& meshes, int threads = 1,
                Renderer* renderer = nullptr);

struct RunOptions {
  ItemOptions defaults;                                           // where an item's options leave a value unset
  int threads = 0;                                                // items at once (0: one per core)
  bool force = false;                                             // render even where an output is up to date
  const std::atomic<bool>* stop = nullptr;                        // once true, no further item starts
  std::function<void(std::size_t index, const Result&)> on_done;  // after each item, one call at a time
};

// Runs the items, each on one thread, `threads` at a time, sharing their
// meshes; results in the items' order.
std::vector<Result> run(const std::vector<Item>& items, const RunOptions& options);

// The report: per item its line, input, output, status, time and error, and
// the counts. JSON text.
std::string report(const Manifest& manifest, const std::vector<Item>& items, const std::vector<Result>& results,
                   std::string_view shard, double seconds);

// The report's file name in the output folder: batch-report.json, or
// batch-report-K-of-N.json for a shard (so that shards can share a folder).
std::string report_name(std::optional<std::pair<std::size_t, std::size_t>> shard);

// Removes temporary files an interrupted write may have left beside the
// items' outputs (a worker killed while writing).
void remove_stale_temporaries(const std::vector<Item>& items);

}  // namespace glint::batch
