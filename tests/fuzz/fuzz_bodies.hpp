// The fuzz targets' bodies, shared by the libFuzzer targets and by the
// regression test that replays every input they ever crashed on.
#pragma once

#include "glint/batch.hpp"
#include "glint/models.hpp"
#include "glint/render.hpp"
#include "glint/texture.hpp"

#include "models/reply.hpp"
#include "session.hpp"
#include "spectral/cie_files.hpp"

#include "../scratch.hpp"

#include <hwy/targets.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace glint::fuzz {

// A folder of this process's own: the fuzzers run side by side.
inline std::filesystem::path scratch_dir(const char* name) {
  return testing::scratch_dir("glint-fuzz-" + std::string(name));
}

// Scene files through the parser and validator; meshes resolve in a folder
// that holds one small OBJ, m.obj.
inline void scene_one(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = [] {
    auto d = scratch_dir("scene");
    std::ofstream(d / "m.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n";
    return d;
  }();
  std::string text(reinterpret_cast<const char*>(data), size);
  // Leading lines "-D PATH=VALUE" are overrides, as on the command line.
  std::vector<SceneOverride> overrides;
  try {
    while (text.rfind("-D ", 0) == 0) {
      const std::size_t nl = std::min(text.find('\n'), text.size());
      overrides.push_back(parse_override(text.substr(3, nl - 3)));
      text.erase(0, std::min(nl + 1, text.size()));
    }
    parse_scene(text, dir / "fuzz.json", overrides, nullptr, std::size_t{64} << 20);
  } catch (const InputError& e) {
    (void)e.describe();
  }
}

// OBJ text through the loader and smooth normals; the mesh must be well formed.
inline void obj_one(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file = scratch_dir("obj") / "m.obj";
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const Mesh mesh = load_obj(file, nullptr, std::size_t{64} << 20);
    for (std::uint32_t i : mesh.indices)
      if (i >= mesh.positions.size()) std::abort();
    if (mesh.normals.size() != mesh.positions.size() || mesh.indices.size() % 3) std::abort();
  } catch (const InputError& e) {
    (void)e.describe();
  }
}

// Image files through the texture decoders (PNG, JPEG; 4 Mpixels at most),
// then mipmaps and a few samples of whatever decodes.
inline void image_one(const std::uint8_t* data, std::size_t size) {
  try {
    const Image image = decode_image({data, size}, "fuzz.img", std::size_t{1} << 22);
    if (image.width < 1 || image.height < 1 || image.rgb.size() != std::size_t(image.width) * image.height * 3)
      std::abort();
    const Texture texture = make_texture(image, "fuzz.img");
    if (!valid_texture(texture)) std::abort();
    std::uint8_t rgb[3];
    for (const float lod : {-1.0f, 0.5f, 3.7f, 40.0f}) sample_texture(texture, 0.3f, -7.9f, lod, rgb);
  } catch (const InputError& e) {
    (void)e.describe();
  }
}

// The whole render path on tiny images: a scene file, then a line "----",
// then the text of the OBJ it may use as "m.obj".
inline void render_one(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = scratch_dir("render");
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find("\n----\n");
  const std::string scene_text = input.substr(0, split);
  const std::string obj_text =
      split == std::string::npos ? "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n" : input.substr(split + 6);
  {
    std::ofstream out(dir / "m.obj", std::ios::binary | std::ios::trunc);
    out << obj_text;
  }
  try {
    const Scene scene = parse_scene(scene_text, dir / "s.json", nullptr, std::size_t{16} << 20);
    RenderOptions options;
    options.width = 1 + scene.width % 24;
    options.height = 1 + scene.height % 24;
    options.threads = 1;
    options.srgb = scene.height % 2 == 1;  // the sRGB encoding too, by the scene's height
    // Each of the CPU's SIMD targets, by the input's size.
    const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
    hwy::SetSupportedTargetsForTest(targets[size % targets.size()]);
    for (auto shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
      options.shading = shading;
      const Image image = render(scene, options);
      if (image.rgb.size() != std::size_t(*options.width) * std::size_t(*options.height) * 3) std::abort();
    }
  } catch (const InputError& e) {
    (void)e.describe();
  }
  hwy::SetSupportedTargetsForTest(0);
}

