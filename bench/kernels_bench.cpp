// Micro-benchmarks of the hot kernels: the SIMD lighting kernel against the
// scalar definition, the vertex stage, setup, the rasterizer and the deferred
// pass's interpolation on small triangles like the benchmark meshes', and a
// whole small render.
#include "glint/render.hpp"
#include "render/kernels.hpp"

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>

#include <bit>
#include <cstring>
#include <memory>
#include <random>

namespace {

struct Points {
  std::vector<float> p[3], n[3], out;
  explicit Points(std::size_t count) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (auto* v : {p, n})
      for (int k = 0; k < 3; ++k) v[k].resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      const glint::Vec3 normal = glm::normalize(glint::Vec3(u(rng), u(rng), 1.0f));
      p[0][i] = u(rng), p[1][i] = u(rng), p[2][i] = -3.0f + u(rng);
      n[0][i] = normal.x, n[1][i] = normal.y, n[2][i] = normal.z;
    }
    out.resize(6 * count);
  }
};

std::vector<glint::Light> three_lights() {
  glint::Light sun, point, spot;
  sun.position = {0.3f, 0.5f, 1.0f, 0.0f};
  point.position = {-2.0f, 1.0f, 0.0f, 1.0f};
  point.linear_attenuation = 0.1f;
  spot.position = {0.0f, 3.0f, -2.0f, 1.0f};
  spot.spot_direction = {0.0f, -1.0f, 0.0f};
  spot.spot_cutoff = 30.0f;
  spot.spot_exponent = 8.0f;
  return {sun, point, spot};
}

const glint::Material plastic{
    .diffuse = {0.7f, 0.2f, 0.2f, 1.0f}, .specular = {0.5f, 0.5f, 0.5f, 1.0f}, .shininess = 40.0f};

void BM_ShadePointsSimd(benchmark::State& state) {
  const std::size_t count = static_cast<std::size_t>(state.range(0));
  Points pts(count);
  const auto lights = glint::make_kernel_lights(three_lights());
  const auto material = glint::make_kernel_material(plastic);
  const glint::KernelInput in{pts.p[0].data(), pts.p[1].data(), pts.p[2].data(),
                              pts.n[0].data(), pts.n[1].data(), pts.n[2].data(),
                              count,           false,           true};
  for (auto _ : state) {
    glint::shade_points(lights, material, glint::IlluminationModel::blinn_phong, glint::LightModel{}, in,
                        pts.out.data());
    benchmark::DoNotOptimize(pts.out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * count));
}
BENCHMARK(BM_ShadePointsSimd)->Arg(4096);

void BM_ShadeScalar(benchmark::State& state) {
  const std::size_t count = static_cast<std::size_t>(state.range(0));
  Points pts(count);
  const auto lights = three_lights();
  for (auto _ : state) {
    for (std::size_t i = 0; i < count; ++i) {
      const auto c = glint::shade(glint::IlluminationModel::blinn_phong, plastic, lights, glint::LightModel{},
                                  {pts.p[0][i], pts.p[1][i], pts.p[2][i]}, {pts.n[0][i], pts.n[1][i], pts.n[2][i]});
      benchmark::DoNotOptimize(c);
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * count));
}
BENCHMARK(BM_ShadeScalar)->Arg(4096);

void BM_TransformVertices(benchmark::State& state) {
  const std::size_t count = static_cast<std::size_t>(state.range(0));
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> positions(3 * count), normals(3 * count), eye_and_normal(6 * count);
  for (float& x : positions) x = u(rng);
  for (float& x : normals) x = u(rng);
  std::vector<std::int32_t> screen(4 * count);
  std::vector<std::uint8_t> outcodes(count);
  glint::VertexInput in{};
  in.positions = positions.data(), in.normals = normals.data(), in.n = count;
  const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -3, 1};  // 3 units ahead of the eye
  const float projection[16] = {1.4f, 0, 0, 0, 0, 2.4f, 0, 0, 0, 0, -1.2f, -1, 0, 0, -2.2f, 0};
  std::memcpy(in.eye_from_object, identity, sizeof identity);
  std::memcpy(in.clip_from_eye, projection, sizeof projection);
  const float nm[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::memcpy(in.normal_matrix, nm, sizeof nm);
  in.guard = 8.0f, in.width = 1920, in.height = 1080;
  glint::VertexOutput out{};
  out.screen = screen.data(), out.outcodes = outcodes.data(), out.eye_and_normal = eye_and_normal.data();
  for (auto _ : state) {
    glint::transform_vertices(in, out);
    benchmark::DoNotOptimize(screen.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * count));
}
BENCHMARK(BM_TransformVertices)->Arg(65536);

