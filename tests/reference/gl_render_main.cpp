// glint_gl_render SCENE.json OUT.png [--model M] [--shading S] [--samples N] [--srgb 1]: the scene drawn by Mesa.
#include "reference/gl_reference.hpp"

#include <cstdlib>
#include <cstring>
#include <iostream>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: glint_gl_render SCENE.json OUT.png [--model M] [--shading S] [--samples N] [--srgb 1]\n";
    return 2;
  }
  try {
    glint::RenderOptions options;
    for (int i = 3; i + 1 < argc; i += 2) {
      if (!std::strcmp(argv[i], "--model")) options.model = glint::illumination_model_from_string(argv[i + 1]);
      if (!std::strcmp(argv[i], "--shading")) options.shading = glint::shading_from_string(argv[i + 1]);
      if (!std::strcmp(argv[i], "--samples")) options.samples = std::atoi(argv[i + 1]);
      if (!std::strcmp(argv[i], "--srgb")) options.srgb = std::atoi(argv[i + 1]) != 0;
    }
    const glint::Scene scene = glint::load_scene(argv[1]);
    glint::reference::GlPath path;
    glint::write_image(glint::reference::render_gl(scene, options, &path), argv[2]);
    std::cout << "drew " << argv[1] << " with Mesa (" << glint::reference::to_string(path) << ")\n";
  } catch (const glint::InputError& e) {
    std::cerr << "glint_gl_render: error: " << e.describe() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "glint_gl_render: error: " << e.what() << '\n';
    return 1;
  }
}
