// The pipeline, one pass per stage, each in parallel:
//   vertex stage (transform, per-vertex lighting for gouraud)
//   -> setup (clip in homogeneous space, snap, cull, bin into screen tiles)
//   -> per tile: rasterize into a tile-sized depth + triangle buffer, then
//      light each visible pixel once and write the image.
// Triangles are binned in submission order, so each tile sees them in the
// order GL would draw them.
#include "glint/render.hpp"

#include "glint/error.hpp"

#include "render/kernels.hpp"
#include "util/huge_pages.hpp"
#include "util/threads.hpp"

#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

namespace glint {
namespace {

constexpr std::uint32_t no_triangle = 0xFFFFFFFFu;
constexpr std::size_t no_face = SIZE_MAX;
// The depth buffer's clear value, 1.0 in 24 bits. GL_LESS never writes it, so
// a pixel still at it has no triangle (and its triangle id is not read).
constexpr std::uint32_t cleared_depth = 0xFFFFFFu;
constexpr std::int64_t subpixel_one = 256;  // vertices snap to 1/256 pixel, as Mesa's llvmpipe
constexpr int tile_shift = raster_tile_shift;
constexpr int tile_size = 1 << tile_shift;  // 64 x 64 pixels: depth + ids take 32 KiB
static_assert(tile_size == raster_tile_size);

std::int32_t snap(float window) {
  // Pixel centers land on integers: llvmpipe subtracts the half-pixel offset,
  // then rounds to the nearest 1/256 (ties to even, as cvtps2dq). What has no
  // 32-bit value (NaN, out of range) gives INT32_MIN, as cvtss2si does.
  const float r = std::nearbyint((window - 0.5f) * static_cast<float>(subpixel_one));
  return r >= -2147483648.0f && r < 2147483648.0f ? static_cast<std::int32_t>(r) : INT32_MIN;
}
// floor(a / 256) and ceil(a / 256): the first and last pixel index a sample range covers.
std::int64_t floor_pixel(std::int64_t a) { return a >> 8; }
std::int64_t ceil_pixel(std::int64_t a) { return (a + 255) >> 8; }

// What a vertex carries to the rasterizer besides its position.
struct VaryingLayout {
  int count = 0;           // floats per vertex
  int back = -1;           // gouraud two-sided: offset of the back color
  bool secondary = false;  // gouraud separate specular: each color is primary rgb + secondary rgb
};

// A triangle after setup. Vertex indices below the vertex-stage count refer to
// the shared arrays; the others to its chunk's clip-generated vertices.
using Triangle = BinnedTriangle;

// The triangles of one contiguous range of source triangles, binned by tile.
// A vertex in window coordinates, as setup and rasterization need it.
struct Screen {
  std::int32_t x, y;  // snapped to 1/256 pixel, pixel centers on integers
  float z;            // window depth
  float oow;          // 1/w
};

struct Chunk {
  std::vector<Screen> screen;  // clip-generated vertices
  std::vector<float> varyings;
  std::uint32_t clip_base = 0;  // where screen and varyings are copied to in the shared arrays
  std::vector<std::vector<Triangle>> bins;  // per tile, in submission order
};

}  // namespace

// Buffers a Renderer keeps from one render to the next.
struct Renderer::Workspace {
  std::vector<std::size_t> vertex_base, face_base;
  std::vector<Mat4> eye_from_object;
  // Written in full by the vertex stage before they are read.
  uninitialized_vector<Screen> screen;
  uninitialized_vector<std::uint8_t> outcodes;
  uninitialized_vector<float> varyings;
  std::vector<float> face_colors;
  std::vector<Chunk> chunks;
  std::unique_ptr<Arena> arena;  // kept while the thread count stays
};

namespace {

class Pipeline {
 public:
  // Unclamped: colors are never clamped, and run() writes them to a float image too.
  Pipeline(const Scene& scene, const RenderOptions& options, Renderer::Workspace& w, bool unclamped = false)
      : scene_(scene),
        width_(options.width.value_or(scene.width)),
        height_(options.height.value_or(scene.height)),
        model_(options.model.value_or(scene.model)),
        shading_(options.shading.value_or(scene.shading) == Shading::normals ? Shading::phong
                                                                             : options.shading.value_or(scene.shading)),
        show_normals_(options.shading.value_or(scene.shading) == Shading::normals),
        unclamped_(unclamped),
        threads_(!GLINT_THREADS       ? 1
                 : options.threads > 0 ? options.threads
                                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))),
        lights_(eye_space_lights(scene)),
        cancel_(options.cancel),
        tiles_x_((width_ + tile_size - 1) / tile_size),
        tiles_y_((height_ + tile_size - 1) / tile_size),
        vertex_base_(w.vertex_base),
        face_base_(w.face_base),
        eye_from_object_(w.eye_from_object),
        screen_(w.screen),
        outcodes_(w.outcodes),
        varyings_(w.varyings),
        face_colors_(w.face_colors),
        chunks_(w.chunks),
        arena_(w.arena) {
    vertex_base_.clear();
    face_base_.clear();
    const float aspect = static_cast<float>(width_) / static_cast<float>(height_);
    clip_from_eye_ = clip_from_eye(scene.camera, aspect);
    eye_from_world_ = eye_from_world(scene.camera);
    // Guard band: x and y are clipped only far outside the viewport, so that
    // fixed-point edge functions stay well inside 64 bits.
    guard_ = std::max(1.0f, static_cast<float>(1 << 21) / static_cast<float>(std::max(width_, height_)));
    const bool two_sided = scene.light_model.two_sided;
    if (shading_ == Shading::phong) {
      layout_.count = 6;  // eye position, eye normal
    } else if (shading_ == Shading::gouraud) {
      layout_.secondary = scene.light_model.separate_specular || unclamped;
      const int color = layout_.secondary ? 6 : 3;
      layout_.count = two_sided ? 2 * color : color;
      layout_.back = two_sided ? color : -1;
    }
    plane_stride_ = plane_p + 3 * static_cast<std::size_t>(layout_.count);
    kernel_lights_ = make_kernel_lights(lights_);
    // Unclamped renders keep the deferred pass, which writes floats too.
    colors_in_raster_ = (shading_ == Shading::gouraud || shading_ == Shading::flat) && !unclamped_;
  }

  void run(Image& image, RenderTimings* timings, FloatImage* floats = nullptr) {
    using clock = std::chrono::steady_clock;
    if (floats) {
      floats->width = width_, floats->height = height_;
      floats->rgb.resize(static_cast<std::size_t>(width_) * height_ * 3);
      for (std::size_t i = 0; i < floats->rgb.size(); i += 3)
        floats->rgb[i] = scene_.background.r, floats->rgb[i + 1] = scene_.background.g,
        floats->rgb[i + 2] = scene_.background.b;
      floats_ = floats->rgb.data();
    }
    if (!arena_ || arena_->threads() != threads_) arena_ = std::make_unique<Arena>(threads_);
    arena_->execute([&] {
      const auto t0 = clock::now();
      vertex_stage();
      check_indices();
      const auto tv = clock::now();
      setup_stage();
      check_indices();
      gather_clip_vertices();
      const auto t1 = clock::now();
      tile_stage(image, timings);
      const auto t2 = clock::now();
      if (timings) {
        timings->geometry = std::chrono::duration<double, std::milli>(tv - t0).count();
        timings->binning = std::chrono::duration<double, std::milli>(t1 - tv).count();
        const double tiles = std::chrono::duration<double, std::milli>(t2 - t1).count();
        // The tile stage interleaves raster and shading; split its wall time by their CPU time.
        const double busy = double(raster_ns_.load() + shade_ns_.load());
        timings->raster = busy > 0 ? tiles * double(raster_ns_.load()) / busy : tiles;
        timings->shading = tiles - timings->raster;
      }
    });
  }

