// glint._glint, the compiled half of the Python module: scenes loaded once,
// renders with the GIL released and Ctrl-C heard, images that numpy reads in
// place, the pixel probe, the BRDF plot, and the library's InputError as
// glint.InputError. glint/__init__.py is the module's face; this file stays
// close to the C++ API.
#include "glint/batch.hpp"
#include "glint/image.hpp"
#include "glint/models.hpp"
#include "glint/render.hpp"
#include "glint/scene.hpp"
#include "glint/shading.hpp"
#include "glint/terms.hpp"
#include "glint/threads.hpp"
#include "glint/version.hpp"
#include "render/probe.hpp"
#if GLINT_PYTHON_TEACH
#include "glint/teach/lobe.hpp"
#endif

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace py = pybind11;

namespace {

// An 8-bit RGBA image, rows top-down: what numpy.asarray sees, in place.
struct PyImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;

  explicit PyImage(const glint::Image& image) : width(image.width), height(image.height) {
    const std::size_t n = static_cast<std::size_t>(width) * height;
    rgba.resize(4 * n);
    for (std::size_t i = 0; i < n; ++i) {
      rgba[4 * i] = image.rgb[3 * i];
      rgba[4 * i + 1] = image.rgb[3 * i + 1];
      rgba[4 * i + 2] = image.rgb[3 * i + 2];
      rgba[4 * i + 3] = image.alpha.empty() ? 255 : image.alpha[i];
    }
  }

  // Back to the library's image: an alpha channel only where some pixel is not opaque.
  glint::Image to_image() const {
    glint::Image image;
    image.width = width, image.height = height;
    const std::size_t n = static_cast<std::size_t>(width) * height;
    image.rgb.resize(3 * n);
    bool opaque = true;
    for (std::size_t i = 0; i < n; ++i) {
      image.rgb[3 * i] = rgba[4 * i], image.rgb[3 * i + 1] = rgba[4 * i + 1], image.rgb[3 * i + 2] = rgba[4 * i + 2];
      opaque = opaque && rgba[4 * i + 3] == 255;
    }
    if (!opaque) {
      image.alpha.resize(n);
      for (std::size_t i = 0; i < n; ++i) image.alpha[i] = rgba[4 * i + 3];
    }
    return image;
  }
};

// A loaded scene, and the name its errors carry where the library's error names no file.
struct PyScene {
  glint::Scene scene;
  std::string source;  // the path given, or "" for text and dicts
};

// Options as the Python functions take them.
struct PyOptions {
  std::optional<int> width, height, threads, samples;
  bool srgb = false;
  std::optional<std::string> model, shading, color;
  std::size_t max_memory = std::size_t{4} << 30;
};

glint::RenderOptions render_options(const PyOptions& o) {
  glint::RenderOptions r;
  r.width = o.width, r.height = o.height;
  for (const auto& [name, value] : {std::pair{"width", o.width}, std::pair{"height", o.height}})
    if (value && (*value < 1 || *value > (1 << 20)))
      throw glint::InputError("", std::string(name) + " must be in [1, 1048576], found " + std::to_string(*value));
  if (o.threads && *o.threads < 0) throw glint::InputError("", "threads must be 0 (one per core) or more");
  glint::batch::ItemOptions names;
  names.samples = o.samples, names.model = o.model, names.shading = o.shading, names.color = o.color;
  glint::batch::set_render_options(names, "", r);
  r.srgb = o.srgb;
  r.threads = o.threads.value_or(0);
  r.max_memory = o.max_memory;
  return r;
}

