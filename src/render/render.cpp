// The public render API: a Pipeline for each render, its stages run in order
// on the Renderer's arena, each stage in parallel.
#include "render/pipeline.hpp"

#include "glint/texture.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>

namespace glint::pipeline {

// Unclamped: colors are never clamped, and run() writes them to a float image too.
Pipeline::Pipeline(const Scene& scene, const RenderOptions& options, Renderer::Workspace& w, bool unclamped)
    : scene_(scene),
      width_(render_size(scene, options).width),
      height_(render_size(scene, options).height),
      model_(options.model.value_or(scene.model)),
      shading_(options.shading.value_or(scene.shading) == Shading::normals ? Shading::phong
                                                                           : options.shading.value_or(scene.shading)),
      show_normals_(options.shading.value_or(scene.shading) == Shading::normals),
      unclamped_(unclamped),
      threads_(!GLINT_THREADS        ? 1
               : options.threads > 0 ? options.threads
                                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))),
      samples_(options.samples.value_or(scene.samples)),
      lights_(eye_space_lights(scene)),
      cancel_(options.cancel),
      tiles_x_((width_ + tile_size - 1) / tile_size),
      tiles_y_((height_ + tile_size - 1) / tile_size),
      w_(w) {
  w_.vertex_base.clear();
  w_.face_base.clear();
  const float aspect = static_cast<float>(width_) / static_cast<float>(height_);
  clip_from_eye_ = clip_from_eye(scene.camera, aspect);
  eye_from_world_ = eye_from_world(scene.camera);
  // Guard band: x and y are clipped only far outside the viewport, so that
  // fixed-point edge functions stay well inside 64 bits.
  guard_ = std::max(1.0f, guard_band_pixels / static_cast<float>(std::max(width_, height_)));
  const bool two_sided = scene.light_model.two_sided;
  for (const Object& o : scene.objects) {
    vertex_colors_ = vertex_colors_ || o.color_material.any() || o.back_color_material.any();
    for (std::size_t r = 0; r < std::max<std::size_t>(1, o.run_materials.size()); ++r)
      textured_ = textured_ || o.material_of(r, false).texture || o.material_of(r, true).texture;
  }
  if (shading_ == Shading::phong) {
    layout_.count = vertex_colors_ ? 9 : 6;  // eye position, eye normal (, vertex color)
  } else if (shading_ == Shading::gouraud) {
    layout_.secondary = scene.light_model.separate_specular || unclamped;
    const int color = layout_.secondary ? 6 : 3;
    layout_.count = two_sided ? 2 * color : color;
    layout_.back = two_sided ? color : -1;
  }
  if (textured_) {  // (s, t) after the rest
    layout_.tex = layout_.count;
    layout_.count += 2;
  }
  assert(layout_.count <= max_varyings);
  face_stride_ = (textured_ ? 6 : 3) * (two_sided ? 2 : 1);
  plane_stride_ = plane_p + 3 * static_cast<std::size_t>(layout_.count);
  kernel_lights_ = make_kernel_lights(lights_);
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    slot_base_.push_back(static_cast<std::uint32_t>(slots_.size()));
    const std::size_t runs = scene.objects[o].run_materials.size();
    for (std::size_t r = 0; r < std::max<std::size_t>(1, runs); ++r)
      slots_.push_back({static_cast<std::uint32_t>(o), static_cast<std::uint32_t>(r)});
  }
  if (options.color.value_or(scene.color) == ColorMode::spectral) {
    for (const Slot& slot : slots_)
      for (const bool back : {false, true}) {
        const Material& m = scene.objects[slot.object].material_of(slot.run, back);
        SpectralSide side{spectral_lighting(m, lights_, scene.light_model, options.spectral_sampling), {}};
        side.kernel = make_kernel_lights(side.lit.lights);
        spectral_.push_back(std::move(side));
      }
  }
  // Unclamped renders keep the deferred pass, which writes floats too (as
  // does any render with a float image: run() decides).
  colors_in_raster_ = (shading_ == Shading::gouraud || shading_ == Shading::flat) && !unclamped_ && !textured_;
}

