// Tile shading: phong lights each visible pixel once (a visibility buffer);
// gouraud and flat copy the rasterizer's colors; then the tile is written
// to the image.
#include "render/pipeline.hpp"

#include "glint/texture.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cstring>

namespace glint::pipeline {

// A tile with nothing drawn: the clear color.
void Pipeline::fill_background(int tile, Image& image) const {
  const int tx0 = (tile % tiles_x_) * tile_size, ty0 = (tile / tiles_x_) * tile_size;
  const int w = std::min(tile_size, width_ - tx0), h = std::min(tile_size, height_ - ty0);
  std::uint8_t row[tile_size * 3];
  for (int i = 0; i < tile_size; ++i)
    row[3 * i] = to_byte(scene_.background.r), row[3 * i + 1] = to_byte(scene_.background.g),
            row[3 * i + 2] = to_byte(scene_.background.b);
  stream_rows(row, 0, 3 * w, h, image.pixel(tx0, height_ - 1 - ty0), -3 * std::ptrdiff_t{width_});
}

void Pipeline::shade_tile(int tile, TileScratch& s, std::uint8_t* first, std::ptrdiff_t row) const {
  const int tx0 = (tile % tiles_x_) * tile_size, ty0 = (tile / tiles_x_) * tile_size;
  const int w = std::min(tile_size, width_ - tx0), h = std::min(tile_size, height_ - ty0);
  const std::uint8_t bg[3] = {to_byte(scene_.background.r), to_byte(scene_.background.g), to_byte(scene_.background.b)};
  auto out_pixel = [first, row](int i, int j) { return first + j * row + 3 * i; };

  if (shading_ == Shading::phong) {
    shade_tile_phong(s, tx0, ty0, w, h, out_pixel, bg);
    return;
  }
  if (colors_in_raster_) {  // the rasterizer wrote the colors
    write_colors(s, w, h, out_pixel);
    return;
  }
  LodCache lods;
  for_each_visible(s, w, h, out_pixel, bg, [&](int i, int j, std::uint32_t id) {
    float c[3];
    if (textured_)
      textured_color(s.triangles[id], planes_of(s, id), tx0 + i, ty0 + j, c, lods);
    else
      triangle_color(s.triangles[id], planes_of(s, id), tx0 + i, ty0 + j, c);
    put(out_pixel(i, j), c[0], c[1], c[2]);
  });
}

const Texture* Pipeline::texture_of(std::uint32_t slot, bool back) const {
  const Slot& at = slots_[slot];
  return scene_.objects[at.object].material_of(at.run, back).texture.get();
}

void Pipeline::texel(const Texture& texture, const float* planes, int i, int j, float s, float t, float out[3],
                     LodCache& lods) const {
  const float* q = planes + plane_q;
  const float* ps = planes + plane_p + 3 * layout_.tex;
  const float* pt = ps + 3;
  const auto at = [&](int x, int y, float& s_at, float& t_at) {
    const float di = float(x) - planes[plane_x0], dj = float(y) - planes[plane_y0];
    const float inv = 1.0f / (q[0] + q[1] * di + q[2] * dj);
    s_at = (ps[0] + ps[1] * di + ps[2] * dj) * inv;
    t_at = (pt[0] + pt[1] * di + pt[2] * dj) * inv;
  };
  // The quad's upper left, upper right and lower left pixels (j counts up from the bottom row).
  const int row = height_ - 1 - j;
  const int qx = i >> 1, qy = row >> 1;
  LodCache::Entry& e = lods.entries[(qx & 1) | (qy & 1) << 1];
  if (e.qx != qx || e.qy != qy || e.planes != planes) {
    const int top = height_ - 1 - (row & ~1), left = i & ~1;
    float s0, t0, s1, t1, s2, t2;
    at(left, top, s0, t0);
    at(left + 1, top, s1, t1);
    at(left, top - 1, s2, t2);
    e = {qx, qy, planes, texture_lod(texture, s1 - s0, t1 - t0, s2 - s0, t2 - t0)};
  }
  const float lod = e.lod;
  std::uint8_t rgb[3];
  sample_texture(texture, s, t, lod, rgb);
  for (int c = 0; c < 3; ++c) out[c] = float(rgb[c]) * (1.0f / 255.0f);
}

void Pipeline::modulate(const float primary[3], const float secondary[3], const float tex[3], float c[3]) const {
  for (int k = 0; k < 3; ++k)
    c[k] = scene_.light_model.separate_specular ? primary[k] * tex[k] + secondary[k]
                                                : (primary[k] + secondary[k]) * tex[k];
}

void Pipeline::textured_color(const TileTriangle& t, const float* planes, int i, int j, float c[3],
                              LodCache& lods) const {
  if (!t.texture) {
    triangle_color(t, planes, i, j, c);
    return;
  }
  const bool back = scene_.light_model.two_sided && !t.tri->front();
  // Each attribute as plane_color interpolates it, with one division.
  const float di = float(i) - planes[plane_x0], dj = float(j) - planes[plane_y0];
  const float* q = planes + plane_q;
  const float inv = 1.0f / (q[0] + q[1] * di + q[2] * dj);
  const auto attribute = [&](int a) {
    const float* pa = planes + plane_p + 3 * a;
    return (pa[0] + pa[1] * di + pa[2] * dj) * inv;
  };
  float primary[3], secondary[3] = {0.0f, 0.0f, 0.0f}, tex[3];
  if (shading_ == Shading::flat) {
    const float* f = &w_.face_colors[t.face * face_stride_ + (back ? face_stride_ / 2 : 0)];
    for (int k = 0; k < 3; ++k) primary[k] = f[k], secondary[k] = f[3 + k];
  } else {
    const int offset = back ? layout_.back : 0;
    for (int k = 0; k < 3; ++k) primary[k] = attribute(offset + k);
    if (layout_.secondary)
      for (int k = 0; k < 3; ++k) secondary[k] = attribute(offset + 3 + k);
  }
  texel(*t.texture, planes, i, j, attribute(layout_.tex), attribute(layout_.tex + 1), tex, lods);
  modulate(primary, secondary, tex, c);
}

namespace {

// The shading layers of a pixel whose samples take their colors from
// `sources` (3 bits a sample: the first sample that holds the same triangle,
// or 4, the background; see resolve_tile). Layer 0 shades sample 0's
// triangle; layer m > 0 the m-th other triangle the samples hold, from the
// sample that first holds it, so that the layers past the first are only as
// many as the most triangles one pixel meets. Bits 0-1: the layers past the
// first; bits 2-7: each such layer's sample, 2 bits a layer; bits 8-16: the
// layer whose color each of samples 1-3 takes (3 bits a sample), or 4, the
// background.
constexpr std::uint32_t edge_layout(unsigned sources) {
  unsigned origin = 0, m = 1, firsts = 0, code = 0;
  for (unsigned k = 1; k < 4; ++k) {
    const unsigned from = (sources >> (3 * k)) & 7u, first_here = from == k;
    origin |= (k * first_here) << (2 * m);
    firsts |= first_here << k;
    m += first_here;
    unsigned layer = from;  // 0 (sample 0's) or 4 (the background)
    if (from != 0 && from < 4) {
      layer = 1;
      for (unsigned j = 1; j < from; ++j) layer += (firsts >> j) & 1u;
    }
    code |= layer << (3 * (k - 1));
  }
  return origin | (m - 1) | code << 8;
}

constexpr auto layout_table = [] {
  std::array<std::uint32_t, 1 << 12> table{};
  for (unsigned s = 0; s < table.size(); ++s) table[s] = edge_layout(s);
  return table;
}();

}  // namespace

void Pipeline::resolve_tile(int tile, TileScratch& s, bool drawn, Image& image) const {
  const int tx0 = (tile % tiles_x_) * tile_size, ty0 = (tile / tiles_x_) * tile_size;
  const int w = std::min(tile_size, width_ - tx0), h = std::min(tile_size, height_ - ty0);
  const std::uint8_t bg_alpha = to_byte(scene_.background.a);
  if (!drawn) {
    fill_background(tile, image);
    if (!image.alpha.empty()) write_alpha(tile, nullptr, bg_alpha, image);
    return;
  }
  constexpr std::ptrdiff_t row = tile_size * 3;
  const std::uint8_t bg[3] = {to_byte(scene_.background.r), to_byte(scene_.background.g), to_byte(scene_.background.b)};
  static_assert(max_samples == 4);
  // The samples as drawn (sample_index order); sample 0's go to s.depth and
  // s.ids, which layer 0 is shaded from.
  const std::uint32_t *depth = s.samples->depth, *ids = s.samples->ids;
  // Where each sample of each pixel takes its color from, 3 bits a sample:
  // the first sample j <= k that holds the same triangle (layer j shades the
  // pixels where it is that first), or 4, the background; and the pixels
  // where the samples differ, each with its layout (edge_layout).
  constexpr unsigned background_source = 4;
  const std::uint16_t* sources = s.sources;
  const auto source = [&](int p, int k) { return (sources[p] >> (3 * k)) & 7u; };
  const std::uint32_t* edges = s.edges;
  const std::uint32_t* layouts = s.edge_layouts;
  const SampleClasses classes = classify_samples({depth, ids, s.depth, s.ids}, cleared_depth, w, h,
                                                 layout_table.data(), s.sources, s.edges, s.edge_layouts);
  const int edge_count = classes.edges, layers = classes.layers;
  // Layer 0, sample 0 throughout, into the tile's colors (the edges' means
  // are taken there, then the tile goes to the image at once).
  std::uint8_t* first = s.samples->colors[0];
  const std::uint32_t background = std::uint32_t{bg[0]} | std::uint32_t{bg[1]} << 8 | std::uint32_t{bg[2]} << 16;
  if (colors_in_raster_) {
    write_tile_colors(s.ids, s.depth, cleared_depth, background, w, h, first, row);
  } else {
    shade_tile(tile, s, first, row);
    // Phong's bytes, one material or several: only the layers' own pixels lit.
    const bool sparse = shading_ == Shading::phong && phong_in_bytes();
    if (sparse && layers > 1) shade_layers(s, tx0, ty0, edge_count, layers, ids);
    for (int m = 1; m < (sparse ? 1 : layers); ++m) {
      fill_words(s.depth, std::size(s.depth), cleared_depth);
      for (int e = 0; e < edge_count; ++e)
        if (int(layouts[e] & 3u) >= m) {
          const int p = edges[e], k = (layouts[e] >> (2 * m)) & 3;
          s.depth[p] = depth[sample_index(p, k)], s.ids[p] = ids[sample_index(p, k)];
        }
      shade_tile(tile, s, s.samples->colors[m], row);
    }
  }
  // Where the samples differ: their mean.
  for (int e = 0; e < edge_count; ++e) {
    const int p = edges[e];
    const auto [i, j] = tile_pixel(p);
    std::uint8_t* out = first + j * row + 3 * i;
    unsigned sum[3] = {out[0], out[1], out[2]};  // sample 0, as layer 0 wrote it
    if (colors_in_raster_) {                     // each sample's color is in its ids
      for (int k = 1; k < max_samples; ++k) {
        const std::uint32_t c = source(p, k) == background_source ? background : ids[sample_index(p, k)];
        sum[0] += c & 0xFFu, sum[1] += (c >> 8) & 0xFFu, sum[2] += (c >> 16) & 0xFFu;
      }
    } else {
      const std::ptrdiff_t at = j * row + 3 * i;
      const auto& colors = s.samples->colors;
      const std::uint8_t* from[5] = {out, colors[1] + at, colors[2] + at, colors[3] + at, bg};
      for (int k = 1; k < max_samples; ++k) {
        const std::uint8_t* c = from[(layouts[e] >> (8 + 3 * (k - 1))) & 7u];
        sum[0] += c[0], sum[1] += c[1], sum[2] += c[2];
      }
    }
    for (int c = 0; c < 3; ++c) out[c] = static_cast<std::uint8_t>((sum[c] + 2) >> 2);
  }
  stream_rows(first, row, 3 * w, h, image.pixel(tx0, height_ - 1 - ty0), -3 * std::ptrdiff_t{width_});
  if (image.alpha.empty()) return;
  for (int j = 0; j < h; ++j) {
    std::uint8_t* alpha = &image.alpha[static_cast<std::size_t>(height_ - 1 - (ty0 + j)) * width_ + tx0];
    for (int i = 0; i < w; ++i) {
      const int p = tile_index(i, j);
      unsigned sum = 0;
      for (int k = 0; k < max_samples; ++k) sum += source(p, k) == background_source ? bg_alpha : 255u;
      alpha[i] = static_cast<std::uint8_t>((sum + 2) >> 2);
    }
  }
}

// Writes the tile to the image from the packed colors in s.ids, the
// background where no triangle drew.
template <class OutPixel>
void Pipeline::write_colors(const TileScratch& s, int w, int h, OutPixel out_pixel) const {
  const std::uint32_t bg = std::uint32_t{to_byte(scene_.background.r)} |
                           std::uint32_t{to_byte(scene_.background.g)} << 8 |
                           std::uint32_t{to_byte(scene_.background.b)} << 16;
  std::uint8_t* first = out_pixel(0, 0);
  // Streamed past the caches when nothing reads the tile back (multisampling's
  // resolve reads its pixels again).
  write_tile_colors(s.ids, s.depth, cleared_depth, bg, w, h, first, h > 1 ? out_pixel(0, 1) - first : 0,
                    tile_samples_ == 1);
}

// Calls visit(i, j, id) for each covered pixel of the tile in block order,
// and writes the background elsewhere; empty 4 x 4 blocks are filled at once.
template <class OutPixel, class Visit>
void Pipeline::for_each_visible(const TileScratch& s, int w, int h, OutPixel out_pixel, const std::uint8_t bg[3],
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

Pipeline::PhongBatch& Pipeline::phong_batch(TileScratch& s, std::size_t& used, std::uint32_t key) const {
  for (std::size_t b = 0; b < used; ++b)
    if (s.batches[b].key == key) return s.batches[b];
  if (s.batches.size() <= used) s.batches.emplace_back();
  PhongBatch& batch = s.batches[used++];
  batch.key = key;
  batch.n = 0;
  // The varyings, 6 planes of lit color, and with textures 3 of the texel.
  batch.soa.resize((static_cast<std::size_t>(layout_.count) + (textured_ ? 9 : 6)) * batch_points);
  batch.pixels.resize(batch_points);
  batch.packed.resize(batch_points);
  return batch;
}

void Pipeline::light_bytes(PhongBatch& batch) const {
  constexpr std::size_t n_max = batch_points;
  float* soa = batch.soa.data();
  const bool back = batch.key & 1u;
  const Lighting lit = lighting(batch.key >> 1, back);
  KernelInput in{soa,  soa + n_max, soa + 2 * n_max, soa + 3 * n_max, soa + 4 * n_max, soa + 5 * n_max, batch.n, back,
                 true, true};
  in.packed = batch.packed.data();
  shade_points(lit.kernel, make_kernel_material(lit.material), model_, lit.light_model, in, soa + 6 * n_max);
}

void Pipeline::shade_layers(TileScratch& s, int tx0, int ty0, int edge_count, int layers,
                            const std::uint32_t* ids) const {
  constexpr std::size_t n_max = batch_points;
  for (int m = 1; m < layers; ++m) {
    std::size_t used = 0;
    PhongBatch* last = nullptr;
    for (int e = 0; e < edge_count; ++e) {
      if (int(s.edge_layouts[e] & 3u) < m) continue;
      const int p = s.edges[e], k = (s.edge_layouts[e] >> (2 * m)) & 3;
      const std::uint32_t id = ids[sample_index(p, k)];
      const std::uint32_t key = s.triangles[id].key;
      PhongBatch& batch = last && last->key == key ? *last : phong_batch(s, used, key);
      last = &batch;
      // As interpolate_tile interpolates, in the same order of operations.
      const float* r = planes_of(s, id);
      const auto [i, j] = tile_pixel(p);
      const float di = float(tx0 + i) - r[plane_x0], dj = float(ty0 + j) - r[plane_y0];
      const float inv = 1.0f / ((r[plane_q] + r[plane_q + 1] * di) + r[plane_q + 2] * dj);
      const std::size_t q = batch.n++;
      for (int a = 0; a < interpolated; ++a) {
        const float* pa = r + plane_p + 3 * a;
        batch.soa[a * n_max + q] = ((pa[0] + pa[1] * di) + pa[2] * dj) * inv;
      }
      batch.pixels[q] = static_cast<std::uint16_t>(j * tile_size + i);
    }
    std::uint8_t* colors = s.samples->colors[m];
    for (std::size_t b = 0; b < used; ++b) {
      PhongBatch& batch = s.batches[b];
      light_bytes(batch);
      for (std::size_t q = 0; q < batch.n; ++q) {
        std::uint8_t* out = colors + 3 * std::size_t{batch.pixels[q]};
        const std::uint32_t rgb = batch.packed[q];
        out[0] = static_cast<std::uint8_t>(rgb), out[1] = static_cast<std::uint8_t>(rgb >> 8),
        out[2] = static_cast<std::uint8_t>(rgb >> 16);
      }
    }
  }
}

// Phong shading: interpolate position and normal for every visible pixel
// into batches that share a material (object and side), then light each
// batch with the SIMD kernel.
template <class OutPixel>
void Pipeline::shade_tile_phong(TileScratch& s, int tx0, int ty0, int w, int h, OutPixel out_pixel,
                                const std::uint8_t bg[3]) const {
  constexpr std::size_t n_max = batch_points;
  std::size_t used = 0;  // batches in use; each holds up to a whole tile
  auto batch_of = [&](std::uint32_t key) -> PhongBatch& { return phong_batch(s, used, key); };
  // One material in the tile, bytes out: interpolated and written in SIMD.
  const std::uint32_t key = s.triangles.front().key;
  const bool fast = phong_in_bytes();
  if (fast &&
      std::all_of(s.triangles.begin(), s.triangles.end(), [&](const TileTriangle& t) { return t.key == key; })) {
    PhongBatch& batch = batch_of(key);
    float* soa = batch.soa.data();
    float* const planes[6] = {soa, soa + n_max, soa + 2 * n_max, soa + 3 * n_max, soa + 4 * n_max, soa + 5 * n_max};
    s.pixels.resize(n_max);
    const auto stride = static_cast<std::uint32_t>(plane_stride_);
    const InterpolateInput interpolate{s.depth, s.ids, s.planes.data(), stride, tx0, ty0};
    const std::size_t n = interpolate_tile(interpolate, planes, s.pixels.data());
    batch.n = n;
    light_bytes(batch);
    for (std::size_t q = 0; q < n; ++q) s.ids[s.pixels[q]] = batch.packed[q];
    write_colors(s, w, h, out_pixel);
    return;
  }
  if (fast) {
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
      light_bytes(batch);
      for (std::size_t q = 0; q < batch.n; ++q) s.ids[batch.pixels[q]] = batch.packed[q];
    }
    write_colors(s, w, h, out_pixel);
    return;
  }
  PhongBatch* last = nullptr;
  LodCache lods;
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
    for (int a = 0; a < layout_.count; ++a) {
      const float* pa = planes + plane_p + 3 * a;
      soa[a * n_max + q] = (pa[0] + pa[1] * di + pa[2] * dj) * inv;
    }
    if (t.texture) {
      float tex[3];
      const std::size_t st = static_cast<std::size_t>(layout_.tex) * n_max + q;
      texel(*t.texture, planes, tx0 + i, ty0 + j, soa[st], soa[st + n_max], tex, lods);
      for (int c = 0; c < 3; ++c) soa[(static_cast<std::size_t>(layout_.count) + 6 + c) * n_max + q] = tex[c];
    }
    batch.pixels[q] = static_cast<std::uint16_t>(j * tile_size + i);
  });
  const bool sep = scene_.light_model.separate_specular || unclamped_;
  for (std::size_t b = 0; b < used; ++b) {
    PhongBatch& batch = s.batches[b];
    const std::size_t n = batch.n;
    const float* soa = batch.soa.data();
    float* rgb = batch.soa.data() + static_cast<std::size_t>(layout_.count) * n_max;
    const bool back = batch.key & 1u;
    // The kernel renormalizes the interpolated normal and negates it for back faces.
    KernelInput in{soa,  soa + n_max, soa + 2 * n_max, soa + 3 * n_max, soa + 4 * n_max, soa + 5 * n_max, n,
                   back, true,        !unclamped_};
    if (vertex_colors_) {  // the interpolated vertex colors, for the objects whose material they stand for
      const Object& object = scene_.objects[slots_[batch.key >> 1].object];
      const Object::ColorMaterial cm = back ? object.back_color_material : object.color_material;
      in.colors[0] = soa + 6 * n_max, in.colors[1] = soa + 7 * n_max, in.colors[2] = soa + 8 * n_max;
      in.color_ambient = cm.ambient, in.color_diffuse = cm.diffuse;
    }
    const Texture* texture = textured_ && !show_normals_ ? texture_of(batch.key >> 1, back) : nullptr;
    // Bytes from the kernel where only bytes are written.
    std::uint32_t* packed = floats_ || show_normals_ || texture ? nullptr : batch.packed.data();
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
      const Lighting lit = lighting(batch.key >> 1, back);
      shade_points(lit.kernel, make_kernel_material(lit.material), model_, lit.light_model, in, rgb);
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
    if (texture) {
      const float* tex = batch.soa.data() + (static_cast<std::size_t>(layout_.count) + 6) * n_max;
      for (std::size_t q = 0; q < n; ++q) {
        const std::uint16_t p = batch.pixels[q];
        const float primary[3] = {r[q], g[q], bl[q]}, secondary[3] = {sr[q], sg[q], sb[q]};
        const float texel_rgb[3] = {tex[q], tex[n_max + q], tex[2 * n_max + q]};
        float c[3];
        modulate(primary, secondary, texel_rgb, c);
        put(out_pixel(p % tile_size, p / tile_size), c[0], c[1], c[2]);
      }
      continue;
    }
    for (std::size_t q = 0; q < n; ++q) {
      const std::uint16_t p = batch.pixels[q];
      std::uint8_t* out = out_pixel(p % tile_size, p / tile_size);
      const float cr = sep ? r[q] + sr[q] : r[q], cg = sep ? g[q] + sg[q] : g[q], cb = sep ? bl[q] + sb[q] : bl[q];
      put(out, cr, cg, cb);
    }
  }
}

// Writes a pixel's color: as bytes, and unclamped to the float image when there is one.
void Pipeline::put(std::uint8_t* out, float r, float g, float b) const {
  out[0] = to_byte(r), out[1] = to_byte(g), out[2] = to_byte(b);
  if (floats_) {
    float* f = floats_ + (out - bytes_);
    f[0] = r, f[1] = g, f[2] = b;
  }
}

}  // namespace glint::pipeline