// Ctrl-C while C++ works: the work runs on a thread of its own with the GIL
// released, and this thread wakes every 50 ms to let Python see its signals.
// A KeyboardInterrupt sets `cancel` (the render throws Cancelled soon after)
// and is raised once the work has stopped.
template <class Fn>
auto run_interruptible(std::atomic<bool>& cancel, Fn fn) -> decltype(fn()) {
  using Result = decltype(fn());
  std::optional<Result> result;
  std::exception_ptr error;
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        result.emplace(fn());
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard lock(m);
      done = true;
      cv.notify_one();
    });
    std::unique_lock lock(m);
    while (!done) {
      if (cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) break;
      lock.unlock();
      if (!interrupted) {
        py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) interrupted = true, cancel.store(true);
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (interrupted) throw py::error_already_set();  // the KeyboardInterrupt (or what a handler raised)
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

std::vector<glint::SceneOverride> overrides_of(const std::vector<std::pair<std::string, std::string>>& pairs) {
  std::vector<glint::SceneOverride> out;
  for (const auto& [path, value] : pairs) out.push_back({path, value});
  return out;
}

// An array argument as a C-contiguous array of T, or an InputError at `path`.
template <class T>
py::array_t<T, py::array::c_style | py::array::forcecast> array_of(const py::handle& value, const std::string& path,
                                                                   const char* what, bool integers,
                                                                   py::ssize_t columns = 3) {
  py::array a = py::array::ensure(value);
  if (!a) throw glint::InputError("", std::string("expected ") + what + " as an array", 0, 0, path);
  const char kind = a.dtype().kind();
  if (integers ? (kind != 'i' && kind != 'u') : (kind != 'f' && kind != 'i' && kind != 'u'))
    throw glint::InputError(
        "", std::string("expected ") + what + ", found an array of dtype " + py::str(a.dtype()).cast<std::string>(), 0,
        0, path);
  if (a.ndim() != 2 || a.shape(1) != columns) {
    std::ostringstream shape;
    shape << "expected " << what << " of shape (N, " << columns << "), found shape (";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape << (d ? ", " : "") << a.shape(d);
    shape << ")";
    throw glint::InputError("", shape.str(), 0, 0, path);
  }
  // The kind is checked above: a cast here only narrows (float64 to float32, uint64 to int64).
  auto out = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!out) throw py::error_already_set();
  return out;
}

// A mesh from numpy arrays: positions N x 3, normals N x 3 (optional: smooth
// normals are computed), colors N x 3 (optional: vertex colors, rgb),
// texcoords N x 2 (optional: texture coordinates s, t), indices M x 3 of
// counter-clockwise triangles.
std::shared_ptr<const glint::Mesh> mesh_of(const py::dict& arrays, const std::string& path, std::size_t max_bytes) {
  for (const auto& [key, value] : arrays) {
    const std::string k = py::str(key);
    if (k != "positions" && k != "normals" && k != "colors" && k != "texcoords" && k != "indices")
      throw glint::InputError(
          "", "unknown key '" + k + "' (a mesh of arrays has positions, normals, colors, texcoords, indices)", 0, 0,
          path + "." + k);
  }
  for (const char* key : {"positions", "indices"})
    if (!arrays.contains(key))
      throw glint::InputError("", std::string("missing key '") + key + "' of a mesh of arrays", 0, 0, path);
  const auto positions = array_of<float>(arrays["positions"], path + ".positions", "positions", false);
  const auto indices = array_of<std::int64_t>(arrays["indices"], path + ".indices", "triangle indices", true);
  const std::size_t n = static_cast<std::size_t>(positions.shape(0));
  const std::size_t m = static_cast<std::size_t>(indices.shape(0));
  if (n * 24 + m * 12 > max_bytes)
    throw glint::InputError("", "mesh of " + std::to_string(n) + " vertices exceeds the memory allowed", 0, 0, path);
  auto mesh = std::make_shared<glint::Mesh>();
  mesh->positions.resize(n);
  const float* p = positions.data();
  for (std::size_t i = 0; i < n; ++i) {
    mesh->positions[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
    if (!std::isfinite(p[3 * i]) || !std::isfinite(p[3 * i + 1]) || !std::isfinite(p[3 * i + 2]))
      throw glint::InputError("", "position " + std::to_string(i) + " is not finite", 0, 0, path + ".positions");
  }
  mesh->indices.resize(3 * m);
  const std::int64_t* t = indices.data();
  for (std::size_t k = 0; k < 3 * m; ++k) {
    if (t[k] < 0 || static_cast<std::uint64_t>(t[k]) >= n)
      throw glint::InputError("",
                              "index " + std::to_string(t[k]) + " of triangle " + std::to_string(k / 3) +
                                  " is not a vertex (there are " + std::to_string(n) + ")",
                              0, 0, path + ".indices");
    mesh->indices[k] = static_cast<std::uint32_t>(t[k]);
  }
  // An optional N x 3 array of `key`, one row (a `what`) per position; or none.
  using Rows = py::array_t<float, py::array::c_style | py::array::forcecast>;
  const auto per_vertex = [&](const char* key, const std::string& what,
                              py::ssize_t columns = 3) -> std::optional<Rows> {
    if (!arrays.contains(key) || arrays[key].is_none()) return std::nullopt;
    auto a = array_of<float>(arrays[key], path + "." + key, key, false, columns);
    if (static_cast<std::size_t>(a.shape(0)) != n)
      throw glint::InputError(
          "", "expected one " + what + " per position (" + std::to_string(n) + "), found " + std::to_string(a.shape(0)),
          0, 0, path + "." + key);
    return a;
  };
  if (const auto normals = per_vertex("normals", "normal")) {
    const float* q = normals->data();
    mesh->normals.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const glint::Vec3 v{q[3 * i], q[3 * i + 1], q[3 * i + 2]};
      const float len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
      if (!(len > 0.0f) || !std::isfinite(len))
        throw glint::InputError("", "normal " + std::to_string(i) + " is zero or not finite", 0, 0, path + ".normals");
      mesh->normals[i] = v / len;
    }
  } else {
    glint::compute_smooth_normals(*mesh);
  }
  if (const auto colors = per_vertex("colors", "color")) {
    const float* c = colors->data();
    mesh->colors.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      mesh->colors[i] = {c[3 * i], c[3 * i + 1], c[3 * i + 2]};
      if (!std::isfinite(c[3 * i]) || !std::isfinite(c[3 * i + 1]) || !std::isfinite(c[3 * i + 2]))
        throw glint::InputError("", "color " + std::to_string(i) + " is not finite", 0, 0, path + ".colors");
    }
  }
  if (const auto texcoords = per_vertex("texcoords", "texture coordinate", 2)) {
    const float* c = texcoords->data();
    mesh->texcoords.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      mesh->texcoords[i] = {c[2 * i], c[2 * i + 1]};
      if (!std::isfinite(c[2 * i]) || !std::isfinite(c[2 * i + 1]))
        throw glint::InputError("", "texture coordinate " + std::to_string(i) + " is not finite", 0, 0,
                                path + ".texcoords");
    }
  }
  return mesh;
}

