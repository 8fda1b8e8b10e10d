// The pipeline's shared state and its stages, one file each:
//   vertex.cpp  vertex stage: transform, outcodes, snapping; gouraud and flat lighting
//   setup.cpp   clip in homogeneous space, snap, cull, bin into screen tiles
//   raster.cpp  per tile: rasterize into a tile-sized depth + triangle buffer
//   shade.cpp   per tile: light each visible pixel once (phong) or copy the
//               rasterizer's colors (gouraud, flat), and write the image
//   render.cpp  the public render / Renderer API, running the stages in order
// Triangles are binned in submission order, so each tile sees them in the
// order GL would draw them.
#pragma once

#include "glint/error.hpp"
#include "glint/render.hpp"

#include "render/formats.hpp"
#include "render/kernels.hpp"
#include "util/huge_pages.hpp"
#include "util/threads.hpp"

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace glint::pipeline {

using namespace formats;

inline constexpr std::uint32_t no_triangle = 0xFFFFFFFFu;
inline constexpr std::size_t no_face = SIZE_MAX;
static_assert(tile_size == raster_tile_size);

// floor(a / 256) and ceil(a / 256): the first and last pixel index a sample range covers.
inline std::int64_t floor_pixel(std::int64_t a) { return a >> subpixel_bits; }
inline std::int64_t ceil_pixel(std::int64_t a) { return (a + subpixel_one - 1) >> subpixel_bits; }

// What a vertex carries to the rasterizer besides its position.
struct VaryingLayout {
  int count = 0;           // floats per vertex
  int back = -1;           // gouraud two-sided: offset of the back color
  bool secondary = false;  // gouraud separate specular: each color is primary rgb + secondary rgb
  int tex = -1;            // textures: offset of the texture coordinates (s, t)
};

// A triangle after setup. Vertex indices below the vertex-stage count refer to
// the shared arrays; the others to its chunk's clip-generated vertices.
using Triangle = BinnedTriangle;

// A vertex in window coordinates, as setup and rasterization need it. The
// kernels read it as four 32-bit words.
struct Screen {
  std::int32_t x, y;  // snapped to 1/256 pixel, pixel centers on integers
  float z;            // window depth
  float oow;          // 1/w
};
static_assert(sizeof(Screen) == 4 * sizeof(std::int32_t) && alignof(Screen) == alignof(std::int32_t));

// The triangles of one contiguous range of source triangles, binned by tile.
struct Chunk {
  std::vector<Screen> screen;  // clip-generated vertices
  std::vector<float> varyings;
  std::uint32_t clip_base = 0;              // where screen and varyings are copied to in the shared arrays
  std::vector<std::vector<Triangle>> bins;  // per tile, in submission order
};

}  // namespace glint::pipeline

namespace glint {

// Buffers a Renderer keeps from one render to the next: the workspace its
// stages share.
struct Renderer::Workspace {
  std::vector<std::size_t> vertex_base, face_base;
  std::vector<Mat4> eye_from_object;
  // Written in full by the vertex stage before they are read.
  uninitialized_vector<pipeline::Screen> screen;
  uninitialized_vector<std::uint8_t> outcodes;
  uninitialized_vector<float> varyings;
  std::vector<float> face_colors;
  std::vector<std::uint32_t> face_slots;  // flat shading with textures: each face's material slot
  std::vector<pipeline::Chunk> chunks;
  std::unique_ptr<Arena> arena;  // kept while the thread count stays
  // Multisampling: one sample's image, and the samples' sums.
  Image sample_image;
  uninitialized_vector<std::uint16_t> sample_sums;
};

}  // namespace glint

namespace glint::pipeline {

// One render of one scene: its settings, and the stages as member functions
// over the Renderer's workspace.
class Pipeline {
 public:
  // Unclamped: colors are never clamped, and run() writes them to a float image too.
  Pipeline(const Scene& scene, const RenderOptions& options, Renderer::Workspace& w, bool unclamped = false);

  void run(Image& image, RenderTimings* timings, FloatImage* floats = nullptr);

  // The standard 4x sample positions within a pixel (GL window coordinates,
  // from the pixel's lower left corner), as llvmpipe and most GPUs use them.
  static constexpr float sample_positions[4][2] = {
      {0.375f, 0.125f}, {0.875f, 0.375f}, {0.125f, 0.625f}, {0.625f, 0.875f}};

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
  static std::size_t first_bad_face(const Mesh& mesh, const std::uint32_t* indices, std::size_t first, std::size_t n);
  void check_indices() const;