Pipeline::Lighting Pipeline::lighting(std::size_t slot, bool back) const {
  if (!spectral_.empty()) {
    const SpectralSide& s = spectral_[2 * slot + (back ? 1 : 0)];
    return {s.lit.material, s.lit.light_model, s.lit.lights, s.kernel};
  }
  const Slot& at = slots_[slot];
  return {scene_.objects[at.object].material_of(at.run, back), scene_.light_model, lights_, kernel_lights_};
}

void Pipeline::fill_background(FloatImage& floats) const {
  for (std::size_t i = 0; i < floats.rgb.size(); i += 3)
    floats.rgb[i] = scene_.background.r, floats.rgb[i + 1] = scene_.background.g,
    floats.rgb[i + 2] = scene_.background.b;
}

void Pipeline::run(Image& image, RenderTimings* timings, FloatImage* floats) {
  if (floats) {
    floats->width = width_, floats->height = height_;
    floats->rgb.resize(static_cast<std::size_t>(width_) * height_ * 3);
    fill_background(*floats);
    floats_ = floats->rgb.data();
    colors_in_raster_ = false;
  }
  if (!w_.arena || w_.arena->threads() != threads_) w_.arena = std::make_unique<Arena>(threads_);
  if (timings) *timings = {};
  w_.arena->execute([&] {
    // A float image takes the samples in passes; otherwise each tile takes
    // them at once.
    if (samples_ > 1 && floats) return run_samples(image, timings, floats);
    if (samples_ > 1) {
      tile_samples_ = samples_;
      for (int k = 0; k < samples_; ++k) {
        // Sample k at (sx, sy) from the pixel's corner is at (sx - 0.5, sy - 0.5)
        // from its center: the window moves the other way.
        sample_shift_x_[k] = static_cast<std::int32_t>((0.5f - sample_positions[k][0]) * subpixel_one);
        sample_shift_y_[k] = static_cast<std::int32_t>((0.5f - sample_positions[k][1]) * subpixel_one);
        setup_margin_ = std::max({setup_margin_, std::abs(sample_shift_x_[k]), std::abs(sample_shift_y_[k])});
      }
    }
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    vertex_stage();
    check_indices();
    if (timings) timings->geometry = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
    stages_after_vertices(image, timings);
  });
}

void Pipeline::stages_after_vertices(Image& image, RenderTimings* timings) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  setup_stage();
  check_indices();
  gather_clip_vertices();
  const auto t1 = clock::now();
  raster_ns_ = 0, shade_ns_ = 0;
  tile_stage(image, timings);
  const auto t2 = clock::now();
  if (timings) {
    timings->binning += std::chrono::duration<double, std::milli>(t1 - t0).count();
    const double tiles = std::chrono::duration<double, std::milli>(t2 - t1).count();
    // The tile stage interleaves raster and shading; split its wall time by their CPU time.
    const double busy = double(raster_ns_.load() + shade_ns_.load());
    const double raster = busy > 0 ? tiles * double(raster_ns_.load()) / busy : tiles;
    timings->raster += raster;
    timings->shading += tiles - raster;
  }
}

void Pipeline::shift_screen(std::int32_t dx, std::int32_t dy) {
  parallel_ranges(0, vertex_count_, 1 << 14, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      Screen& p = w_.screen[v];
      if (p.x == INT32_MIN) continue;  // outside the clip volume: setup clips it
      p.x += dx, p.y += dy;
    }
  });
}