// Loads a scene: `kind` "path" (a scene file, or a model by its extension) or
// "text" (scene JSON named `name` in errors, relative paths from the working
// directory). `meshes` maps object indices to meshes of arrays; those objects
// stand in the JSON as a placeholder shape.
std::shared_ptr<PyScene> load(const std::string& kind, const std::string& source, const std::string& name,
                              const std::vector<std::pair<std::string, std::string>>& overrides,
                              const std::map<std::size_t, py::dict>& meshes, std::size_t max_memory, int threads) {
  auto out = std::make_shared<PyScene>();
  const auto o = overrides_of(overrides);
  // Each: the arrays, and whether the object names a material and a back material.
  struct Arrays {
    std::shared_ptr<const glint::Mesh> mesh;
    bool material, back_material;
  };
  std::map<std::size_t, Arrays> arrays;
  for (const auto& [index, entry] : meshes)
    arrays[index] = {
        mesh_of(entry["arrays"].cast<py::dict>(), "objects[" + std::to_string(index) + "].mesh", max_memory),
        entry["material"].cast<bool>(), entry["backMaterial"].cast<bool>()};
  py::gil_scoped_release release;
  glint::MeshCache cache = glint::model_mesh_cache();  // a scene's meshes in any format glint reads
  glint::run_on_threads(threads, [&] {
    if (kind == "path") {
      out->source = source;
      if (glint::batch::is_model(source)) {
        if (!o.empty())
          throw glint::InputError(source, "overrides need a scene file (.json); this is a model", 0, 0, o.front().path);
        glint::NormalOptions normals;
        normals.crease_angle = glint::model_crease_angle;
        out->scene = glint::scene_for_model(
            std::make_shared<const glint::Mesh>(glint::load_model(source, nullptr, max_memory, normals)));
      } else {
        out->scene = glint::load_scene(source, o, nullptr, max_memory, &cache);
      }
    } else {
      out->scene = glint::parse_scene(source, name, o, nullptr, max_memory, &cache);
    }
  });
  for (const auto& [index, a] : arrays) {
    if (index >= out->scene.objects.size())
      throw glint::InputError(name, "no such object", 0, 0, "objects[" + std::to_string(index) + "]");
    glint::Object& obj = out->scene.objects[index];
    obj.mesh = a.mesh;
    obj.run_materials.clear(), obj.run_back_materials.clear();
    // As for a mesh file: the vertex colors stand for the colors of a material the object does not name.
    const bool colored = !a.mesh->colors.empty();
    obj.color_material = {colored && !a.material, colored && !a.material};
    obj.back_color_material = {colored && !a.material && !a.back_material, colored && !a.material && !a.back_material};
  }
  return out;
}