// The shading explorer's engine as the page drives it: a scene file (or, after
// a first line "OBJ", a model alone), then a line "----", then one operation a
// line: "set PATH=VALUE", "render VIEW SLOT", "diff A B AMPLIFY", "probe X Y",
// "lobe OBJECT THETA COSINE". Images stay tiny; errors come back as text and
// must leave a scene that still renders.
inline void explorer_one(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = scratch_dir("explorer");
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find("\n----\n");
  const std::string file = input.substr(0, split);
  std::istringstream ops(split == std::string::npos ? std::string() : input.substr(split + 6));
  web::Session s;
  if (file.rfind("OBJ\n", 0) == 0) {
    std::ofstream(dir / "m.obj", std::ios::binary | std::ios::trunc) << file.substr(4);
    (void)s.load_model((dir / "m.obj").string());
  } else {
    (void)s.load(file, (dir / "s.json").string());
  }
  const auto small = [&] {
    (void)s.set("width", "12");
    (void)s.set("height", "9");
  };
  std::string line;
  for (int n = 0; n < 16 && std::getline(ops, line); ++n) {
    std::istringstream op(line);
    std::string verb;
    op >> verb;
    if (verb == "set") {
      std::string rest;
      std::getline(op >> std::ws, rest);
      const std::size_t eq = rest.find('=');
      if (eq != std::string::npos) (void)s.set(rest.substr(0, eq), rest.substr(eq + 1));
    } else if (verb == "render") {
      std::string view;
      int slot = 0;
      op >> view >> slot;
      small();
      if (s.render(view, slot).empty() &&
          std::size_t(s.width(slot)) * std::size_t(s.height(slot)) * 3 != s.rgb(slot).size())
        std::abort();
    } else if (verb == "diff") {
      int a = 0, b = 1, amplify = 0;
      op >> a >> b >> amplify;
      (void)s.difference(a, b, 2, amplify);
    } else if (verb == "probe") {
      int x = 0, y = 0;
      op >> x >> y;
      small();
      (void)s.render("render", 0);
      (void)s.probe(x, y);
    } else if (verb == "lobe") {
      int object = 0, cosine = 0;
      float theta = 0;
      op >> object >> theta >> cosine;
      (void)s.lobe(object, theta, cosine != 0, 32);
    }
  }
  (void)s.scene();
  (void)s.values();
}

// colord-data's spectral files (CGATS text) through their reader; every set
// read must have the file's band count and a spectrum that can be sampled.
inline void spectral_one(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const spectral_io::SpectralFile f = spectral_io::parse_spectral_file(text, "fuzz.sp");
    if (f.sets.empty() || f.names.size() != f.sets.size()) std::abort();
    for (std::size_t i = 0; i < f.sets.size(); ++i) {
      if (f.sets[i].size() != f.sets[0].size()) std::abort();
      const Spectrum s = f.spectrum(i);
      for (float nm = 300.0f; nm <= 900.0f; nm += 50.0f) (void)s.at(nm);
    }
  } catch (const InputError& e) {
    (void)e.describe();
  }
}

// A batch manifest through its reader (globs match themselves, so that the
// file system stays out of it): every item either carries its error or has
// an output inside the output folder, and survives the trip through JSON
// that Dask's tasks make.
inline void manifest_one(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const batch::Manifest m = batch::parse_manifest(text, "in/fuzz.jsonl", "out",
                                                    [](const std::string& p) { return std::vector<std::string>{p}; });
    if (m.items.empty()) std::abort();
    for (const batch::Item& item : m.items) {
      if (item.error.empty()) {
        const std::string out = item.output_path.lexically_normal().generic_string();
        if (out.rfind("out/", 0) != 0 || out.find("/../") != std::string::npos) std::abort();
      }
      const batch::Item back = batch::item_from_json(batch::to_json(item));
      if (back.output != item.output || back.error != item.error || back.line != item.line ||
          back.overrides.size() != item.overrides.size())
        std::abort();
    }
    const auto [k, n] = batch::parse_shard("1/3");
    std::size_t total = 0;
    for (std::size_t i = 0; i < n; ++i) total += batch::shard(m.items, i, n).size();
    if (total != m.items.size() || k != 1) std::abort();
  } catch (const InputError& e) {
    (void)e.describe();
  }
}

// Model files through assimp: the first byte picks the format (STL, PLY,
// glTF, GLB, 3DS, COLLADA, FBX), the rest is the file. A mesh read must be
// one glint can draw: indices inside it, a normal per position, runs in order.
inline void model_one(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return;
  static constexpr const char* formats[] = {".stl", ".ply", ".gltf", ".glb", ".3ds", ".dae", ".fbx"};
  const char* ext = formats[data[0] % 7];
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const Mesh mesh = load_model_from_memory(bytes, ext, std::string("fuzz") + ext, std::size_t{256} << 20,
                                             NormalOptions{.crease_angle = 60.0f}, 1.0);
    if (mesh.normals.size() != mesh.positions.size() || mesh.indices.size() % 3 != 0) std::abort();
    for (const std::uint32_t i : mesh.indices)
      if (i >= mesh.positions.size()) std::abort();
    for (std::size_t r = 1; r < mesh.runs.size(); ++r)
      if (mesh.runs[r].first_triangle <= mesh.runs[r - 1].first_triangle) std::abort();
  } catch (const InputError& e) {
    (void)e.describe();
  }
}

// The bytes the isolated model reader sends home, as the parent reads them (a
// reader that a model file took over may send anything): a mesh that keeps
// what meshes hold, written again to the same bytes, or InputError.
inline void reply_one(const std::uint8_t* data, std::size_t size) {
  try {
    Warnings warnings;
    const Mesh mesh = detail::read_model_reply({reinterpret_cast<const char*>(data), size}, &warnings);
    if (mesh.normals.size() != mesh.positions.size() || mesh.indices.size() % 3 != 0) std::abort();
    for (const std::uint32_t i : mesh.indices)
      if (i >= mesh.positions.size()) std::abort();
    const std::string bytes = detail::write_model_reply(mesh, warnings);
    if (detail::write_model_reply(detail::read_model_reply(bytes, &warnings), {}) !=
        detail::write_model_reply(mesh, {}))
      std::abort();
  } catch (const InputError& e) {
    (void)e.describe();
  }
}

}  // namespace glint::fuzz