void Pipeline::run_samples(Image& image, RenderTimings* timings, FloatImage* floats) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  vertex_stage();
  check_indices();
  if (timings) timings->geometry = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
  const bool alpha = to_byte(scene_.background.a) < 255;
  const std::size_t channels = alpha ? 4 * pixels : 3 * pixels;  // rgb, then alpha
  // The samples' bytes added up (the first pass's copied in: no zeroing pass,
  // and the pages advised huge before their first write).
  uninitialized_vector<std::uint16_t>& sum = w_.sample_sums;
  if (sum.capacity() < channels) reserve_huge(sum, channels);
  sum.resize(channels);
  std::vector<float> float_sum(floats ? 3 * pixels : 0);
  Image& pass = w_.sample_image;
  for (int k = 0; k < samples_; ++k) {
    // Sample k at (sx, sy) from the pixel's corner is at (sx - 0.5, sy - 0.5)
    // from its center: the window moves the other way.
    const auto dx = static_cast<std::int32_t>((0.5f - sample_positions[k][0]) * subpixel_one);
    const auto dy = static_cast<std::int32_t>((0.5f - sample_positions[k][1]) * subpixel_one);
    shift_screen(dx - shift_x_, dy - shift_y_);
    shift_x_ = dx, shift_y_ = dy;
    stages_after_vertices(pass, timings);
    const auto tr = clock::now();
    parallel_ranges(0, channels, 1 << 16, [&](std::size_t begin, std::size_t end) {
      std::uint16_t* to = sum.data();
      const std::uint8_t* rgb = pass.rgb.data();
      const std::uint8_t* a = pass.alpha.data();  // channels past 3 pixels: only where there is alpha
      if (k == 0) {
        for (std::size_t i = begin; i < std::min(end, 3 * pixels); ++i) to[i] = rgb[i];
        for (std::size_t i = std::max(begin, 3 * pixels); i < end; ++i) to[i] = a[i - 3 * pixels];
      } else {
        for (std::size_t i = begin; i < std::min(end, 3 * pixels); ++i) to[i] += rgb[i];
        for (std::size_t i = std::max(begin, 3 * pixels); i < end; ++i) to[i] += a[i - 3 * pixels];
      }
      if (!floats) return;
      float* f = float_sum.data();
      const float* from = floats->rgb.data();
      for (std::size_t i = begin; i < std::min(end, 3 * pixels); ++i) f[i] += from[i];
    });
    if (floats && k + 1 < samples_) fill_background(*floats);  // the next pass starts from the background
    if (timings) timings->shading += std::chrono::duration<double, std::milli>(clock::now() - tr).count();
  }
  shift_screen(-shift_x_, -shift_y_);
  shift_x_ = shift_y_ = 0;
  // The resolve: each pixel the mean of its samples, rounded to nearest.
  const auto tr = clock::now();
  image.width = width_, image.height = height_;
  reserve_huge(image.rgb, 3 * pixels);
  image.rgb.resize(3 * pixels);
  image.alpha.resize(alpha ? pixels : 0);
  parallel_ranges(0, channels, 1 << 16, [&](std::size_t begin, std::size_t end) {
    const std::uint16_t* from = sum.data();
    std::uint8_t* rgb = image.rgb.data();
    for (std::size_t i = begin; i < std::min(end, 3 * pixels); ++i)
      rgb[i] = static_cast<std::uint8_t>((from[i] + 2) >> 2);
    std::uint8_t* a = image.alpha.data();
    for (std::size_t i = std::max(begin, 3 * pixels); i < end; ++i)
      a[i - 3 * pixels] = static_cast<std::uint8_t>((from[i] + 2) >> 2);
    if (!floats) return;
    for (std::size_t i = begin; i < std::min(end, 3 * pixels); ++i) floats->rgb[i] = float_sum[i] * 0.25f;
  });
  if (timings) timings->shading += std::chrono::duration<double, std::milli>(clock::now() - tr).count();
}