py::array float_array(glint::FloatImage&& image) {
  auto* data = new std::vector<float>(std::move(image.rgb));
  py::capsule owner(data, [](void* p) { delete static_cast<std::vector<float>*>(p); });
  const py::ssize_t h = image.height, w = image.width;
  return py::array_t<float>({h, w, py::ssize_t{3}}, {w * 3 * 4, py::ssize_t{12}, py::ssize_t{4}}, data->data(), owner);
}

// A Renderer for repeated frames: its buffers kept, one frame at a time.
struct PyRenderer {
  glint::Renderer renderer;
  std::mutex busy;
};

PyImage render_with(glint::Renderer* renderer, const PyScene& s, const PyOptions& o) {
  std::atomic<bool> cancel{false};
  glint::RenderOptions r = render_options(o);
  r.cancel = &cancel;
  return run_interruptible(
      cancel, [&] { return PyImage(renderer ? renderer->render(s.scene, r) : glint::render(s.scene, r)); });
}

// The probe of glint.probe: the scene as the render with `o` draws it (its
// size, model, shading, color and samples those of the image), rendered,
// then probed at pixel (x, y), as the explorer's page probes its canvas.
std::string probe_with(const PyScene& s, int x, int y, const PyOptions& o) {
  std::atomic<bool> cancel{false};
  glint::RenderOptions r = render_options(o);
  r.cancel = &cancel;
  return run_interruptible(cancel, [&] {
    glint::Scene scene = s.scene;
    const glint::RenderSize size = glint::render_size(scene, r);
    scene.width = size.width, scene.height = size.height;
    scene.model = r.model.value_or(scene.model);
    scene.shading = r.shading.value_or(scene.shading);
    scene.color = r.color.value_or(scene.color);
    scene.samples = r.samples.value_or(scene.samples);
    r.width.reset(), r.height.reset(), r.model.reset(), r.shading.reset(), r.color.reset(), r.samples.reset();
    const glint::Image image = glint::render(scene, r);
    return glint::probe(scene, image, x, y).dump();
  });
}

#if GLINT_PYTHON_TEACH
// The lobes of a BRDF plot, each (model, k_d, k_s, n_s, theta_in), checked
// as `glint brdf` checks its flags.
std::vector<glint::Lobe> lobes_of(const std::vector<std::tuple<std::string, float, float, float, float>>& tuples) {
  if (tuples.empty()) throw glint::InputError("", "brdf_plot: no lobes to plot");
  if (tuples.size() > 16)
    throw glint::InputError("", "brdf_plot: " + std::to_string(tuples.size()) + " lobes; at most 16 in one plot");
  std::vector<glint::Lobe> lobes;
  for (const auto& [name, kd, ks, ns, theta_in] : tuples) {
    const auto model = glint::illumination_model_from_string(name);
    if (!model || (*model != glint::IlluminationModel::phong && *model != glint::IlluminationModel::blinn_phong &&
                   *model != glint::IlluminationModel::lambert))
      throw glint::InputError("", "model: '" + name + "' has no lobe to plot (use blinn-phong, phong or lambert)");
    for (const auto& [what, v, hi, range] : {std::tuple{"kd", kd, 1e6f, "[0, 1e6)"},
                                             {"ks", ks, 1e6f, "[0, 1e6)"},
                                             {"ns", ns, 1e6f, "[0, 1e6)"},
                                             {"theta_in", theta_in, 90.0f, "[0, 90)"}})
      if (!(v >= 0.0f && v < hi)) {
        char text[80];
        std::snprintf(text, sizeof text, "%s: %g is out of range %s", what, static_cast<double>(v), range);
        throw glint::InputError("", text);
      }
    lobes.push_back({*model, kd, ks, ns, theta_in});
  }
  return lobes;
}
#endif