  // Multisampling: each sample is a pass of setup and tiles with the window
  // moved so that the sample lands on the pixel centers (coverage and depth
  // at the sample), while the deferred pass interpolates at the true center
  // (shading once per pixel for each triangle, as GL does without sample
  // shading); the passes' images are averaged.
  // 4 samples (the only multisample count, the resolve divides by 4).
  void run_samples(Image& image, RenderTimings* timings, FloatImage* floats);
  // Moves the vertex stage's window coordinates by (dx, dy) in 1/256 pixel.
  void shift_screen(std::int32_t dx, std::int32_t dy);
  void stages_after_vertices(Image& image, RenderTimings* timings);
  // The float image cleared to the background color.
  void fill_background(FloatImage& floats) const;

  // --- vertex stage (vertex.cpp) ------------------------------------------

  void vertex_stage();

  void transform_vertices(std::size_t o, const Mat4& eye_from_object, const Mat3& normals, std::size_t base,
                          std::size_t begin, std::size_t end);

  // What one side of material slot `slot` (an object, or one run of its
  // mesh) is lit with: its material and the scene's lights, or, in spectral
  // color, the RGB material and lights that hold the spectral integrals
  // (glint::spectral_lighting).
  struct Lighting {
    const Material& material;
    const LightModel& light_model;
    const std::vector<Light>& lights;
    const KernelLights& kernel;
  };
  Lighting lighting(std::size_t slot, bool back) const;
  // The material slot of object `o`'s run `run` (0 where its mesh has none).
  std::uint32_t slot_of(std::size_t o, std::size_t run) const noexcept {
    return slot_base_[o] + static_cast<std::uint32_t>(run);
  }

  // Lights n points into out[i * stride ...]: rgb, then secondary rgb when `color` is 6.
  // `colors`: each point's vertex color, r, g, b planes, standing for the
  // material colors `cm` names (or null).
  void light_batch(const Lighting& lit, std::size_t n, const float* px, const float* py, const float* pz,
                   const float* nx, const float* ny, const float* nz, bool negate, float* out, int stride, int color,
                   const float* const* colors = nullptr, Object::ColorMaterial cm = {}) const;

  void light_faces(std::size_t o, const Mat4& eye_from_object, const Mat3& normals, std::size_t face_base,
                   std::size_t begin, std::size_t end);

  // The viewport transform, then snapping.
  Screen to_screen(const Vec4& clip) const;

  // --- setup: clip, snap, cull, bin (setup.cpp) ----------------------------

  void setup_stage();

  // Appends the chunks' clip-generated vertices to the shared arrays, where
  // the rasterizer kernel finds them (chunk.clip_base on).
  void gather_clip_vertices();

  // Sets up faces [begin, end) of one object, in order, run by run (each
  // usemtl run is a draw call of its own); false where it met an index past
  // the mesh's vertices.
  bool setup_object(Chunk& chunk, std::uint32_t object, std::size_t begin, std::size_t end);
  // The same for faces of one run, material slot `slot`, a batch at a time.
  bool setup_run(Chunk& chunk, std::uint32_t object, std::uint32_t slot, std::size_t begin, std::size_t end);

  // Signed distance of a clip-space point to clip plane p (inside >= 0).
  float plane_distance(const Vec4& c, int plane) const;

  // A vertex's varyings: the vertex stage's, or its chunk's for a vertex clipping made.
  const float* varyings_of(const Chunk& chunk, std::uint32_t v) const {
    const std::size_t k = static_cast<std::size_t>(layout_.count);
    return v < vertex_count_ ? &w_.varyings[v * k] : &chunk.varyings[(v - vertex_count_) * k];
  }
  const Screen& screen_of(const Chunk& chunk, std::uint32_t v) const {
    return v < vertex_count_ ? w_.screen[v] : chunk.screen[v - vertex_count_];
  }

  // `object` gives the geometry, `slot` the material the triangle is lit with.
  void assemble(Chunk& chunk, const std::uint32_t idx[3], std::uint32_t face, std::uint32_t object, std::uint32_t slot);

  // A vertex's clip coordinates, computed as the vertex stage computed them
  // (bit for bit: clipping needs the same values its outcodes came from).
  Vec4 clip_of(std::uint32_t object, std::uint32_t vertex) const;