// The first of n triangles (indices from face `first` of `mesh` on) with an
// index past the mesh's vertices, or no_face.
std::size_t Pipeline::first_bad_face(const Mesh& mesh, const std::uint32_t* indices, std::size_t first, std::size_t n) {
  std::uint32_t top = 0;
  for (std::size_t k = 0; k < 3 * n; ++k) top = std::max(top, indices[k]);
  if (top < mesh.positions.size()) return no_face;
  std::size_t k = 0;
  while (k + 1 < n && std::max({indices[3 * k], indices[3 * k + 1], indices[3 * k + 2]}) < mesh.positions.size()) ++k;
  return first + k;
}

void Pipeline::check_indices() const {
  const std::size_t face = bad_face_.load();
  if (face == no_face) return;
  const std::size_t o = std::upper_bound(w_.face_base.begin(), w_.face_base.end(), face) - w_.face_base.begin() - 1;
  const Mesh& mesh = *scene_.objects[o].mesh;
  const std::size_t t = face - w_.face_base[o];
  const std::uint32_t top = std::max({mesh.indices[3 * t], mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]});
  throw InputError("",
                   "the mesh's triangle " + std::to_string(t) + " refers to vertex " + std::to_string(top) + " of " +
                       std::to_string(mesh.positions.size()),
                   0, 0, "objects[" + std::to_string(o) + "]");
}

void Pipeline::tile_stage(Image& image, RenderTimings* timings) {
  image.width = width_;
  image.height = height_;
  reserve_huge(image.rgb, static_cast<std::size_t>(width_) * height_ * 3);
  image.rgb.resize(static_cast<std::size_t>(width_) * height_ * 3);
  bytes_ = image.rgb.data();
  // A background with alpha below 1 gives the image an alpha channel: the
  // background's alpha where nothing drew, opaque where something did (glint
  // draws without blending; a material's alpha is not written).
  const std::uint8_t bg_alpha = to_byte(scene_.background.a);
  if (bg_alpha < 255)
    image.alpha.resize(static_cast<std::size_t>(width_) * height_);
  else
    image.alpha.clear();
  const bool timed = timings != nullptr;
  // One tile per task: tiles differ widely in work (background, silhouettes).
  parallel_each(0, static_cast<std::size_t>(tiles_x_) * tiles_y_, [&](std::size_t t) {
    const auto tile = static_cast<int>(t);
    check_cancel();
    thread_local TileScratch scratch;
    const auto t0 = std::chrono::steady_clock::now();
    prefetch_tile_rows(tile, image);
    const bool drawn = rasterize_tile(tile, scratch);
    const auto t1 = std::chrono::steady_clock::now();
    if (tile_samples_ > 1) {
      resolve_tile(tile, scratch, drawn, image);
    } else {
      if (drawn) {
        const int tx0 = (tile % tiles_x_) * tile_size, ty0 = (tile / tiles_x_) * tile_size;
        shade_tile(tile, scratch, image.pixel(tx0, height_ - 1 - ty0), -3 * std::ptrdiff_t{width_});
      } else {
        fill_background(tile, image);
      }
      if (!image.alpha.empty()) write_alpha(tile, drawn ? scratch.depth : nullptr, bg_alpha, image);
    }
    if (timed) {
      const auto t2 = std::chrono::steady_clock::now();
      raster_ns_ += std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
      shade_ns_ += std::chrono::duration_cast<std::chrono::nanoseconds>(t2 - t1).count();
    }
  });
}

// The cache lines at the ends of the tile's rows in the image, which the
// tile shares with its neighbours and so writes in part (the whole lines
// between are streamed): fetched while the tile rasterizes, so that those
// writes do not wait for memory. Inlined: a function whose only effect is a
// prefetch is taken by GCC for one without effects, and its calls dropped.
[[gnu::always_inline]] inline void Pipeline::prefetch_tile_rows(int tile, const Image& image) const {
  constexpr std::uintptr_t line = 64;
  const int tx0 = (tile % tiles_x_) * tile_size, ty0 = (tile / tiles_x_) * tile_size;
  const int w = std::min(tile_size, width_ - tx0), h = std::min(tile_size, height_ - ty0);
  for (int j = 0; j < h; ++j) {
    const std::uint8_t* first = image.pixel(tx0, height_ - 1 - (ty0 + j));
    const std::uint8_t* last = first + 3 * w - 1;
    if (reinterpret_cast<std::uintptr_t>(first) % line) __builtin_prefetch(first, 1);
    if ((reinterpret_cast<std::uintptr_t>(last) + 1) % line) __builtin_prefetch(last, 1);
  }
}