// A batch's items, planned in the client; their results come back as dicts.
struct PyPlan {
  glint::batch::Manifest manifest;
  std::vector<glint::batch::Item> items;
  std::string shard;
  std::optional<std::pair<std::size_t, std::size_t>> part;
};

py::dict result_dict(const glint::batch::Result& r) {
  py::dict d;
  d["status"] = std::string(glint::batch::to_string(r.status));
  d["ms"] = r.ms;
  d["error"] = r.error;
  d["warnings"] = r.warnings;
  return d;
}

glint::batch::Result result_of(const py::dict& d) {
  glint::batch::Result r;
  const std::string status = py::str(d["status"]);
  for (auto s : {glint::batch::Status::ok, glint::batch::Status::skipped, glint::batch::Status::failed,
                 glint::batch::Status::not_run})
    if (status == glint::batch::to_string(s)) r.status = s;
  r.ms = d["ms"].cast<double>();
  r.error = d["error"].cast<std::string>();
  r.warnings = d["warnings"].cast<std::vector<std::string>>();
  return r;
}

// The meshes a process's batch items share (a Dask worker keeps them between tasks).
glint::batch::MeshStore& process_meshes() {
  static glint::batch::MeshStore store;
  return store;
}

// The message of an InputError as the CLI prints it after "glint: error: ".
std::string describe(const glint::InputError& e, const std::string& source) {
  return (e.file().empty() && !source.empty() ? source + ": " : std::string()) + e.describe();
}

}  // namespace