// Small triangles, 2 to 8 pixels across, scattered over `width` x `height`
// pixels: the vertices as the vertex stage writes them (x and y in 1/256
// pixel, pixel centers on integers, then z and 1/w), three a triangle,
// counter-clockwise.
struct SmallTriangles {
  std::vector<std::int32_t> screen;
  std::vector<std::uint32_t> indices;
  SmallTriangles(std::size_t count, int width, int height, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> x(0.0f, float(width)), y(0.0f, float(height)), depth(0.2f, 0.8f);
    std::uniform_real_distribution<float> size(2.0f, 8.0f), angle(0.0f, 6.2831853f);
    for (std::uint32_t t = 0; t < count; ++t) {
      const float cx = x(rng), cy = y(rng), r = size(rng) / 2, a = angle(rng), z = depth(rng);
      for (int k = 0; k < 3; ++k) {
        const float b = a + 2.0943951f * float(k);  // counter-clockwise
        screen.insert(screen.end(), {static_cast<std::int32_t>((cx + r * std::cos(b)) * 256.0f),
                                     static_cast<std::int32_t>((cy + r * std::sin(b)) * 256.0f),
                                     std::bit_cast<std::int32_t>(z), std::bit_cast<std::int32_t>(1.0f)});
        indices.push_back(3 * t + static_cast<std::uint32_t>(k));
      }
    }
  }
};

void BM_SetupTriangles(benchmark::State& state) {
  constexpr std::size_t batch = 256;  // as the pipeline's setup
  const std::size_t count = static_cast<std::size_t>(state.range(0));
  const SmallTriangles tris(count, 1920, 1080, 5);
  std::vector<glint::BinnedTriangle> kept(batch + 16);
  std::vector<std::int32_t> tile(batch + 16), box(4 * (batch + 16));
  std::size_t past = 0;
  const std::size_t room = batch + 16;
  const glint::SetupOutput out{kept.data(),           tile.data(),           box.data(), box.data() + room,
                               box.data() + 2 * room, box.data() + 3 * room, &past};
  for (auto _ : state) {
    for (std::size_t f = 0; f < count; f += batch) {
      const glint::SetupInput in{tris.indices.data() + 3 * f,
                                 0,
                                 static_cast<std::uint32_t>(3 * count),
                                 tris.screen.data(),
                                 1920,
                                 1080,
                                 0,
                                 0,
                                 30};
      benchmark::DoNotOptimize(glint::setup_triangles(in, std::min(batch, count - f), out));
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * count));
}
BENCHMARK(BM_SetupTriangles)->Arg(65536);

// A 64 x 64 tile's triangles, rasterized into a cleared tile (the clear is
// timed too); ids as for phong, or gouraud colors.
void BM_RasterizeTile(benchmark::State& state) {
  const std::size_t count = static_cast<std::size_t>(state.range(0));
  const bool gouraud = state.range(1) != 0;
  const SmallTriangles tris(count, glint::raster_tile_size, glint::raster_tile_size, 9);
  std::vector<glint::BinnedTriangle> bin(count);
  for (std::uint32_t t = 0; t < count; ++t) bin[t] = {{3 * t, 3 * t + 1, 3 * t + 2}, 1};
  std::vector<float> colors(3 * 3 * count, 0.5f);
  glint::RasterColors raster_colors;
  raster_colors.varyings = colors.data(), raster_colors.stride = 3;
  const auto vertices = static_cast<std::uint32_t>(3 * count);
  const glint::RasterInput in{bin.data(),
                              tris.screen.data(),
                              vertices,
                              vertices,
                              0,
                              0,
                              glint::raster_tile_size,
                              glint::raster_tile_size,
                              gouraud ? &raster_colors : nullptr};
  constexpr int pixels = glint::raster_tile_size * glint::raster_tile_size;
  struct Tile {
    alignas(64) std::uint32_t depth[pixels], ids[pixels], block_max[pixels / 16];
  };
  const auto tile = std::make_unique<Tile>();
  std::vector<glint::RasterDrawn> drawn(count);
  for (auto _ : state) {
    std::fill(std::begin(tile->depth), std::end(tile->depth), 0xFFFFFFu);
    std::fill(std::begin(tile->block_max), std::end(tile->block_max), 0xFFFFFFu);
    std::size_t n = 0;
    glint::rasterize_triangles(in, {tile->depth, tile->ids, tile->block_max}, 0, count, 0, drawn.data(), n);
    benchmark::DoNotOptimize(n);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * count));
}
BENCHMARK(BM_RasterizeTile)->Args({2000, 0})->Args({2000, 1});