  // Sutherland-Hodgman against each plane the triangle crosses, in homogeneous
  // space; new vertices go to the chunk.
  void clip_polygon(Chunk& chunk, const std::uint32_t idx[3], unsigned planes, std::uint32_t face, std::uint32_t object,
                    std::uint32_t slot);

  void setup(Chunk& chunk, std::uint32_t i0, std::uint32_t i1, std::uint32_t i2, std::uint32_t face,
             std::uint32_t slot);

  // A drawn triangle, counter-clockwise.
  Triangle make_triangle(const std::uint32_t idx[3], std::uint32_t face, std::uint32_t slot, bool front) const;

  // Adds a triangle to the bins of every tile its pixel box [i_lo, i_hi] x [j_lo, j_hi] touches.
  void bin(Chunk& chunk, const Triangle& t, std::int64_t i_lo, std::int64_t i_hi, std::int64_t j_lo,
           std::int64_t j_hi) const;

  // Whether a triangle covers any sample (i, j) of a box of at most 2 x 2, by
  // the same edge functions and fill rule as the rasterizer.
  static bool covers_a_sample(std::int64_t x0, std::int64_t y0, std::int64_t x1, std::int64_t y1, std::int64_t x2,
                              std::int64_t y2, std::int64_t area, std::int64_t i_lo, std::int64_t i_hi,
                              std::int64_t j_lo, std::int64_t j_hi);

  // --- tiles: rasterize (raster.cpp), then shade (shade.cpp) ---------------

  // A triangle as one tile sees it. Its planes over pixel indices, for
  // perspective-correct interpolation, are plane_stride_ floats of
  // TileScratch::planes: vertex 0 in pixel indices (x0, y0), then q = 1/w as
  // q0 + q1 di + q2 dj relative to vertex 0, then p_a = attribute_a / w the
  // same; attribute_a = p_a / q.
  struct TileTriangle {
    const Triangle* tri;
    std::uint32_t face;                // flat shading: the source triangle
    std::uint32_t key;                 // phong: the material, object << 1 | back side
    const Texture* texture = nullptr;  // its side's texture, or null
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

  // A batch's room: a whole tile and the kernels' whole-vector stores.
  static constexpr std::size_t batch_points = tile_size * tile_size + 16;

  static constexpr int max_samples = 4;
  // Multisampling in one pass: what the rasterizer draws a tile's samples
  // into, side by side (sample_index order), and the colors each shading
  // layer wrote (layer 0's take the resolved means, then go to the image).
  struct SampleBuffers {
    alignas(64) std::uint32_t depth[max_samples * tile_size * tile_size];
    alignas(64) std::uint32_t ids[max_samples * tile_size * tile_size];
    std::uint32_t block_max[tile_size * tile_size / 16];  // over each 4 x 4 block's samples
    std::uint8_t colors[max_samples][tile_size * tile_size * 3];  // rows of tile_size pixels, from the tile's first
  };

  struct TileScratch {
    alignas(64) std::uint32_t depth[tile_size * tile_size];  // 4 x 4 blocks, see tile_index
    alignas(64) std::uint32_t ids[tile_size * tile_size];
    std::uint32_t block_max[tile_size * tile_size / 16];  // largest depth of each 4 x 4 block
    std::vector<TileTriangle> triangles;
    std::vector<float> planes;  // plane_stride_ a triangle (grown, never shrunk: its size is not the count)
    std::vector<PhongBatch> batches;
    std::vector<RasterDrawn> drawn;    // what the rasterizer kernel reports, a bin at a time
    std::vector<std::int32_t> pixels;  // phong: the covered pixels, as interpolate_tile lists them
    std::vector<float> interpolated;   // phong, several materials: their varyings, 6 planes
    bool drew = false;                 // a pixel passed the depth test
    std::unique_ptr<SampleBuffers> samples;  // multisampling in one pass, made on first use
    // Multisampling: where each sample of each pixel takes its color from
    // (resolve_tile), and the pixels whose samples differ (tile_index), each
    // with its layers' samples and its samples' layers (edge_layout).
    std::uint16_t sources[tile_size * tile_size];
    std::uint32_t edges[tile_size * tile_size];
    std::uint32_t edge_layouts[tile_size * tile_size];
  };