PYBIND11_MODULE(_glint, m) {
  m.doc() = "glint's compiled core; use the glint package.";
  m.attr("__version__") = glint::version();

  py::class_<PyImage>(m, "Image", py::buffer_protocol(),
                      "An 8-bit RGBA image, rows top-down. numpy.asarray(img) is its H x W x 4 uint8 pixels, "
                      "without a copy.")
      .def_buffer([](PyImage& img) {
        return py::buffer_info(img.rgba.data(), 1, py::format_descriptor<std::uint8_t>::format(), 3,
                               {py::ssize_t{img.height}, py::ssize_t{img.width}, py::ssize_t{4}},
                               {py::ssize_t{img.width} * 4, py::ssize_t{4}, py::ssize_t{1}});
      })
      .def_readonly("width", &PyImage::width, "Width in pixels.")
      .def_readonly("height", &PyImage::height, "Height in pixels.")
      .def_property_readonly(
          "shape", [](const PyImage& img) { return py::make_tuple(img.height, img.width, 4); },
          "(height, width, 4), as numpy.asarray(img).shape.")
      .def(
          "save",
          [](const PyImage& img, const std::filesystem::path& path) {
            const glint::Image image = img.to_image();
            py::gil_scoped_release release;
            glint::write_image(image, path);
          },
          py::arg("path"),
          "Writes PNG (with alpha where a pixel is not opaque) or PPM, by the extension; atomically: a failure "
          "leaves no file.")
      .def(
          "to_png",
          [](const PyImage& img) {
            const glint::Image image = img.to_image();
            std::string bytes;
            {
              py::gil_scoped_release release;
              std::FILE* f = std::tmpfile();
              if (!f) throw std::runtime_error("cannot open a temporary file");
              try {
                glint::write_image(image, f, "png", "a temporary file");
              } catch (...) {
                std::fclose(f);
                throw;
              }
              std::fflush(f);
              bytes.resize(static_cast<std::size_t>(std::ftell(f)));
              std::rewind(f);
              const std::size_t got = std::fread(bytes.data(), 1, bytes.size(), f);
              std::fclose(f);
              bytes.resize(got);
            }
            return py::bytes(bytes);
          },
          "The image as PNG bytes.")
      .def("_repr_png_", [](py::object self) { return self.attr("to_png")(); })
      .def("__repr__", [](const PyImage& img) {
        return "<glint.Image " + std::to_string(img.width) + "x" + std::to_string(img.height) + ">";
      });

  m.def(
      "image_from_array",
      [](py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast> a) {
        if (a.ndim() != 3 || (a.shape(2) != 3 && a.shape(2) != 4) || a.shape(0) < 1 || a.shape(1) < 1)
          throw glint::InputError("", "expected an H x W x 3 or H x W x 4 array of uint8");
        glint::Image image;
        image.height = static_cast<int>(a.shape(0)), image.width = static_cast<int>(a.shape(1));
        const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
        const std::size_t c = static_cast<std::size_t>(a.shape(2));
        image.rgb.resize(3 * n);
        const std::uint8_t* p = a.data();
        for (std::size_t i = 0; i < n; ++i)
          for (std::size_t k = 0; k < 3; ++k) image.rgb[3 * i + k] = p[c * i + k];
        PyImage out(image);
        if (c == 4)
          for (std::size_t i = 0; i < n; ++i) out.rgba[4 * i + 3] = p[4 * i + 3];
        return out;
      },
      py::arg("array"));

  py::class_<PyScene, std::shared_ptr<PyScene>>(m, "Scene", "A scene loaded and checked, ready to render many times.")
      .def_property_readonly(
          "width", [](const PyScene& s) { return s.scene.width; }, "The scene's image width.")
      .def_property_readonly(
          "height", [](const PyScene& s) { return s.scene.height; }, "The scene's image height.")
      .def_property_readonly(
          "objects", [](const PyScene& s) { return s.scene.objects.size(); }, "How many objects it draws.")
      .def_property_readonly(
          "triangles",
          [](const PyScene& s) {
            std::size_t n = 0;
            for (const auto& o : s.scene.objects) n += o.mesh ? o.mesh->triangle_count() : 0;
            return n;
          },
          "Triangles over all objects.")
      .def_readonly("source", &PyScene::source)
      .def("__repr__", [](const PyScene& s) {
        return "<glint.Scene " + std::to_string(s.scene.width) + "x" + std::to_string(s.scene.height) + ", " +
               std::to_string(s.scene.objects.size()) + " objects>";
      });

  py::class_<PyOptions>(m, "Options")
      .def(py::init<>())
      .def_readwrite("width", &PyOptions::width)
      .def_readwrite("height", &PyOptions::height)
      .def_readwrite("threads", &PyOptions::threads)
      .def_readwrite("samples", &PyOptions::samples)
      .def_readwrite("srgb", &PyOptions::srgb)
      .def_readwrite("model", &PyOptions::model)
      .def_readwrite("shading", &PyOptions::shading)
      .def_readwrite("color", &PyOptions::color)
      .def_readwrite("max_memory", &PyOptions::max_memory);

  m.def("load", &load, py::arg("kind"), py::arg("source"), py::arg("name"), py::arg("overrides"), py::arg("meshes"),
        py::arg("max_memory"), py::arg("threads"));

  m.def(
      "render", [](const PyScene& s, const PyOptions& o) { return render_with(nullptr, s, o); }, py::arg("scene"),
      py::arg("options"));

  m.def(
      "render_unclamped",
      [](const PyScene& s, const PyOptions& o) {
        std::atomic<bool> cancel{false};
        glint::RenderOptions r = render_options(o);
        r.cancel = &cancel;
        return float_array(run_interruptible(cancel, [&] { return glint::render_unclamped(s.scene, r); }));
      },
      py::arg("scene"), py::arg("options"));

  m.def(
      "render_terms",
      [](const PyScene& s, const PyOptions& o) {
        std::atomic<bool> cancel{false};
        glint::RenderOptions r = render_options(o);
        r.cancel = &cancel;
        glint::TermRenders t = run_interruptible(cancel, [&] { return glint::render_terms(s.scene, r); });
        // The background joins the emission term where nothing is drawn (the
        // picture with no light at all), so that the five add up to the
        // unclamped render everywhere: t.sum is the terms added in this order
        // where something is drawn, the background elsewhere.
        auto& e = t.terms[0].rgb;
        for (std::size_t i = 0; i < e.size(); ++i) {
          float added = e[i];
          for (std::size_t k = 1; k < glint::all_terms.size(); ++k) added += t.terms[k].rgb[i];
          if (added != t.sum.rgb[i]) e[i] += t.sum.rgb[i] - added;
        }
        py::dict out;
        for (std::size_t i = 0; i < glint::all_terms.size(); ++i) {
          std::string name(glint::to_string(glint::all_terms[i]));
          std::replace(name.begin(), name.end(), '-', '_');
          out[py::str(name)] = float_array(std::move(t.terms[i]));
        }
        return out;
      },
      py::arg("scene"), py::arg("options"));

  py::class_<PyRenderer>(m, "Renderer")
      .def(py::init<>())
      .def(
          "render",
          [](PyRenderer& self, const PyScene& s, const PyOptions& o) {
            std::unique_lock lock(self.busy, std::try_to_lock);
            if (!lock.owns_lock()) {
              py::gil_scoped_release release;
              lock.lock();
            }
            return render_with(&self.renderer, s, o);
          },
          py::arg("scene"), py::arg("options"));

  m.def(
      "brdf",
      [](const std::string& model_name, std::array<float, 3> kd, std::array<float, 3> ks, float ns,
         py::array_t<float, py::array::c_style | py::array::forcecast> normal,
         py::array_t<float, py::array::c_style | py::array::forcecast> w_in,
         py::array_t<float, py::array::c_style | py::array::forcecast> w_out) {
        const auto model = glint::illumination_model_from_string(model_name);
        if (!model)
          throw glint::InputError(
              "", "unknown model '" + model_name + "' (emissive, ambient, lambert, blinn-phong, phong)");
        if (!(ns >= 0.0f)) throw glint::InputError("", "ns must be 0 or more");
        glint::Material material;
        material.diffuse = {kd[0], kd[1], kd[2], 1.0f};
        material.specular = {ks[0], ks[1], ks[2], 1.0f};
        material.shininess = ns;
        const py::ssize_t n = w_in.shape(0);
        py::array_t<float> out({n, py::ssize_t{3}});
        float* o = out.mutable_data();
        const float *a = w_in.data(), *b = w_out.data(), *c = normal.data();
        for (py::ssize_t i = 0; i < n; ++i) {
          const glint::Vec3 v =
              glint::brdf(*model, material, {c[3 * i], c[3 * i + 1], c[3 * i + 2]},
                          {a[3 * i], a[3 * i + 1], a[3 * i + 2]}, {b[3 * i], b[3 * i + 1], b[3 * i + 2]});
          o[3 * i] = v.x, o[3 * i + 1] = v.y, o[3 * i + 2] = v.z;
        }
        return out;
      },
      py::arg("model"), py::arg("kd"), py::arg("ks"), py::arg("ns"), py::arg("normal"), py::arg("w_in"),
      py::arg("w_out"));

  m.def("probe", &probe_with, py::arg("scene"), py::arg("x"), py::arg("y"), py::arg("options"));

#if GLINT_PYTHON_TEACH
  m.def(
      "write_lobe_plot",
      [](const std::vector<std::tuple<std::string, float, float, float, float>>& tuples,
         const std::filesystem::path& path, int width, int height) {
        const std::vector<glint::Lobe> lobes = lobes_of(tuples);
        for (const auto& [name, value] : {std::pair{"width", width}, std::pair{"height", height}})
          if (value < 1 || value > 16384)
            throw glint::InputError("", std::string(name) + " must be in [1, 16384], found " + std::to_string(value));
        py::gil_scoped_release release;
        glint::write_lobe_plot(lobes, path, width, height);
      },
      py::arg("lobes"), py::arg("path"), py::arg("width"), py::arg("height"));
#endif

  m.def(
      "read_png",
      [](const std::filesystem::path& path) {
        glint::Image image;
        {
          py::gil_scoped_release release;
          image = glint::read_png(path);
        }
        return PyImage(image);
      },
      py::arg("path"));

  // Where glint.gallery() finds the lecture's examples: beside the installed
  // package (the path from it), or in the source tree of this build.
  m.attr("_examples_from_package") = GLINT_EXAMPLES_FROM_PYTHON;
  m.attr("_source_examples") = GLINT_SOURCE_EXAMPLES;
  m.attr("_build_package") = GLINT_BUILD_PACKAGE;

  py::class_<PyPlan, std::shared_ptr<PyPlan>>(m, "Plan")
      .def_property_readonly("items",
                             [](const PyPlan& p) {
                               std::vector<std::string> out;
                               for (const auto& item : p.items) out.push_back(glint::batch::to_json(item));
                               return out;
                             })
      .def_property_readonly(
          "report_path",
          [](const PyPlan& p) { return (p.manifest.outdir / glint::batch::report_name(p.part)).string(); })
      .def(
          "finish",
          [](const PyPlan& p, const std::vector<py::dict>& dicts, double seconds) {
            std::vector<glint::batch::Result> results;
            for (const py::dict& d : dicts) results.push_back(result_of(d));
            glint::batch::remove_stale_temporaries(p.items);
            const std::string text = glint::batch::report(p.manifest, p.items, results, p.shard, seconds);
            glint::write_file(p.manifest.outdir / glint::batch::report_name(p.part), text);
            return text;
          },
          py::arg("results"), py::arg("seconds"));

  m.def(
      "plan",
      [](const std::string& manifest, const std::string& outdir, const std::optional<std::string>& shard) {
        auto p = std::make_shared<PyPlan>();
        if (shard) p->part = glint::batch::parse_shard(*shard);
        std::error_code ec;
        std::filesystem::create_directories(outdir, ec);
        if (!std::filesystem::is_directory(outdir, ec))
          throw glint::InputError(outdir, "cannot make the output folder");
        p->manifest = glint::batch::read_manifest(manifest, outdir);
        p->items =
            p->part ? glint::batch::shard(p->manifest.items, p->part->first, p->part->second) : p->manifest.items;
        if (p->part) p->shard = std::to_string(p->part->first) + "/" + std::to_string(p->part->second);
        return p;
      },
      py::arg("manifest"), py::arg("outdir"), py::arg("shard"));

  m.def(
      "up_to_date",
      [](const std::string& item_json) {
        const glint::batch::Item item = glint::batch::item_from_json(item_json);
        return item.error.empty() && glint::batch::up_to_date(item);
      },
      py::arg("item"));

  m.def(
      "options_check", [](const std::string& json) { (void)glint::batch::options_from_json(json); },
      py::arg("options"));

  m.def(
      "run_item",
      [](const std::string& item_json, const std::string& defaults_json, bool force) {
        const glint::batch::Item item = glint::batch::item_from_json(item_json);
        const glint::batch::ItemOptions defaults = glint::batch::options_from_json(defaults_json);
        glint::batch::Result r;
        {
          py::gil_scoped_release release;
          r = glint::batch::run_item(item, defaults, force, process_meshes(), 1);
        }
        return result_dict(r);
      },
      py::arg("item"), py::arg("defaults"), py::arg("force"));

  m.def(
      "run_plan",
      [](const PyPlan& p, const std::string& defaults_json, bool force, int threads) {
        glint::batch::RunOptions run;
        run.defaults = glint::batch::options_from_json(defaults_json);
        run.force = force;
        run.threads = threads;
        std::atomic<bool> stop{false};
        run.stop = &stop;
        std::vector<glint::batch::Result> results;
        const auto start = std::chrono::steady_clock::now();
        auto write_report = [&] {
          glint::batch::remove_stale_temporaries(p.items);
          const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          const std::string text = glint::batch::report(p.manifest, p.items, results, p.shard, seconds);
          glint::write_file(p.manifest.outdir / glint::batch::report_name(p.part), text);
          return text;
        };
        try {
          run_interruptible(stop, [&] {
            results = glint::batch::run(p.items, run);
            return 0;
          });
        } catch (const py::error_already_set&) {
          write_report();  // Ctrl-C: the items in flight finished, the rest "not run"
          throw;
        }
        return write_report();
      },
      py::arg("plan"), py::arg("defaults"), py::arg("force"), py::arg("threads"));

  // glint.InputError is defined in Python (glint/__init__.py); the library's
  // InputError becomes it, with the CLI's one-line message and its parts.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const glint::InputError& e) {
      py::object type = py::module_::import("glint").attr("InputError");
      py::object error = type(describe(e, ""), e.file(), e.line(), e.column(), e.json_path(), e.what());
      PyErr_SetObject(type.ptr(), error.ptr());
    } catch (const glint::Cancelled&) {
      PyErr_SetString(PyExc_KeyboardInterrupt, "render cancelled");
    }
  });
}