// Large triangles through one tile (the tile's pixels are items): two that
// together cover it, drawn as the pipeline draws triangles too large for
// rasterize_triangles, writing ids or gouraud colors.
void BM_RasterizeLarge(benchmark::State& state) {
  const bool gouraud = state.range(0) != 0;
  constexpr int pixels = glint::raster_tile_size * glint::raster_tile_size;
  struct Tile {
    alignas(64) std::uint32_t depth[pixels], ids[pixels], block_max[pixels / 16];
  };
  const auto tile = std::make_unique<Tile>();
  // Counter-clockwise halves of a 300 x 200 pixel quad around the tile at (64, 64), in 1/256 pixel.
  const std::int64_t quads[2][2][3] = {{{-100, 200, 200}, {-50, -50, 150}}, {{-100, 200, -100}, {-50, 150, 150}}};
  glint::LargeTriangle triangles[2];
  float planes[2][5 + 3 * 3];
  for (int t = 0; t < 2; ++t) {
    std::int64_t X[3], Y[3];
    for (int k = 0; k < 3; ++k) X[k] = (64 + quads[t][0][k]) * 256 + 17, Y[k] = (64 + quads[t][1][k]) * 256 + 5;
    const float z[3] = {0.3f, 0.5f, 0.4f}, oow[3] = {1.0f, 0.5f, 0.8f};
    glint::RasterDrawn d;
    glint::set_up_large(X, Y, z, triangles[t], d);
    const float colors[3][3] = {{1, 0.5f, 0}, {0, 1, 0.5f}, {0.5f, 0, 1}};
    const float* const varyings[3] = {colors[0], colors[1], colors[2]};
    glint::triangle_planes(d, oow, varyings, 3, planes[t]);
    glint::LargeTriangle& lt = triangles[t];
    lt.tx0 = lt.ty0 = 64;
    lt.i0 = lt.j0 = 64, lt.i1 = lt.j1 = 127;
    lt.zmin = 0;
    lt.value = static_cast<std::uint32_t>(t);
    if (gouraud) lt.planes = planes[t];
  }
  for (auto _ : state) {
    std::fill(std::begin(tile->depth), std::end(tile->depth), 0xFFFFFFu);
    std::fill(std::begin(tile->block_max), std::end(tile->block_max), 0xFFFFFFu);
    for (const glint::LargeTriangle& t : triangles)
      benchmark::DoNotOptimize(glint::rasterize_large(t, {tile->depth, tile->ids, tile->block_max}));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * pixels));
}
BENCHMARK(BM_RasterizeLarge)->Arg(0)->Arg(1);

// A covered tile's colors to the image's rows (the tile's pixels are items).
void BM_WriteTileColors(benchmark::State& state) {
  constexpr int pixels = glint::raster_tile_size * glint::raster_tile_size;
  std::vector<std::uint32_t> colors(pixels, 0x00336699u), depth(pixels, 5u);
  std::vector<std::uint8_t> image(3 * 1920 * glint::raster_tile_size);
  for (auto _ : state) {
    glint::write_tile_colors(colors.data(), depth.data(), 0xFFFFFFu, 0, glint::raster_tile_size,
                             glint::raster_tile_size, image.data(), 3 * 1920);
    benchmark::DoNotOptimize(image.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * pixels));
}
BENCHMARK(BM_WriteTileColors);

// The deferred pass's interpolation over a whole covered tile, a triangle
// every few pixels along a row.
void BM_InterpolateTile(benchmark::State& state) {
  constexpr int pixels = glint::raster_tile_size * glint::raster_tile_size;
  constexpr std::uint32_t stride = 5 + 3 * glint::interpolated;
  const auto triangles = static_cast<std::uint32_t>(state.range(0));
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.5f, 1.0f);
  std::vector<float> planes(triangles * stride);
  for (float& f : planes) f = u(rng);
  std::vector<std::uint32_t> depth(pixels, 1000), ids(pixels);
  for (int p = 0; p < pixels; ++p) ids[p] = static_cast<std::uint32_t>(p / (pixels / triangles)) % triangles;
  std::vector<float> out[glint::interpolated];
  float* outs[glint::interpolated];
  for (int a = 0; a < glint::interpolated; ++a) out[a].resize(pixels + 16), outs[a] = out[a].data();
  std::vector<std::int32_t> listed(pixels + 16);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        glint::interpolate_tile({depth.data(), ids.data(), planes.data(), stride, 0, 0}, outs, listed.data()));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * pixels));
}
BENCHMARK(BM_InterpolateTile)->Arg(1600);

void BM_RenderDefaultScene(benchmark::State& state) {
  const glint::Scene scene = glint::default_scene();
  for (auto _ : state) benchmark::DoNotOptimize(glint::render(scene, {.width = 512, .height = 512}));
}
BENCHMARK(BM_RenderDefaultScene)->Unit(benchmark::kMillisecond);

}  // namespace