 private:
  void check_cancel() const {
    if (cancel_ && cancel_->load(std::memory_order_relaxed)) throw Cancelled();
  }

  // Vertex indices are checked where the stages read them, with no pass of
  // their own: a stage that meets an index past its mesh's vertices notes the
  // triangle and reads no further; check_indices then names the first such
  // triangle, whichever thread met it.
  void note_bad_face(std::size_t face) {
    std::size_t seen = bad_face_.load(std::memory_order_relaxed);
    while (face < seen && !bad_face_.compare_exchange_weak(seen, face, std::memory_order_relaxed)) {
    }
  }
  // The first of n triangles (indices from face `first` of `mesh` on) with an
  // index past the mesh's vertices, or no_face.
  static std::size_t first_bad_face(const Mesh& mesh, const std::uint32_t* indices, std::size_t first, std::size_t n) {
    std::uint32_t top = 0;
    for (std::size_t k = 0; k < 3 * n; ++k) top = std::max(top, indices[k]);
    if (top < mesh.positions.size()) return no_face;
    std::size_t k = 0;
    while (k + 1 < n && std::max({indices[3 * k], indices[3 * k + 1], indices[3 * k + 2]}) < mesh.positions.size()) ++k;
    return first + k;
  }
  void check_indices() const {
    const std::size_t face = bad_face_.load();
    if (face == no_face) return;
    const std::size_t o = std::upper_bound(face_base_.begin(), face_base_.end(), face) - face_base_.begin() - 1;
    const Mesh& mesh = *scene_.objects[o].mesh;
    const std::size_t t = face - face_base_[o];
    const std::uint32_t top = std::max({mesh.indices[3 * t], mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]});
    throw InputError("",
                     "the mesh's triangle " + std::to_string(t) + " refers to vertex " + std::to_string(top) + " of " +
                         std::to_string(mesh.positions.size()),
                     0, 0, "objects[" + std::to_string(o) + "]");
  }

  // --- vertex stage -------------------------------------------------------

  void vertex_stage() {
    std::size_t total = 0, faces = 0;
    for (const Object& o : scene_.objects) {
      vertex_base_.push_back(total);
      face_base_.push_back(faces);
      total += o.mesh->positions.size();
      faces += o.mesh->triangle_count();
    }
    vertex_count_ = total;
    face_count_ = faces;
    eye_from_object_.clear();
    reserve_huge(screen_, total);
    reserve_huge(outcodes_, total);
    reserve_huge(varyings_, total * static_cast<std::size_t>(layout_.count));
    screen_.resize(total);
    outcodes_.resize(total);
    // Per vertex: gouraud's lit colors, phong's eye position and normal.
    varyings_.resize(total * static_cast<std::size_t>(layout_.count));
    if (shading_ == Shading::flat) face_colors_.resize(faces * (scene_.light_model.two_sided ? 6 : 3));

    for (std::size_t o = 0; o < scene_.objects.size(); ++o) {
      const Object& object = scene_.objects[o];
      const Mesh& mesh = *object.mesh;
      const Mat4 eye_from_object = eye_from_world_ * world_from_object(object.transform);
      const Mat3 normals = normal_matrix(eye_from_object);
      eye_from_object_.push_back(eye_from_object);
      const std::size_t base = vertex_base_[o];
      parallel_ranges(0, mesh.positions.size(), 4096, [&](std::size_t begin, std::size_t end) {
        transform_vertices(object, eye_from_object, normals, base, begin, end);
      });
      if (shading_ == Shading::flat)
        parallel_ranges(0, mesh.triangle_count(), 4096, [&](std::size_t begin, std::size_t end) {
          light_faces(object, eye_from_object, normals, face_base_[o], begin, end);
        });
    }
  }

  void transform_vertices(const Object& object, const Mat4& eye_from_object, const Mat3& normals, std::size_t base,
                          std::size_t begin, std::size_t end) {
    const Mesh& mesh = *object.mesh;
    const int k = layout_.count;
    const std::size_t n = end - begin;
    VertexInput in{};
    in.positions = &mesh.positions[begin].x;
    in.normals = shading_ == Shading::flat ? nullptr : &mesh.normals[begin].x;
    in.n = n;
    std::copy_n(glm::value_ptr(eye_from_object), 16, in.eye_from_object);
    std::copy_n(glm::value_ptr(clip_from_eye_), 16, in.clip_from_eye);
    std::copy_n(glm::value_ptr(normals), 9, in.normal_matrix);
    in.guard = guard_;
    in.width = width_, in.height = height_;
    VertexOutput out{};
    out.screen = reinterpret_cast<std::int32_t*>(&screen_[base + begin]);
    out.outcodes = &outcodes_[base + begin];
    if (shading_ == Shading::phong) out.eye_and_normal = &varyings_[(base + begin) * 6];
    // Gouraud: eye-space positions and normals of the block, SoA for the lighting kernel.
    thread_local std::vector<float> soa;
    if (shading_ == Shading::gouraud) {
      soa.resize(6 * n);
      out.px = soa.data(), out.py = out.px + n, out.pz = out.py + n;
      out.nx = out.pz + n, out.ny = out.nx + n, out.nz = out.ny + n;
    }
    glint::transform_vertices(in, out);
    if (shading_ == Shading::gouraud) {
      float* colors = varyings_.data() + (base + begin) * static_cast<std::size_t>(k);
      // Lit at each vertex, colors clamped there.
      const int color = layout_.secondary ? 6 : 3;
      light_batch(object.material, n, out.px, out.py, out.pz, out.nx, out.ny, out.nz, false, colors, k, color);
      if (layout_.back >= 0)
        light_batch(object.back_material, n, out.px, out.py, out.pz, out.nx, out.ny, out.nz, true,
                    colors + layout_.back, k, color);
    }
  }

  // Lights n points into out[i * stride ...]: rgb, then secondary rgb when `color` is 6.
  void light_batch(const Material& m, std::size_t n, const float* px, const float* py, const float* pz, const float* nx,
                   const float* ny, const float* nz, bool negate, float* out, int stride, int color) const {
    KernelInput in{px, py, pz, nx, ny, nz, n, negate, false, !unclamped_};
    thread_local std::vector<float> rgb;
    rgb.resize(6 * n);
    shade_points(kernel_lights_, make_kernel_material(m), model_, scene_.light_model, in, rgb.data());
    const float *r = rgb.data(), *g = r + n, *b = g + n, *sr = b + n, *sg = sr + n, *sb = sg + n;
    for (std::size_t i = 0; i < n; ++i) {
      float* o = out + i * static_cast<std::size_t>(stride);
      o[0] = r[i], o[1] = g[i], o[2] = b[i];
      if (color == 6) o[3] = sr[i], o[4] = sg[i], o[5] = sb[i];
    }
  }

  void light_faces(const Object& object, const Mat4& eye_from_object, const Mat3& normals, std::size_t face_base,
                   std::size_t begin, std::size_t end) {
    const Mesh& mesh = *object.mesh;
    const bool two_sided = scene_.light_model.two_sided;
    const std::size_t stride = two_sided ? 6 : 3;
    if (const std::size_t bad = first_bad_face(mesh, &mesh.indices[3 * begin], begin, end - begin); bad != no_face) {
      note_bad_face(face_base + bad);
      end = bad;
    }
    for (std::size_t f = begin; f < end; ++f) {
      const Vec3 p0 = mesh.positions[mesh.indices[3 * f]];
      const Vec3 p1 = mesh.positions[mesh.indices[3 * f + 1]];
      const Vec3 p2 = mesh.positions[mesh.indices[3 * f + 2]];
      // The face normal, by the triangle's winding, lit at the centroid.
      const Vec3 n = normals * glm::cross(p1 - p0, p2 - p0);
      const float len = glm::length(n);
      const Vec3 normal = len > 0.0f ? n / len : Vec3(0.0f, 0.0f, 1.0f);
      const Vec3 centroid = Vec3(eye_from_object * Vec4((p0 + p1 + p2) / 3.0f, 1.0f));
      float* out = &face_colors_[(face_base + f) * stride];
      const auto color = [&](const Material& m, Vec3 side_normal) {
        const ShadeTerms terms = shade_terms(model_, m, lights_, scene_.light_model, centroid, side_normal);
        return unclamped_ ? Vec3(terms.sum()) : Vec3(lit_color(terms, scene_.light_model).combined());
      };
      const Vec3 c = color(object.material, normal);
      out[0] = c.r, out[1] = c.g, out[2] = c.b;
      if (two_sided) {
        const Vec3 b = color(object.back_material, -normal);
        out[3] = b.r, out[4] = b.g, out[5] = b.b;
      }
    }
  }

  // The viewport transform, then snapping.
  Screen to_screen(const Vec4& clip) const {
    const float oow = 1.0f / clip.w;
    const float w2 = static_cast<float>(width_) * 0.5f, h2 = static_cast<float>(height_) * 0.5f;
    return {snap(clip.x * oow * w2 + w2), snap(clip.y * oow * h2 + h2), clip.z * oow * 0.5f + 0.5f, oow};
  }

  // --- setup: clip, snap, cull, bin ---------------------------------------

  void setup_stage() {
    const std::size_t chunks = std::max<std::size_t>(1, std::min<std::size_t>(4 * threads_, face_count_ / 2048 + 1));
    chunks_.resize(chunks);
    const std::size_t tiles = static_cast<std::size_t>(tiles_x_) * tiles_y_;
    parallel_each(0, chunks, [&](std::size_t c) {
      Chunk& chunk = chunks_[c];
      chunk.screen.clear();
      chunk.varyings.clear();
      chunk.bins.resize(tiles);
      for (auto& bin : chunk.bins) bin.clear();
      const std::size_t begin = face_count_ * c / chunks, end = face_count_ * (c + 1) / chunks;
      std::size_t object = std::upper_bound(face_base_.begin(), face_base_.end(), begin) - face_base_.begin() - 1;
      for (std::size_t f = begin; f < end; ++object) {
        // The chunk's triangles of this object.
        const std::size_t object_end = object + 1 < face_base_.size() ? std::min(end, face_base_[object + 1]) : end;
        if (!setup_object(chunk, static_cast<std::uint32_t>(object), f, object_end)) break;
        f = object_end;
      }
    });
  }

  // Appends the chunks' clip-generated vertices to the shared arrays, where
  // the rasterizer kernel finds them (chunk.clip_base on).
  void gather_clip_vertices() {
    std::size_t total = vertex_count_;
    for (Chunk& chunk : chunks_) {
      chunk.clip_base = static_cast<std::uint32_t>(total);
      total += chunk.screen.size();
    }
    const auto k = static_cast<std::size_t>(layout_.count);
    // The kernel addresses vertices and their varyings by 32-bit offsets: at
    // most 4 words a vertex of screen, or k varyings a vertex plus 12 (a
    // gouraud back face's secondary colors).
    batched_raster_ = total * std::max<std::size_t>(4, k) + 12 < (std::size_t{1} << 31);
    if (batched_raster_ && total > vertex_count_) {
      screen_.resize(total);
      varyings_.resize(total * k);
      for (const Chunk& chunk : chunks_) {
        std::copy(chunk.screen.begin(), chunk.screen.end(), screen_.begin() + chunk.clip_base);
        std::copy(chunk.varyings.begin(), chunk.varyings.end(), varyings_.begin() + chunk.clip_base * k);
      }
    }
    raster_colors_ = {};
    if (shading_ == Shading::gouraud) {
      raster_colors_.varyings = varyings_.data();
      raster_colors_.stride = layout_.count;
      raster_colors_.back = layout_.back >= 0 ? layout_.back : 0;
      raster_colors_.secondary = layout_.secondary;
    } else if (shading_ == Shading::flat) {
      raster_colors_.faces = face_colors_.data();
      raster_colors_.two_sided = scene_.light_model.two_sided;
    }
  }

  // Sets up faces [begin, end) of one object, in order, a batch at a time;
  // false where it met an index past the mesh's vertices.
  bool setup_object(Chunk& chunk, std::uint32_t object, std::size_t begin, std::size_t end) {
    const Mesh& mesh = *scene_.objects[object].mesh;
    const auto base = static_cast<std::uint32_t>(vertex_base_[object]);
    const bool flat = shading_ == Shading::flat;
    // The kernel addresses vertices by 32-bit word offsets.
    const bool batched = vertex_count_ < (std::size_t{1} << 29);
    constexpr std::size_t batch = 256, room = batch + 16;
    Triangle triangles[room];
    std::int32_t tile[room], i_lo[room], i_hi[room], j_lo[room], j_hi[room];
    std::size_t past = no_face;
    const SetupOutput out{triangles, tile, i_lo, i_hi, j_lo, j_hi, &past};
    for (std::size_t f = begin; f < end; f += batch) {
      check_cancel();
      const std::size_t n = std::min(batch, end - f);
      const std::uint32_t* indices = mesh.indices.data() + 3 * (f - face_base_[object]);
      if (!batched) {
        if (const std::size_t bad = first_bad_face(mesh, indices, f, n); bad != no_face) {
          note_bad_face(bad);
          return false;
        }
        for (std::size_t k = 0; k < n; ++k) {
          const std::uint32_t idx[3] = {base + indices[3 * k], base + indices[3 * k + 1], base + indices[3 * k + 2]};
          assemble(chunk, idx, static_cast<std::uint32_t>(f + k), object);
        }
        continue;
      }
      const SetupInput in{indices,
                          base,
                          static_cast<std::uint32_t>(mesh.positions.size()),
                          reinterpret_cast<const std::int32_t*>(screen_.data()),
                          width_,
                          height_,
                          static_cast<std::uint32_t>(flat ? f : object) << 1,
                          flat ? 2u : 0u,
                          tiles_x_};
      const std::size_t kept = setup_triangles(in, n, out);
      if (past != no_face) {  // the kernel stopped at an index past the mesh's vertices
        note_bad_face(f + past);
        return false;
      }
      for (std::size_t k = 0; k < kept; ++k) {
        if (tile[k] >= 0) {
          chunk.bins[static_cast<std::size_t>(tile[k])].push_back(triangles[k]);
        } else if (tile[k] == several_tiles) {
          bin(chunk, triangles[k], i_lo[k], i_hi[k], j_lo[k], j_hi[k]);
        } else {
          assemble(chunk, triangles[k].v, static_cast<std::uint32_t>(f + triangles[k].info), object);
        }
      }
    }
    return true;
  }

  // Signed distance of a clip-space point to clip plane p (inside >= 0).
  float plane_distance(const Vec4& c, int plane) const {
    switch (plane) {
      case 0:
        return c.w + c.z;  // near
      case 1:
        return c.w - c.z;  // far
      case 2:
        return guard_ * c.w + c.x;  // left (guard band)
      case 3:
        return guard_ * c.w - c.x;  // right
      case 4:
        return guard_ * c.w + c.y;  // bottom
      default:
        return guard_ * c.w - c.y;  // top
    }
  }

  // A vertex's varyings: the vertex stage's, or its chunk's for a vertex clipping made.
  const float* varyings_of(const Chunk& chunk, std::uint32_t v) const {
    const std::size_t k = static_cast<std::size_t>(layout_.count);
    return v < vertex_count_ ? &varyings_[v * k] : &chunk.varyings[(v - vertex_count_) * k];
  }
  const Screen& screen_of(const Chunk& chunk, std::uint32_t v) const {
    return v < vertex_count_ ? screen_[v] : chunk.screen[v - vertex_count_];
  }

  void assemble(Chunk& chunk, const std::uint32_t idx[3], std::uint32_t face, std::uint32_t object) {
    const unsigned c0 = outcodes_[idx[0]], c1 = outcodes_[idx[1]], c2 = outcodes_[idx[2]];
    if (c0 & c1 & c2) return;  // wholly outside one plane
    if (!(c0 | c1 | c2)) {
      setup(chunk, idx[0], idx[1], idx[2], face, object);
      return;
    }
    clip_polygon(chunk, idx, c0 | c1 | c2, face, object);
  }

  // A vertex's clip coordinates, computed as the vertex stage computed them
  // (bit for bit: clipping needs the same values its outcodes came from).
  Vec4 clip_of(std::uint32_t object, std::uint32_t vertex) const {
    const Vec3& p = scene_.objects[object].mesh->positions[vertex - vertex_base_[object]];
    const Vec4 eye = eye_from_object_[object] * Vec4(p, 1.0f);
    return clip_from_eye_ * eye;
  }

  // Sutherland-Hodgman against each plane the triangle crosses, in homogeneous
  // space; new vertices go to the chunk.
  void clip_polygon(Chunk& chunk, const std::uint32_t idx[3], unsigned planes, std::uint32_t face,
                    std::uint32_t object) {
    struct ClipVertex {
      Vec4 clip;
      float varyings[12];
      std::uint32_t index;  // original vertex, or no_triangle when new
    };
    const int k = layout_.count;
    std::vector<ClipVertex> polygon, next;
    for (int i = 0; i < 3; ++i) {
      ClipVertex v{clip_of(object, idx[i]), {}, idx[i]};
      if (k) std::copy_n(varyings_of(chunk, idx[i]), k, v.varyings);
      polygon.push_back(v);
    }
    for (int p = 0; p < 6 && polygon.size() >= 3; ++p) {
      if (!(planes & (1u << p))) continue;
      next.clear();
      for (std::size_t i = 0; i < polygon.size(); ++i) {
        const ClipVertex &a = polygon[i], &b = polygon[(i + 1) % polygon.size()];
        const float da = plane_distance(a.clip, p), db = plane_distance(b.clip, p);
        const bool in_a = da >= 0.0f, in_b = db >= 0.0f;
        if (in_a) next.push_back(a);
        if (in_a != in_b) {
          // Interpolate from the inside vertex, so a shared edge is cut identically.
          const ClipVertex& from = in_a ? a : b;
          const ClipVertex& to = in_a ? b : a;
          const float t = in_a ? da / (da - db) : db / (db - da);
          ClipVertex v;
          v.clip = from.clip + t * (to.clip - from.clip);
          for (int j = 0; j < k; ++j) v.varyings[j] = from.varyings[j] + t * (to.varyings[j] - from.varyings[j]);
          v.index = no_triangle;
          next.push_back(v);
        }
      }
      polygon.swap(next);
    }
    if (polygon.size() < 3) return;
    std::vector<std::uint32_t> ids;
    for (const ClipVertex& v : polygon) {
      if (v.index != no_triangle) {
        ids.push_back(v.index);
        continue;
      }
      ids.push_back(static_cast<std::uint32_t>(vertex_count_ + chunk.screen.size()));
      chunk.screen.push_back(to_screen(v.clip));
      chunk.varyings.insert(chunk.varyings.end(), v.varyings, v.varyings + k);
    }
    for (std::size_t i = 1; i + 1 < ids.size(); ++i) setup(chunk, ids[0], ids[i], ids[i + 1], face, object);
  }

  void setup(Chunk& chunk, std::uint32_t i0, std::uint32_t i1, std::uint32_t i2, std::uint32_t face,
             std::uint32_t object) {
    const Screen &s0 = screen_of(chunk, i0), &s1 = screen_of(chunk, i1), &s2 = screen_of(chunk, i2);
    const std::int64_t x0 = s0.x, y0 = s0.y, x1 = s1.x, y1 = s1.y, x2 = s2.x, y2 = s2.y;
    // Inside the guard band coordinates stay below 2^30; anything else came
    // from a NaN or infinity and draws nothing (and would overflow below).
    constexpr std::int64_t limit = std::int64_t{1} << 30;
    if (std::max({std::abs(x0), std::abs(y0), std::abs(x1), std::abs(y1), std::abs(x2), std::abs(y2)}) > limit) return;
    const std::int64_t area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    if (area == 0) return;  // degenerate after snapping: draws nothing, as in GL
    // Cull what covers no sample inside the viewport.
    const std::int64_t i_lo = std::max<std::int64_t>(ceil_pixel(std::min({x0, x1, x2})), 0);
    const std::int64_t i_hi = std::min<std::int64_t>(floor_pixel(std::max({x0, x1, x2})), width_ - 1);
    const std::int64_t j_lo = std::max<std::int64_t>(ceil_pixel(std::min({y0, y1, y2})), 0);
    const std::int64_t j_hi = std::min<std::int64_t>(floor_pixel(std::max({y0, y1, y2})), height_ - 1);
    if (i_lo > i_hi || j_lo > j_hi) return;
    if (i_hi - i_lo <= 1 && j_hi - j_lo <= 1 && !covers_a_sample(x0, y0, x1, y1, x2, y2, area, i_lo, i_hi, j_lo, j_hi))
      return;  // a tiny triangle between the samples draws nothing
    const float z0 = s0.z, z1 = s1.z, z2 = s2.z;
    if (!(z0 == z0 && z1 == z1 && z2 == z2)) return;  // NaN depth: nothing GL could draw
    const std::uint32_t idx[3] = {i0, i1, i2};
    bin(chunk, make_triangle(idx, face, object, area > 0), i_lo, i_hi, j_lo, j_hi);
  }

  // A drawn triangle, counter-clockwise.
  Triangle make_triangle(const std::uint32_t idx[3], std::uint32_t face, std::uint32_t object, bool front) const {
    Triangle t;
    t.v[0] = idx[0], t.v[1] = front ? idx[1] : idx[2], t.v[2] = front ? idx[2] : idx[1];
    t.info = ((shading_ == Shading::flat ? face : object) << 1) | (front ? 1u : 0u);
    return t;
  }

  // Adds a triangle to the bins of every tile its pixel box [i_lo, i_hi] x [j_lo, j_hi] touches.
  void bin(Chunk& chunk, const Triangle& t, std::int64_t i_lo, std::int64_t i_hi, std::int64_t j_lo,
           std::int64_t j_hi) const {
    for (std::int64_t ty = j_lo >> tile_shift; ty <= j_hi >> tile_shift; ++ty)
      for (std::int64_t tx = i_lo >> tile_shift; tx <= i_hi >> tile_shift; ++tx)
        chunk.bins[static_cast<std::size_t>(ty * tiles_x_ + tx)].push_back(t);
  }

  // Whether a triangle covers any sample (i, j) of a box of at most 2 x 2, by
  // the same edge functions and fill rule as the rasterizer.
  static bool covers_a_sample(std::int64_t x0, std::int64_t y0, std::int64_t x1, std::int64_t y1, std::int64_t x2,
                              std::int64_t y2, std::int64_t area, std::int64_t i_lo, std::int64_t i_hi,
                              std::int64_t j_lo, std::int64_t j_hi) {
    if (area < 0) std::swap(x1, x2), std::swap(y1, y2);  // counter-clockwise
    const std::int64_t X[3] = {x0, x1, x2}, Y[3] = {y0, y1, y2};
    for (std::int64_t j = j_lo; j <= j_hi; ++j)
      for (std::int64_t i = i_lo; i <= i_hi; ++i) {
        bool inside = true;
        for (int k = 0; k < 3 && inside; ++k) {
          const int a = k, b = (k + 1) % 3;
          const std::int64_t dx = X[b] - X[a], dy = Y[b] - Y[a];
          const std::int64_t e = dx * (j * subpixel_one - Y[a]) - dy * (i * subpixel_one - X[a]);
          const bool owns_edge = dy < 0 || (dy == 0 && dx > 0);
          inside = e > 0 || (e == 0 && owns_edge);
        }
        if (inside) return true;
      }
    return false;
  }

  // --- tiles: rasterize, then shade the visible pixels --------------------

  // A triangle as one tile sees it. Its planes over pixel indices, for
  // perspective-correct interpolation, are plane_stride_ floats of
  // TileScratch::planes: vertex 0 in pixel indices (x0, y0), then q = 1/w as
  // q0 + q1 di + q2 dj relative to vertex 0, then p_a = attribute_a / w the
  // same; attribute_a = p_a / q.
  struct TileTriangle {
    const Triangle* tri;
    std::uint32_t face;  // flat shading: the source triangle
    std::uint32_t key;   // phong: the material, object << 1 | back side
  };
  static constexpr int plane_x0 = 0, plane_y0 = 1, plane_q = 2, plane_p = 5;

  // Visible pixels of one material in a tile, structure of arrays.
  struct PhongBatch {
    std::uint32_t key = 0;              // object << 1 | back side
    std::size_t n = 0;                  // pixels
    std::vector<float> soa;             // 6 planes of interpolated position and normal, then 6 of color
    std::vector<std::uint16_t> pixels;  // j * tile_size + i
    std::vector<std::uint32_t> packed;  // the lit pixels' bytes
  };

  struct TileScratch {
    alignas(64) std::uint32_t depth[tile_size * tile_size];  // 4 x 4 blocks, see tile_index
    alignas(64) std::uint32_t ids[tile_size * tile_size];
    std::uint32_t block_max[tile_size * tile_size / 16];  // largest depth of each 4 x 4 block
    std::vector<TileTriangle> triangles;
    std::vector<float> planes;  // plane_stride_ a triangle (grown, never shrunk: its size is not the count)
    std::vector<PhongBatch> batches;
    std::vector<RasterDrawn> drawn;  // what the rasterizer kernel reports, a bin at a time
    std::vector<std::int32_t> pixels;  // phong: the covered pixels, as interpolate_tile lists them
    std::vector<float> interpolated;   // phong, several materials: their varyings, 6 planes
    bool drew = false;               // a pixel passed the depth test
  };

  void tile_stage(Image& image, RenderTimings* timings) {
    image.width = width_;
    image.height = height_;
    reserve_huge(image.rgb, static_cast<std::size_t>(width_) * height_ * 3);
    image.rgb.resize(static_cast<std::size_t>(width_) * height_ * 3);
    bytes_ = image.rgb.data();
    const bool timed = timings != nullptr;
    // One tile per task: tiles differ widely in work (background, silhouettes).
    parallel_each(0, static_cast<std::size_t>(tiles_x_) * tiles_y_, [&](std::size_t t) {
      const auto tile = static_cast<int>(t);
      check_cancel();
      thread_local TileScratch scratch;
      const auto t0 = std::chrono::steady_clock::now();
      const bool drawn = rasterize_tile(tile, scratch);
      const auto t1 = std::chrono::steady_clock::now();
      if (drawn)
        shade_tile(tile, scratch, image);
      else
        fill_background(tile, image);
      if (timed) {
        const auto t2 = std::chrono::steady_clock::now();
        raster_ns_ += std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
        shade_ns_ += std::chrono::duration_cast<std::chrono::nanoseconds>(t2 - t1).count();
      }
    });
  }

  // Rasterizes the tile's triangles; false when none of them drew a pixel.
  bool rasterize_tile(int tile, TileScratch& s) const {
    s.triangles.clear();
    s.drew = false;
    if (std::all_of(chunks_.begin(), chunks_.end(),
                    [&](const Chunk& c) { return c.bins[static_cast<std::size_t>(tile)].empty(); }))
      return false;  // nothing binned here: no buffers to clear
    std::fill(std::begin(s.depth), std::end(s.depth), cleared_depth);
    std::fill(std::begin(s.block_max), std::end(s.block_max), cleared_depth);
    const int tx0 = (tile % tiles_x_) * tile_size, ty0 = (tile / tiles_x_) * tile_size;
    const int tx1 = std::min(tx0 + tile_size, width_) - 1, ty1 = std::min(ty0 + tile_size, height_) - 1;
    const RasterTarget target{s.depth, s.ids, s.block_max};
    for (const Chunk& chunk : chunks_) {
      const auto& bin = chunk.bins[static_cast<std::size_t>(tile)];
      if (!batched_raster_) {
        for (const Triangle& t : bin) rasterize(chunk, t, tx0, ty0, tx1, ty1, s);
        continue;
      }
      RasterInput in{bin.data(),
                     reinterpret_cast<const std::int32_t*>(screen_.data()),
                     static_cast<std::uint32_t>(vertex_count_),
                     chunk.clip_base,
                     tx0,
                     ty0,
                     tx1 - tx0 + 1,
                     ty1 - ty0 + 1,
                     colors_in_raster_ ? &raster_colors_ : nullptr,
                     colors_in_raster_ || !layout_.count ? nullptr : varyings_.data(),
                     layout_.count};
      // The whole bin in one call, so that the kernel's prefetching runs ahead throughout.
      if (s.drawn.size() < bin.size()) s.drawn.resize(bin.size());
      // Room for the planes of every triangle of the bin (each draws at most once).
      if (!colors_in_raster_ && s.planes.size() < (s.triangles.size() + bin.size()) * plane_stride_)
        s.planes.resize(2 * (s.triangles.size() + bin.size()) * plane_stride_);
      RasterDrawn* drawn = s.drawn.data();
      for (std::size_t k = 0; k < bin.size();) {
        if (!colors_in_raster_) in.planes = s.planes.data();  // the kernel writes the drawing triangles' planes
        std::size_t count = 0;
        const std::size_t stop = rasterize_triangles(in, target, k, bin.size(),
                                                     static_cast<std::uint32_t>(s.triangles.size()), drawn, count);
        s.drew |= count > 0;
        if (!colors_in_raster_)
          for (std::size_t d = 0; d < count; ++d) add_triangle(bin[drawn[d].index], s);
        if (stop == bin.size()) break;
        rasterize(chunk, bin[stop], tx0, ty0, tx1, ty1, s);  // too large for the kernel
        k = stop + 1;
      }
    }
    return s.drew;
  }

  // A drawn triangle as the tile keeps it (its planes apart).
  void add_triangle(const Triangle& t, TileScratch& s) const {
    s.triangles.push_back({&t, t.source(), (t.source() << 1) | (scene_.light_model.two_sided && !t.front() ? 1u : 0u)});
  }

  // A drawn triangle's interpolation planes, for the deferred pass: q = 1/w
  // and p_a = attribute_a / w are linear in screen space, attribute_a = p_a / q.
  void add_planes(const Chunk& chunk, const Triangle& t, const RasterDrawn& d, TileScratch& s) const {
    const std::size_t at = s.triangles.size() * plane_stride_;
    add_triangle(t, s);
    if (s.planes.size() < at + plane_stride_) s.planes.resize(2 * (at + plane_stride_));
    const Screen &s0 = screen_of(chunk, t.v[0]), &s1 = screen_of(chunk, t.v[1]), &s2 = screen_of(chunk, t.v[2]);
    const float oow[3] = {s0.oow, s1.oow, s2.oow};
    const float* varyings[3] = {nullptr, nullptr, nullptr};
    if (layout_.count)
      for (int k = 0; k < 3; ++k) varyings[k] = varyings_of(chunk, t.v[k]);
    triangle_planes(d, oow, varyings, layout_.count, s.planes.data() + at);
  }

  // A tile with nothing drawn: the clear color.
  void fill_background(int tile, Image& image) const {
    const int tx0 = (tile % tiles_x_) * tile_size, ty0 = (tile / tiles_x_) * tile_size;
    const int w = std::min(tile_size, width_ - tx0), h = std::min(tile_size, height_ - ty0);
    std::uint8_t row[tile_size * 3];
    for (int i = 0; i < tile_size; ++i)
      row[3 * i] = to_byte(scene_.background.r), row[3 * i + 1] = to_byte(scene_.background.g),
              row[3 * i + 2] = to_byte(scene_.background.b);
    for (int j = 0; j < h; ++j) std::memcpy(image.pixel(tx0, height_ - 1 - (ty0 + j)), row, 3 * std::size_t(w));
  }

  // One triangle too large for the rasterizer kernel (or any, where the
  // kernel cannot address the vertices), in 64-bit edge functions.
  void rasterize(const Chunk& chunk, const Triangle& t, int tx0, int ty0, int tx1, int ty1, TileScratch& s) const {
    const Screen &s0 = screen_of(chunk, t.v[0]), &s1 = screen_of(chunk, t.v[1]), &s2 = screen_of(chunk, t.v[2]);
    const std::int64_t X[3] = {s0.x, s1.x, s2.x};
    const std::int64_t Y[3] = {s0.y, s1.y, s2.y};
    const std::int64_t i0 = std::max<std::int64_t>(ceil_pixel(std::min({X[0], X[1], X[2]})), tx0);
    const std::int64_t i1 = std::min<std::int64_t>(floor_pixel(std::max({X[0], X[1], X[2]})), tx1);
    const std::int64_t j0 = std::max<std::int64_t>(ceil_pixel(std::min({Y[0], Y[1], Y[2]})), ty0);
    const std::int64_t j1 = std::min<std::int64_t>(floor_pixel(std::max({Y[0], Y[1], Y[2]})), ty1);
    if (i0 > i1 || j0 > j1) return;
    // Hidden-surface rejection by 4 x 4 blocks: a pixel's depth is at least the
    // smallest vertex depth (less a margin for rounding), so where every block
    // is already nearer than that, nothing can pass GL_LESS.
    const float z[3] = {s0.z, s1.z, s2.z};
    const float zlow = std::min({z[0], z[1], z[2]});
    const float zlow_clamped = zlow > 0.0f ? (zlow < 1.0f ? zlow : 1.0f) : 0.0f;
    LargeTriangle large;
    large.zmin = static_cast<std::uint32_t>(std::max(0.0f, zlow_clamped * 16777215.0f - 2.0f));
    bool open = false;
    for (int by = (int(j0) - ty0) >> 2; by <= (int(j1) - ty0) >> 2 && !open; ++by)
      for (int bx = (int(i0) - tx0) >> 2; bx <= (int(i1) - tx0) >> 2; ++bx)
        if (s.block_max[by * (tile_size / 4) + bx] > large.zmin) {
          open = true;
          break;
        }
    if (!open) return;

    RasterDrawn d;
    set_up_large(X, Y, z, large, d);
    large.tx0 = tx0, large.ty0 = ty0;
    large.i0 = int(i0), large.i1 = int(i1), large.j0 = int(j0), large.j1 = int(j1);
    // Colors written here (gouraud, flat) come from the same planes as the deferred pass's.
    add_planes(chunk, t, d, s);
    const auto local = static_cast<std::uint32_t>(s.triangles.size() - 1);
    const TileTriangle& tt = s.triangles.back();
    large.value = local;
    if (shading_ == Shading::flat && colors_in_raster_) {
      large.value = packed_color(tt, planes_of(s, local), 0, 0);
    } else if (colors_in_raster_) {
      large.planes = planes_of(s, local);
      large.offset = scene_.light_model.two_sided && !t.front() ? layout_.back : 0;
      large.secondary = layout_.secondary;
    }
    const RasterTarget target{s.depth, s.ids, s.block_max};
    const bool any = rasterize_large(large, target);
    s.drew |= any;
    if (!any || colors_in_raster_) s.triangles.pop_back();
  }

  // A pixel's gouraud or flat color, RGB bytes in the low 24 bits.
  std::uint32_t packed_color(const TileTriangle& t, const float* planes, int i, int j) const {
    float c[3];
    triangle_color(t, planes, i, j, c);
    return std::uint32_t{to_byte(c[0])} | std::uint32_t{to_byte(c[1])} << 8 | std::uint32_t{to_byte(c[2])} << 16;
  }

  const float* planes_of(const TileScratch& s, std::size_t id) const { return s.planes.data() + id * plane_stride_; }

  // The gouraud or flat color of triangle t (its planes) at pixel (i, j), unclamped.
  void triangle_color(const TileTriangle& t, const float* planes, int i, int j, float c[3]) const {
    const bool back = scene_.light_model.two_sided && !t.tri->front();
    if (shading_ == Shading::flat) {
      const float* f = &face_colors_[t.face * (scene_.light_model.two_sided ? 6u : 3u) + (back ? 3 : 0)];
      c[0] = f[0], c[1] = f[1], c[2] = f[2];
      return;
    }
    plane_color(planes, back ? layout_.back : 0, layout_.secondary, i, j, c);
  }

  void shade_tile(int tile, TileScratch& s, Image& image) const {
    const int tx0 = (tile % tiles_x_) * tile_size, ty0 = (tile / tiles_x_) * tile_size;
    const int w = std::min(tile_size, width_ - tx0), h = std::min(tile_size, height_ - ty0);
    const std::uint8_t bg[3] = {to_byte(scene_.background.r), to_byte(scene_.background.g),
                                to_byte(scene_.background.b)};
    auto out_pixel = [&](int i, int j) { return image.pixel(tx0 + i, height_ - 1 - (ty0 + j)); };

    if (shading_ == Shading::phong) {
      shade_tile_phong(s, tx0, ty0, w, h, out_pixel, bg);
      return;
    }
    if (colors_in_raster_) {  // the rasterizer wrote the colors
      write_colors(s, w, h, out_pixel);
      return;
    }
    for_each_visible(s, w, h, out_pixel, bg, [&](int i, int j, std::uint32_t id) {
      float c[3];
      triangle_color(s.triangles[id], planes_of(s, id), tx0 + i, ty0 + j, c);
      put(out_pixel(i, j), c[0], c[1], c[2]);
    });
  }

  // Writes the tile to the image from the packed colors in s.ids, the
  // background where no triangle drew.
  template <class OutPixel>
  void write_colors(const TileScratch& s, int w, int h, OutPixel out_pixel) const {
    const std::uint32_t bg = std::uint32_t{to_byte(scene_.background.r)} |
                             std::uint32_t{to_byte(scene_.background.g)} << 8 |
                             std::uint32_t{to_byte(scene_.background.b)} << 16;
    std::uint8_t* first = out_pixel(0, 0);
    write_tile_colors(s.ids, s.depth, cleared_depth, bg, w, h, first, h > 1 ? out_pixel(0, 1) - first : 0);
  }

  // Calls visit(i, j, id) for each covered pixel of the tile in block order,
  // and writes the background elsewhere; empty 4 x 4 blocks are filled at once.
  template <class OutPixel, class Visit>
  static void for_each_visible(const TileScratch& s, int w, int h, OutPixel out_pixel, const std::uint8_t bg[3],
                               Visit visit) {
    for (int by = 0; by < h; by += 4)
      for (int bx = 0; bx < w; bx += 4) {
        const std::uint32_t* ids = &s.ids[tile_index(bx, by)];
        const std::uint32_t* depth = &s.depth[tile_index(bx, by)];
        std::uint32_t nearest = cleared_depth;
        for (int k = 0; k < 16; ++k) nearest = std::min(nearest, depth[k]);
        const int jn = std::min(4, h - by), in = std::min(4, w - bx);
        for (int j = by; j < by + jn; ++j) {
          if (nearest == cleared_depth) {  // no triangle in the block
            std::uint8_t* out = out_pixel(bx, j);
            for (int i = 0; i < in; ++i, out += 3) out[0] = bg[0], out[1] = bg[1], out[2] = bg[2];
            continue;
          }
          for (int i = bx; i < bx + in; ++i) {
            const int k = (j - by) * 4 + (i - bx);
            if (depth[k] != cleared_depth) {
              visit(i, j, ids[k]);
            } else {
              std::uint8_t* out = out_pixel(i, j);
              out[0] = bg[0], out[1] = bg[1], out[2] = bg[2];
            }
          }
        }
      }
  }

  // Phong shading: interpolate position and normal for every visible pixel
  // into batches that share a material (object and side), then light each
  // batch with the SIMD kernel.
  template <class OutPixel>
  void shade_tile_phong(TileScratch& s, int tx0, int ty0, int w, int h, OutPixel out_pixel,
                        const std::uint8_t bg[3]) const {
    // Each plane holds a whole tile and room for the kernels' whole-vector stores.
    constexpr std::size_t n_max = tile_size * tile_size + 16;
    std::size_t used = 0;  // batches in use; each holds up to a whole tile
    auto batch_of = [&](std::uint32_t key) -> PhongBatch& {
      for (std::size_t b = 0; b < used; ++b)
        if (s.batches[b].key == key) return s.batches[b];
      if (s.batches.size() <= used) s.batches.emplace_back();
      PhongBatch& batch = s.batches[used++];
      batch.key = key;
      batch.n = 0;
      batch.soa.resize(12 * n_max);
      batch.pixels.resize(n_max);
      batch.packed.resize(n_max);
      return batch;
    };
    // One material in the tile, bytes out: interpolated and written in SIMD.
    const std::uint32_t key = s.triangles.front().key;
    if (!floats_ && !show_normals_ &&
        std::all_of(s.triangles.begin(), s.triangles.end(), [&](const TileTriangle& t) { return t.key == key; })) {
      PhongBatch& batch = batch_of(key);
      float* soa = batch.soa.data();
      float* const planes[6] = {soa, soa + n_max, soa + 2 * n_max, soa + 3 * n_max, soa + 4 * n_max, soa + 5 * n_max};
      s.pixels.resize(n_max);
      const auto stride = static_cast<std::uint32_t>(plane_stride_);
      const InterpolateInput interpolate{s.depth, s.ids, s.planes.data(), stride, tx0, ty0};
      const std::size_t n = interpolate_tile(interpolate, planes, s.pixels.data());
      const Object& object = scene_.objects[key >> 1];
      const bool back = key & 1u;
      KernelInput in{planes[0], planes[1], planes[2], planes[3], planes[4], planes[5], n, back, true, true};
      in.packed = batch.packed.data();
      shade_points(kernel_lights_, make_kernel_material(back ? object.back_material : object.material), model_,
                   scene_.light_model, in, soa + 6 * n_max);
      for (std::size_t q = 0; q < n; ++q) s.ids[s.pixels[q]] = batch.packed[q];
      write_colors(s, w, h, out_pixel);
      return;
    }
    if (!floats_ && !show_normals_) {
      // Several materials, bytes out: interpolated in SIMD all at once, then
      // each material's pixels gathered, lit and written back.
      s.interpolated.resize(6 * n_max);
      float* const all[6] = {&s.interpolated[0],         &s.interpolated[n_max],     &s.interpolated[2 * n_max],
                             &s.interpolated[3 * n_max], &s.interpolated[4 * n_max], &s.interpolated[5 * n_max]};
      s.pixels.resize(n_max);
      const auto stride = static_cast<std::uint32_t>(plane_stride_);
      const InterpolateInput interpolate{s.depth, s.ids, s.planes.data(), stride, tx0, ty0};
      const std::size_t n = interpolate_tile(interpolate, all, s.pixels.data());
      PhongBatch* last = nullptr;
      for (std::size_t q = 0; q < n; ++q) {
        const auto p = static_cast<std::size_t>(s.pixels[q]);
        const std::uint32_t k = s.triangles[s.ids[p]].key;
        PhongBatch& batch = last && last->key == k ? *last : batch_of(k);
        last = &batch;
        const std::size_t at = batch.n++;
        for (int a = 0; a < 6; ++a) batch.soa[a * n_max + at] = all[a][q];
        batch.pixels[at] = static_cast<std::uint16_t>(p);  // tile_index
      }
      for (std::size_t b = 0; b < used; ++b) {
        PhongBatch& batch = s.batches[b];
        float* soa = batch.soa.data();
        const Object& object = scene_.objects[batch.key >> 1];
        const bool back = batch.key & 1u;
        KernelInput in{
            soa,  soa + n_max, soa + 2 * n_max, soa + 3 * n_max, soa + 4 * n_max, soa + 5 * n_max, batch.n, back,
            true, true};
        in.packed = batch.packed.data();
        shade_points(kernel_lights_, make_kernel_material(back ? object.back_material : object.material), model_,
                     scene_.light_model, in, soa + 6 * n_max);
        for (std::size_t q = 0; q < batch.n; ++q) s.ids[batch.pixels[q]] = batch.packed[q];
      }
      write_colors(s, w, h, out_pixel);
      return;
    }
    PhongBatch* last = nullptr;
    for_each_visible(s, w, h, out_pixel, bg, [&](int i, int j, std::uint32_t id) {
      const TileTriangle& t = s.triangles[id];
      const float* planes = planes_of(s, id);
      PhongBatch& batch = last && last->key == t.key ? *last : batch_of(t.key);
      last = &batch;
      const float di = float(tx0 + i) - planes[plane_x0], dj = float(ty0 + j) - planes[plane_y0];
      const float* qp = planes + plane_q;
      const float inv = 1.0f / (qp[0] + qp[1] * di + qp[2] * dj);
      float* soa = batch.soa.data();
      const std::size_t q = batch.n++;
      for (int a = 0; a < 6; ++a) {
        const float* pa = planes + plane_p + 3 * a;
        soa[a * n_max + q] = (pa[0] + pa[1] * di + pa[2] * dj) * inv;
      }
      batch.pixels[q] = static_cast<std::uint16_t>(j * tile_size + i);
    });
    const bool sep = scene_.light_model.separate_specular || unclamped_;
    for (std::size_t b = 0; b < used; ++b) {
      PhongBatch& batch = s.batches[b];
      const std::size_t n = batch.n;
      const float* soa = batch.soa.data();
      float* rgb = batch.soa.data() + 6 * n_max;
      const Object& object = scene_.objects[batch.key >> 1];
      const bool back = batch.key & 1u;
      // The kernel renormalizes the interpolated normal and negates it for back faces.
      KernelInput in{soa,  soa + n_max, soa + 2 * n_max, soa + 3 * n_max, soa + 4 * n_max, soa + 5 * n_max, n,
                     back, true, !unclamped_};
      // Bytes from the kernel where only bytes are written.
      std::uint32_t* packed = floats_ || show_normals_ ? nullptr : batch.packed.data();
      in.packed = packed;
      if (show_normals_) {
        // RGB = (N + 1) / 2 for the unit normal lighting would use.
        for (std::size_t q = 0; q < n; ++q) {
          Vec3 normal(in.nx[q], in.ny[q], in.nz[q]);
          const float len = glm::length(normal);
          normal = (len > 0.0f ? normal / len : normal) * (back ? -1.0f : 1.0f);
          for (int c = 0; c < 3; ++c) rgb[c * n + q] = 0.5f * normal[c] + 0.5f, rgb[(3 + c) * n + q] = 0.0f;
        }
      } else {
        shade_points(kernel_lights_, make_kernel_material(back ? object.back_material : object.material), model_,
                     scene_.light_model, in, rgb);
      }
      if (packed) {
        for (std::size_t q = 0; q < n; ++q) {
          const std::uint16_t p = batch.pixels[q];
          std::uint8_t* out = out_pixel(p % tile_size, p / tile_size);
          out[0] = static_cast<std::uint8_t>(packed[q]), out[1] = static_cast<std::uint8_t>(packed[q] >> 8),
          out[2] = static_cast<std::uint8_t>(packed[q] >> 16);
        }
        continue;
      }
      const float *r = rgb, *g = r + n, *bl = g + n, *sr = bl + n, *sg = sr + n, *sb = sg + n;
      for (std::size_t q = 0; q < n; ++q) {
        const std::uint16_t p = batch.pixels[q];
        std::uint8_t* out = out_pixel(p % tile_size, p / tile_size);
        const float cr = sep ? r[q] + sr[q] : r[q], cg = sep ? g[q] + sg[q] : g[q], cb = sep ? bl[q] + sb[q] : bl[q];
        put(out, cr, cg, cb);
      }
    }
  }

  // Writes a pixel's color: as bytes, and unclamped to the float image when there is one.
  void put(std::uint8_t* out, float r, float g, float b) const {
    out[0] = to_byte(r), out[1] = to_byte(g), out[2] = to_byte(b);
    if (floats_) {
      float* f = floats_ + (out - bytes_);
      f[0] = r, f[1] = g, f[2] = b;
    }
  }

  const Scene& scene_;
  int width_, height_;
  IlluminationModel model_;
  Shading shading_;    // normals is drawn as phong, with show_normals_
  bool show_normals_;  // the normals debug view: N as RGB instead of lighting
  bool unclamped_;     // colors never clamped (render_unclamped)
  float* floats_ = nullptr;                // the float image, laid out as the byte image
  const std::uint8_t* bytes_ = nullptr;   // the byte image's first byte
  int threads_;
  std::vector<Light> lights_;
  const std::atomic<bool>* cancel_;
  KernelLights kernel_lights_;
  int tiles_x_, tiles_y_;
  Mat4 clip_from_eye_{1.0f}, eye_from_world_{1.0f};
  float guard_ = 1.0f;
  VaryingLayout layout_;
  std::size_t plane_stride_ = plane_p;  // floats of a tile triangle's planes
  bool batched_raster_ = true;    // the rasterizer kernel can address every vertex
  bool colors_in_raster_ = false;  // gouraud and flat: the rasterizer writes colors, not triangle ids
  RasterColors raster_colors_;

  std::vector<std::size_t>&vertex_base_, &face_base_;
  std::size_t vertex_count_ = 0, face_count_ = 0;
  std::vector<Mat4>& eye_from_object_;
  uninitialized_vector<Screen>& screen_;
  uninitialized_vector<std::uint8_t>& outcodes_;
  uninitialized_vector<float>& varyings_;
  std::vector<float>& face_colors_;
  std::vector<Chunk>& chunks_;
  std::unique_ptr<Arena>& arena_;
  std::atomic<std::int64_t> raster_ns_{0}, shade_ns_{0};
  std::atomic<std::size_t> bad_face_{no_face};  // the first triangle met with an index past its mesh
};

}  // namespace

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

Image render(const Scene& scene, const RenderOptions& options, RenderTimings* timings) {
  return Renderer().render(scene, options, timings);
}

namespace {

// Throws InputError for what a render cannot draw: a malformed mesh, or an
// image of more than options.max_memory at `bytes_per_pixel`. (Indices past
// the mesh's vertices are found by the pipeline, as it reads them.)
void check_render(const Scene& scene, const RenderOptions& options, std::size_t bytes_per_pixel) {
  const int width = options.width.value_or(scene.width);
  const int height = options.height.value_or(scene.height);
  if (width < 1 || height < 1) throw InputError("", "image size must be at least 1x1");
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Mesh* mesh = scene.objects[o].mesh.get();
    const std::string where = "objects[" + std::to_string(o) + "]";
    if (!mesh) throw InputError("", "has no mesh", 0, 0, where);
    if (mesh->normals.size() != mesh->positions.size())
      throw InputError("",
                       "the mesh has " + std::to_string(mesh->positions.size()) + " positions but " +
                           std::to_string(mesh->normals.size()) + " normals",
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
  check_render(scene, options, 3);
  Pipeline(scene, options, *workspace_).run(image, timings);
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
