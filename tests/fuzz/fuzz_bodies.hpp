// The fuzz targets' bodies, shared by the libFuzzer targets and by the
// regression test that replays every input they ever crashed on.
#pragma once

#include "glint/render.hpp"

#include "../scratch.hpp"

#include <cstdint>
#include <cstdlib>
#include <fstream>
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
    for (auto shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
      options.shading = shading;
      const Image image = render(scene, options);
      if (image.rgb.size() != std::size_t(*options.width) * std::size_t(*options.height) * 3) std::abort();
    }
  } catch (const InputError& e) {
    (void)e.describe();
  }
}

}  // namespace glint::fuzz