  // The batch of material `key` among the first `used` of s.batches, or a new, empty one.
  PhongBatch& phong_batch(TileScratch& s, std::size_t& used, std::uint32_t key) const;
  // Lights a batch of interpolated positions and normals into batch.packed (clamped bytes).
  void light_bytes(PhongBatch& batch) const;
  // Phong's fast paths: bytes out, position and normal the only varyings
  // (no float image, normals view, vertex colors or textures).
  bool phong_in_bytes() const noexcept { return !floats_ && !show_normals_ && layout_.count == 6; }

  void tile_stage(Image& image, RenderTimings* timings);

  // Rasterizes the tile's triangles; false when none of them drew a pixel.
  bool rasterize_tile(int tile, TileScratch& s) const;

  // A drawn triangle as the tile keeps it (its planes apart).
  void add_triangle(const Triangle& t, TileScratch& s) const;

  // A drawn triangle's interpolation planes, for the deferred pass: q = 1/w
  // and p_a = attribute_a / w are linear in screen space, attribute_a = p_a / q.
  void add_planes(const Chunk& chunk, const Triangle& t, const RasterDrawn& d, TileScratch& s) const;

  // A tile with nothing drawn: the clear color.
  void fill_background(int tile, Image& image) const;
  // The partly written cache lines of the tile's rows in the image, fetched ahead.
  void prefetch_tile_rows(int tile, const Image& image) const;
  // The tile's alpha channel: opaque where `depth` (the tile's, or null: nothing drawn) was written.
  void write_alpha(int tile, const std::uint32_t* depth, std::uint8_t background, Image& image) const;

  // One triangle too large for the rasterizer kernel (or any, where the
  // kernel cannot address the vertices), in 64-bit edge functions.
  // Multisampling in one pass: into each sample's target.
  void rasterize(const Chunk& chunk, const Triangle& t, int tx0, int ty0, int tx1, int ty1, TileScratch& s,
                 const RasterSamples& samples) const;

  // A pixel's gouraud or flat color, RGB bytes in the low 24 bits.
  std::uint32_t packed_color(const TileTriangle& t, const float* planes, int i, int j) const;

  const float* planes_of(const TileScratch& s, std::size_t id) const { return s.planes.data() + id * plane_stride_; }

  // The gouraud or flat color of triangle t (its planes) at pixel (i, j), unclamped.
  void triangle_color(const TileTriangle& t, const float* planes, int i, int j, float c[3]) const;

  // --- textures (shade.cpp) ------------------------------------------------

  // The texture of material slot `slot`'s side, or null.
  const Texture* texture_of(std::uint32_t slot, bool back) const;
  // The levels of detail of the last quads met, by quad and triangle (its
  // planes): the pixels of a quad come one after another in a tile's blocks.
  struct LodCache {
    struct Entry {
      int qx = INT32_MIN, qy = 0;
      const float* planes = nullptr;
      float lod = 0.0f;
    } entries[4];
  };
  // The texel of a triangle (its planes) at pixel (i, j), whose texture
  // coordinates are (s, t), 0..1: the level of detail from the texture
  // coordinates across the pixel's 2 x 2 quad, as llvmpipe computes it for
  // each quad of its framebuffer (rows from the image's top), then
  // GL_LINEAR_MIPMAP_LINEAR with GL_REPEAT.
  void texel(const Texture& texture, const float* planes, int i, int j, float s, float t, float out[3],
             LodCache& lods) const;
  // GL_MODULATE: the primary color times the texel, then the secondary added
  // (separate specular) or, unclamped and without separate specular, the
  // sum of both times the texel.
  void modulate(const float primary[3], const float secondary[3], const float tex[3], float c[3]) const;
  // A gouraud or flat triangle's color at pixel (i, j) as triangle_color's,
  // textured where its material has a texture.
  void textured_color(const TileTriangle& t, const float* planes, int i, int j, float c[3], LodCache& lods) const;

  // Shades the tile into rows of 3-byte pixels: pixel (i, j) of the tile at
  // first + j row + 3 i.
  void shade_tile(int tile, TileScratch& s, std::uint8_t* first, std::ptrdiff_t row) const;
  // Multisampling in one pass: the tile's samples shaded (each pixel once for
  // each distinct triangle its samples hold, at the pixel center) and
  // resolved into the image: each pixel the mean of its samples' bytes.
  void resolve_tile(int tile, TileScratch& s, bool drawn, Image& image) const;
  // Phong in bytes: the shading layers past the first (resolve_tile) lit at
  // their own pixels only, into each layer's colors. ids: the samples' (sample_index order).
  void shade_layers(TileScratch& s, int tx0, int ty0, int edge_count, int layers, const std::uint32_t* ids) const;

