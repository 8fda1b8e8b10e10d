// A program built on the installed glint: load a scene, render it, write a PNG.
//   render_scene SCENE.json OUT.png [WIDTH HEIGHT]
#include <glint/render.hpp>
#include <glint/scene.hpp>
#include <glint/version.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc != 3 && argc != 5) {
    std::fprintf(stderr, "usage: %s SCENE.json OUT.png [WIDTH HEIGHT]\n", argv[0]);
    return 2;
  }
  try {
    glint::Warnings warnings;
    const glint::Scene scene = glint::load_scene(argv[1], &warnings);
    for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    glint::RenderOptions options;
    if (argc == 5) options.width = std::stoi(argv[3]), options.height = std::stoi(argv[4]);
    const glint::Image image = glint::render(scene, options);
    glint::write_image(image, argv[2]);
    std::printf("glint %s: %dx%d written to %s\n", glint::version(), image.width, image.height, argv[2]);
  } catch (const glint::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.describe().c_str());
    return 2;
  }
}