// A tile's alpha: opaque where its depth was written, else the background's.
void Pipeline::write_alpha(int tile, const std::uint32_t* depth, std::uint8_t background, Image& image) const {
  const int tx0 = (tile % tiles_x_) * tile_size, ty0 = (tile / tiles_x_) * tile_size;
  const int w = std::min(tile_size, width_ - tx0), h = std::min(tile_size, height_ - ty0);
  for (int j = 0; j < h; ++j) {
    std::uint8_t* row = &image.alpha[static_cast<std::size_t>(height_ - 1 - (ty0 + j)) * width_ + tx0];
    for (int i = 0; i < w; ++i) row[i] = depth && depth[tile_index(i, j)] < cleared_depth ? 255 : background;
  }
}

}  // namespace glint::pipeline

namespace glint {

using pipeline::Pipeline;

std::size_t framebuffer_bytes(int width, int height) noexcept {
  // the RGB image; tiles' depth and triangle buffers are per thread and small
  return static_cast<std::size_t>(std::max(width, 0)) * static_cast<std::size_t>(std::max(height, 0)) * 3;
}

Renderer::Renderer() : workspace_(std::make_unique<Workspace>()) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

Image Renderer::render(const Scene& scene, const RenderOptions& options, RenderTimings* timings) {
  Image image;
  render(scene, options, image, timings);
  return image;
}

RenderSize render_size(const Scene& scene, const RenderOptions& options) {
  if (!(options.scale > 0.0f) || !std::isfinite(options.scale))
    throw InputError("", "scale must be a positive number, not " + std::to_string(options.scale));
  double w = options.width.value_or(scene.width), h = options.height.value_or(scene.height);
  if (options.width && !options.height && scene.width > 0)
    h = std::max(1.0, std::round(w * scene.height / scene.width));
  else if (options.height && !options.width && scene.height > 0)
    w = std::max(1.0, std::round(h * scene.width / scene.height));
  const auto side = [&](double v) {
    const double scaled = options.scale == 1.0f ? v : std::max(1.0, std::round(v * options.scale));
    if (scaled > double(1 << 20)) 
      throw InputError("", "an image side of " + std::to_string(static_cast<long long>(scaled)) +
                               " pixels is too large (at most 1048576)");
    return static_cast<int>(scaled);
  };
  return {side(w), side(h)};
}

Image render(const Scene& scene, const RenderOptions& options, RenderTimings* timings) {
  return Renderer().render(scene, options, timings);
}

namespace {

// Throws InputError for what a render cannot draw: a malformed mesh, or an
// image of more than options.max_memory at `bytes_per_pixel`. (Indices past
// the mesh's vertices are found by the pipeline, as it reads them.)
void check_render(const Scene& scene, const RenderOptions& options, std::size_t bytes_per_pixel) {
  const auto [width, height] = render_size(scene, options);
  if (width < 1 || height < 1) throw InputError("", "image size must be at least 1x1");
  const int samples = options.samples.value_or(scene.samples);
  if (samples != 1 && samples != 4)
    throw InputError("", "samples must be 1 or 4 (4: OpenGL multisampling), not " + std::to_string(samples));
  // Multisampling with a float image (more than 3 bytes a pixel) draws the
  // samples in passes: it keeps a sample's image and the sums of the samples
  // besides the result. Without, each tile holds its own samples (per thread).
  if (samples > 1 && bytes_per_pixel > 3) bytes_per_pixel = 3 * bytes_per_pixel + 1;
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Mesh* mesh = scene.objects[o].mesh.get();
    const std::string where = "objects[" + std::to_string(o) + "]";
    if (!mesh) throw InputError("", "has no mesh", 0, 0, where);
    if (mesh->normals.size() != mesh->positions.size())
      throw InputError("",
                       "the mesh has " + std::to_string(mesh->positions.size()) + " positions but " +
                           std::to_string(mesh->normals.size()) + " normals",
                       0, 0, where);
    const Object& object = scene.objects[o];
    if ((object.color_material.any() || object.back_color_material.any()) &&
        options.color.value_or(scene.color) == ColorMode::spectral)
      throw InputError("",
                       "the mesh's vertex colors are RGB and cannot be drawn in spectral color; give the object a "
                       "material to draw it spectrally",
                       0, 0, where);
    for (std::size_t run = 0; run < std::max<std::size_t>(1, object.run_materials.size()); ++run)
      for (const bool back : {false, true}) {
        const Texture* texture = object.material_of(run, back).texture.get();
        if (!texture) continue;
        if (options.color.value_or(scene.color) == ColorMode::spectral)
          throw InputError("", "textures are RGB and cannot be drawn in spectral color", 0, 0, where);
        if (!valid_texture(*texture))
          throw InputError(texture->name, "the texture's levels are not the mipmaps of an image", 0, 0, where);
      }
    if (!mesh->texcoords.empty() && mesh->texcoords.size() != mesh->positions.size())
      throw InputError("",
                       "the mesh has " + std::to_string(mesh->positions.size()) + " positions but " +
                           std::to_string(mesh->texcoords.size()) + " texture coordinates",
                       0, 0, where);
    if (!mesh->colors.empty() && mesh->colors.size() != mesh->positions.size())
      throw InputError("",
                       "the mesh has " + std::to_string(mesh->positions.size()) + " positions but " +
                           std::to_string(mesh->colors.size()) + " vertex colors",
                       0, 0, where);
    if (mesh->indices.size() % 3 != 0)
      throw InputError("", "the mesh's index count " + std::to_string(mesh->indices.size()) + " is not a multiple of 3",
                       0, 0, where);
  }
  const std::size_t bytes = framebuffer_bytes(width, height) / 3 * bytes_per_pixel;
  if (bytes > options.max_memory)
    throw InputError("", "a " + std::to_string(width) + "x" + std::to_string(height) + " image needs " +
                             std::to_string(bytes >> 20) + " MiB of framebuffer, over the limit of " +
                             std::to_string(options.max_memory >> 20) + " MiB (--max-memory)");
}

}  // namespace

void Renderer::render(const Scene& scene, const RenderOptions& options, Image& image, RenderTimings* timings) {
  check_render(scene, options, options.srgb ? 3 + 3 * sizeof(float) : 3);
  if (!options.srgb) {
    Pipeline(scene, options, *workspace_).run(image, timings);
    return;
  }
  // sRGB: each pixel's clamped linear color (the samples' mean), encoded.
  FloatImage linear;
  Pipeline(scene, options, *workspace_).run(image, timings, &linear);
  parallel_ranges(0, linear.rgb.size(), 1 << 16, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) image.rgb[i] = srgb_byte(linear.rgb[i]);
  });
}

FloatImage Renderer::render_unclamped(const Scene& scene, const RenderOptions& options) {
  check_render(scene, options, 3 + 3 * sizeof(float));
  Image bytes;
  FloatImage floats;
  Pipeline(scene, options, *workspace_, true).run(bytes, nullptr, &floats);
  return floats;
}

FloatImage render_unclamped(const Scene& scene, const RenderOptions& options) {
  return Renderer().render_unclamped(scene, options);
}

}  // namespace glint
