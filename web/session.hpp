// The shading explorer's engine: one scene, kept as its JSON document, with
// the renders, terms, comparisons, probe and BRDF lobe the page shows. The
// WebAssembly bindings (bindings.cpp) hand it to JavaScript; the native build
// fuzzes it (tests/fuzz/fuzz_explorer.cpp).
//
// Every change is an override at a JSON path (as `glint render -D`),
// validated by the library before it is kept, so the document always reads
// back as the scene on screen and a saved copy renders the same pixels with
// `glint render`. Errors are returned as the CLI's one-line messages, and
// leave everything as it was.
#pragma once

#include "glint/render.hpp"
#include "glint/scene.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace glint::web {

class Session {
 public:
  // Reads a scene file's text; `file` names it in errors and is the base of
  // its relative paths. Returns "" or the one-line error; on an error the
  // scene stays as it was.
  std::string load(const std::string& text, const std::string& file);

  // A model alone (an OBJ, with its MTL beside it), framed as `glint render
  // model.obj` frames it.
  std::string load_model(const std::string& file);

  // Sets the value (JSON text, or a bare string) at a JSON path, as `-D`
  // does. Returns "" or the one-line error; on an error nothing changes.
  std::string set(const std::string& path, const std::string& value);

  // The current scene file, and what the view's JSON is relative to.
  std::string scene() const;
  std::string file() const { return file_; }

  // Renders `view` into image slot `slot` (0 to 7): "render" (the scene),
  // a term's name (emission, ambient-global, ambient-lights, diffuse,
  // specular: each as `glint terms` draws it alone), or "KEY=VALUE" (the
  // scene with one more override, for comparing two settings). Returns ""
  // or the one-line error; ms() is the render's time.
  std::string render(const std::string& view, int slot);

  // glint compare's amplified difference of slots a and b, into slot `out`
  // (amplify 0: the largest power of two up to 64 that keeps it in range).
  // Returns {"max", "pixels", "amplify"} as JSON text, or the error.
  std::string difference(int a, int b, int out, int amplify);

  // Slot i as RGBA bytes (valid until the next call) or as RGB.
  const std::vector<std::uint8_t>& rgba(int slot);
  const std::vector<std::uint8_t>& rgb(int slot) const { return image(slot).rgb; }
  int width(int slot) const { return image(slot).width; }
  int height(int slot) const { return image(slot).height; }
  double ms() const { return ms_; }
  // The last render's stages in milliseconds ({"geometry", "binning", "raster", "shading"}), as JSON text.
  std::string timings() const;

  // The pixel probe at (x, y) of the last "render" view, as JSON text.
  std::string probe(int x, int y) const;

  // Every value of the current scene, defaults included (the controls show them).
  std::string values() const;

  // The BRDF lobe of object i's front material in the plane of incidence,
  // as `glint brdf` plots it: f_r at `steps` + 1 angles theta_out from -90 to
  // 90 degrees, per channel, with w_in at theta_in degrees on the left
  // (N = +y). With `cosine`, times N.L.
  std::string lobe(int object, float theta_in, bool cosine, int steps) const;

 private:
  // Slot i; InputError for a slot past the eight there are.
  Image& image(int slot);
  const Image& image(int slot) const;
  Scene read(const nlohmann::json& doc, const std::string& file, MeshCache& cache) const;

  void commit(nlohmann::json doc, std::string file, Scene scene, MeshCache cache);

  nlohmann::json doc_ = nlohmann::json::object();
  std::string file_;
  Scene scene_;
  mutable MeshCache cache_;
  Renderer renderer_;
  std::array<Image, 8> images_;
  Image probe_image_;  // the last render of the scene itself
  std::vector<std::uint8_t> rgba_;
  double ms_ = 0;
  RenderTimings timings_;
};

// glint's version, and the material presets (name, description, material) as JSON text.
std::string version();
std::string presets();

}  // namespace glint::web
