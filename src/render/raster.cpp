// Tile rasterization: each tile's bins through the rasterizer kernels into
// a tile-sized depth and triangle (or color) buffer.
#include "render/pipeline.hpp"

#include <algorithm>
#include <optional>

namespace glint::pipeline {

// Rasterizes the tile's triangles; false when none of them drew a pixel.
bool Pipeline::rasterize_tile(int tile, TileScratch& s) const {
  s.triangles.clear();
  s.drew = false;
  if (std::all_of(w_.chunks.begin(), w_.chunks.end(),
                  [&](const Chunk& c) { return c.bins[static_cast<std::size_t>(tile)].empty(); }))
    return false;  // nothing binned here: no buffers to clear
  // The targets: the tile's buffers, or with multisampling in one pass each sample's.
  RasterSamples samples;
  samples.count = tile_samples_;
  if (tile_samples_ == 1) {
    samples.target = {s.depth, s.ids, s.block_max};
  } else {
    static_assert(max_samples == max_raster_samples);
    if (!s.samples) s.samples = std::make_unique<SampleBuffers>();
    samples.target = {s.samples->depth, s.samples->ids, s.samples->block_max};
    for (int k = 0; k < tile_samples_; ++k) {
      samples.shift_x[k] = sample_shift_x_[k], samples.shift_y[k] = sample_shift_y_[k];
      samples.colors[k] = raster_colors_;
      samples.colors[k].shift_x = float(sample_shift_x_[k]) / subpixel_one;
      samples.colors[k].shift_y = float(sample_shift_y_[k]) / subpixel_one;
    }
  }
  fill_words(samples.target.depth, std::size_t(samples.count) * tile_size * tile_size, cleared_depth);
  fill_words(samples.target.block_max, tile_size * tile_size / 16, cleared_depth);
  const int tx0 = (tile % tiles_x_) * tile_size, ty0 = (tile / tiles_x_) * tile_size;
  const int tx1 = std::min(tx0 + tile_size, width_) - 1, ty1 = std::min(ty0 + tile_size, height_) - 1;
  // Each bin's first records, fetched before the first bin is drawn.
  for (const Chunk& chunk : w_.chunks)
    if (const auto& bin = chunk.bins[static_cast<std::size_t>(tile)]; !bin.empty()) __builtin_prefetch(bin.data());
  for (const Chunk& chunk : w_.chunks) {
    const auto& bin = chunk.bins[static_cast<std::size_t>(tile)];
    if (!batched_raster_) {
      for (const Triangle& t : bin) rasterize(chunk, t, tx0, ty0, tx1, ty1, s, samples);
      continue;
    }
    RasterInput in{bin.data(),
                   reinterpret_cast<const std::int32_t*>(w_.screen.data()),
                   static_cast<std::uint32_t>(vertex_count_),
                   chunk.clip_base,
                   tx0,
                   ty0,
                   tx1 - tx0 + 1,
                   ty1 - ty0 + 1,
                   colors_in_raster_ ? &raster_colors_ : nullptr,
                   colors_in_raster_ || !layout_.count ? nullptr : w_.varyings.data(),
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
      const auto first_id = static_cast<std::uint32_t>(s.triangles.size());
      const std::size_t stop = samples.count == 1
                                   ? rasterize_triangles(in, samples.target, k, bin.size(), first_id, drawn, count)
                                   : rasterize_triangles(in, samples, k, bin.size(), first_id, drawn, count);
      s.drew |= count > 0;
      if (!colors_in_raster_)
        for (std::size_t d = 0; d < count; ++d) add_triangle(bin[drawn[d].index], s);
      if (stop == bin.size()) break;
      rasterize(chunk, bin[stop], tx0, ty0, tx1, ty1, s, samples);  // too large for the kernel
      k = stop + 1;
    }
  }
  if ((plane_shift_x() | plane_shift_y()) != 0) {
    // A sample's window: the planes' vertex 0 back where it is, so that the
    // deferred pass interpolates at the pixel centers.
    const float dx = float(plane_shift_x()) / subpixel_one, dy = float(plane_shift_y()) / subpixel_one;
    for (std::size_t t = 0; t < s.triangles.size(); ++t) {
      float* planes = s.planes.data() + t * plane_stride_;
      planes[plane_x0] -= dx;
      planes[plane_y0] -= dy;
    }
  }
  return s.drew;
}

// A drawn triangle as the tile keeps it (its planes apart).
void Pipeline::add_triangle(const Triangle& t, TileScratch& s) const {
  const bool back = scene_.light_model.two_sided && !t.front();
  const Texture* texture =
      textured_ ? texture_of(shading_ == Shading::flat ? w_.face_slots[t.source()] : t.source(), back) : nullptr;
  s.triangles.push_back({&t, t.source(), (t.source() << 1) | (back ? 1u : 0u), texture});
}

// A drawn triangle's interpolation planes, for the deferred pass: q = 1/w
// and p_a = attribute_a / w are linear in screen space, attribute_a = p_a / q.
void Pipeline::add_planes(const Chunk& chunk, const Triangle& t, const RasterDrawn& d, TileScratch& s) const {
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

// One triangle too large for the rasterizer kernel (or any, where the
// kernel cannot address the vertices), in 64-bit edge functions, into each
// sample's target.
void Pipeline::rasterize(const Chunk& chunk, const Triangle& t, int tx0, int ty0, int tx1, int ty1, TileScratch& s,
                         const RasterSamples& samples) const {
  const Screen &s0 = screen_of(chunk, t.v[0]), &s1 = screen_of(chunk, t.v[1]), &s2 = screen_of(chunk, t.v[2]);
  const float z[3] = {s0.z, s1.z, s2.z};
  // Hidden-surface rejection by 4 x 4 blocks: a pixel's depth is at least the
  // smallest vertex depth (less a margin for rounding), so where every block
  // is already nearer than that, nothing can pass GL_LESS.
  const float zlow = std::min({z[0], z[1], z[2]});
  const float zlow_clamped = zlow > 0.0f ? (zlow < 1.0f ? zlow : 1.0f) : 0.0f;
  const auto zmin = static_cast<std::uint32_t>(std::max(0.0f, zlow_clamped * depth_scale - 2.0f));
  // The planes come from sample 0's window, as the kernel's do.
  std::optional<std::uint32_t> local;
  bool any = false;
  // Multisampling: each sample's setup, drawn at once at the end.
  LargeTriangle sample_large[max_raster_samples];
  bool sample_drawn[max_raster_samples] = {};
  const RasterTarget& target = samples.target;
  for (int k = 0; k < samples.count; ++k) {
    const std::int64_t dx = samples.shift_x[k], dy = samples.shift_y[k];
    const std::int64_t X[3] = {s0.x + dx, s1.x + dx, s2.x + dx};
    const std::int64_t Y[3] = {s0.y + dy, s1.y + dy, s2.y + dy};
    const std::int64_t i0 = std::max<std::int64_t>(ceil_pixel(std::min({X[0], X[1], X[2]})), tx0);
    const std::int64_t i1 = std::min<std::int64_t>(floor_pixel(std::max({X[0], X[1], X[2]})), tx1);
    const std::int64_t j0 = std::max<std::int64_t>(ceil_pixel(std::min({Y[0], Y[1], Y[2]})), ty0);
    const std::int64_t j1 = std::min<std::int64_t>(floor_pixel(std::max({Y[0], Y[1], Y[2]})), ty1);
    if (i0 > i1 || j0 > j1) continue;
    LargeTriangle large;
    large.zmin = zmin;
    bool open = false;
    for (int by = (int(j0) - ty0) >> 2; by <= (int(j1) - ty0) >> 2 && !open; ++by)
      for (int bx = (int(i0) - tx0) >> 2; bx <= (int(i1) - tx0) >> 2; ++bx)
        if (target.block_max[by * (tile_size / 4) + bx] > large.zmin) {
          open = true;
          break;
        }
    if (!open) continue;

    RasterDrawn d;
    set_up_large(X, Y, z, large, d);
    large.tx0 = tx0, large.ty0 = ty0;
    large.i0 = int(i0), large.i1 = int(i1), large.j0 = int(j0), large.j1 = int(j1);
    if (!local) {
      RasterDrawn d0 = d;
      if (k > 0) {
        const std::int64_t X0[3] = {s0.x + samples.shift_x[0], s1.x + samples.shift_x[0], s2.x + samples.shift_x[0]};
        const std::int64_t Y0[3] = {s0.y + samples.shift_y[0], s1.y + samples.shift_y[0], s2.y + samples.shift_y[0]};
        LargeTriangle unused;
        set_up_large(X0, Y0, z, unused, d0);
      }
      // Colors written here (gouraud, flat) come from the same planes as the deferred pass's.
      add_planes(chunk, t, d0, s);
      local = static_cast<std::uint32_t>(s.triangles.size() - 1);
      if (colors_in_raster_ && (plane_shift_x() | plane_shift_y()) != 0) {
        // Colors at the pixel centers (the ids' planes are moved later).
        float* planes = s.planes.data() + *local * plane_stride_;
        planes[plane_x0] -= float(plane_shift_x()) / subpixel_one;
        planes[plane_y0] -= float(plane_shift_y()) / subpixel_one;
      }
    }
    const TileTriangle& tt = s.triangles[*local];
    large.value = *local;
    if (shading_ == Shading::flat && colors_in_raster_) {
      large.value = packed_color(tt, planes_of(s, *local), 0, 0);
    } else if (colors_in_raster_) {
      large.planes = planes_of(s, *local);
      large.offset = scene_.light_model.two_sided && !t.front() ? layout_.back : 0;
      large.secondary = layout_.secondary;
    }
    if (samples.count == 1) {
      any = rasterize_large(large, target);
    } else {
      sample_large[k] = large;
      sample_drawn[k] = true;
    }
  }
  if (samples.count > 1 && local) any = rasterize_large_samples(sample_large, sample_drawn, target);
  s.drew |= any;
  if (local && (!any || colors_in_raster_)) s.triangles.pop_back();
}

// A pixel's gouraud or flat color, RGB bytes in the low 24 bits.
std::uint32_t Pipeline::packed_color(const TileTriangle& t, const float* planes, int i, int j) const {
  float c[3];
  triangle_color(t, planes, i, j, c);
  return std::uint32_t{to_byte(c[0])} | std::uint32_t{to_byte(c[1])} << 8 | std::uint32_t{to_byte(c[2])} << 16;
}

// The gouraud or flat color of triangle t (its planes) at pixel (i, j), unclamped.
void Pipeline::triangle_color(const TileTriangle& t, const float* planes, int i, int j, float c[3]) const {
  const bool back = scene_.light_model.two_sided && !t.tri->front();
  if (shading_ == Shading::flat) {
    const float* f = &w_.face_colors[t.face * face_stride_ + (back ? face_stride_ / 2 : 0)];
    c[0] = f[0], c[1] = f[1], c[2] = f[2];
    if (textured_) c[0] += f[3], c[1] += f[4], c[2] += f[5];  // primary and secondary apart
    return;
  }
  plane_color(planes, back ? layout_.back : 0, layout_.secondary, i, j, c);
}

}  // namespace glint::pipeline