  // Writes the tile to the image from the packed colors in s.ids, the
  // background where no triangle drew.
  template <class OutPixel>
  void write_colors(const TileScratch& s, int w, int h, OutPixel out_pixel) const;

  // Calls visit(i, j, id) for each covered pixel of the tile in block order,
  // and writes the background elsewhere; empty 4 x 4 blocks are filled at once.
  template <class OutPixel, class Visit>
  static void for_each_visible(const TileScratch& s, int w, int h, OutPixel out_pixel, const std::uint8_t bg[3],
                               Visit visit);

  // Phong shading: interpolate position and normal for every visible pixel
  // into batches that share a material (object and side), then light each
  // batch with the SIMD kernel.
  template <class OutPixel>
  void shade_tile_phong(TileScratch& s, int tx0, int ty0, int w, int h, OutPixel out_pixel,
                        const std::uint8_t bg[3]) const;

  // Writes a pixel's color: as bytes, and unclamped to the float image when there is one.
  void put(std::uint8_t* out, float r, float g, float b) const;

  const Scene& scene_;
  int width_, height_;
  IlluminationModel model_;
  Shading shading_;                      // normals is drawn as phong, with show_normals_
  bool show_normals_;                    // the normals debug view: N as RGB instead of lighting
  bool unclamped_;                       // colors never clamped (render_unclamped)
  float* floats_ = nullptr;              // the float image, laid out as the byte image
  const std::uint8_t* bytes_ = nullptr;  // the byte image's first byte
  int threads_;
  int samples_;
  // The window's move for the current sample, in 1/256 pixel: added to every
  // snapped vertex, taken off the planes the deferred pass interpolates.
  std::int32_t shift_x_ = 0, shift_y_ = 0;
  // Multisampling in one pass (without a float image): the samples each tile
  // rasterizes at once (1: none), each with the window's move that lands it on
  // the pixel grid; setup's boxes grown to hold them all.
  int tile_samples_ = 1;
  std::int32_t sample_shift_x_[max_samples] = {}, sample_shift_y_[max_samples] = {};
  std::int32_t setup_margin_ = 0;
  // The move the tile's planes are taken back by: the pass's, or sample 0's.
  std::int32_t plane_shift_x() const noexcept { return tile_samples_ > 1 ? sample_shift_x_[0] : shift_x_; }
  std::int32_t plane_shift_y() const noexcept { return tile_samples_ > 1 ? sample_shift_y_[0] : shift_y_; }
  std::vector<Light> lights_;
  const std::atomic<bool>* cancel_;
  KernelLights kernel_lights_;
  // Material slots: every object's runs in order (one for a mesh without).
  struct Slot {
    std::uint32_t object, run;
  };
  std::vector<Slot> slots_;
  std::vector<std::uint32_t> slot_base_;  // each object's first slot
  // Spectral color: each slot's front and back lighting, 2 slot + back.
  struct SpectralSide {
    SpectralLighting lit;
    KernelLights kernel;
  };
  std::vector<SpectralSide> spectral_;
  int tiles_x_, tiles_y_;
  Mat4 clip_from_eye_{1.0f}, eye_from_world_{1.0f};
  float guard_ = 1.0f;
  VaryingLayout layout_;
  std::size_t plane_stride_ = plane_p;  // floats of a tile triangle's planes
  bool batched_raster_ = true;          // the rasterizer kernel can address every vertex
  bool colors_in_raster_ = false;       // gouraud and flat: the rasterizer writes colors, not triangle ids
  bool vertex_colors_ = false;          // an object's vertex colors stand for material colors
  bool textured_ = false;               // a material has a texture: texture coordinates are varyings
  std::size_t face_stride_ = 3;  // flat: floats of w_.face_colors a face (3, or 6 with textures; twice two-sided)
  RasterColors raster_colors_;

  Renderer::Workspace& w_;  // the buffers the stages share, kept by the Renderer
  std::size_t vertex_count_ = 0, face_count_ = 0;
  std::atomic<std::int64_t> raster_ns_{0}, shade_ns_{0};
  std::atomic<std::size_t> bad_face_{no_face};  // the first triangle met with an index past its mesh
};

}  // namespace glint::pipeline
