// The pipeline: vertex stage -> clipping -> setup -> rasterization into a
// visibility buffer (depth + triangle) -> one shading pass over the visible
// pixels -> 8-bit image.
#include "glint/render.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <thread>

namespace glint {
namespace {

constexpr std::uint32_t no_triangle = 0xFFFFFFFFu;
constexpr int subpixel_bits = 8;  // vertices snap to 1/256 pixel, as Mesa's llvmpipe
constexpr std::int64_t subpixel_one = std::int64_t{1} << subpixel_bits;

// A vertex after the vertex stage, carrying everything that is interpolated.
struct Vertex {
  Vec4 clip{0.0f};                // clip-space position
  Vec3 eye{0.0f};                 // eye-space position (phong)
  Vec3 normal{0.0f};              // eye-space unit normal (phong)
  Color front{0.0f};              // clamped primary color, front material (gouraud)
  Vec3 front_secondary{0.0f};     // clamped specular with separate specular (gouraud)
  Color back{0.0f};               // the same for the back material and -N (two-sided)
  Vec3 back_secondary{0.0f};
  Vec4 window{0.0f};              // x, y, z in window coordinates and 1/w
};

Vertex lerp(const Vertex& a, const Vertex& b, float t) {
  Vertex v;
  v.clip = a.clip + t * (b.clip - a.clip);
  v.eye = a.eye + t * (b.eye - a.eye);
  v.normal = a.normal + t * (b.normal - a.normal);
  v.front = a.front + t * (b.front - a.front);
  v.front_secondary = a.front_secondary + t * (b.front_secondary - a.front_secondary);
  v.back = a.back + t * (b.back - a.back);
  v.back_secondary = a.back_secondary + t * (b.back_secondary - a.back_secondary);
  return v;
}

// A triangle ready to shade: barycentric planes over pixel indices, its vertices.
struct Triangle {
  float l1[3];             // lambda_1 = l1[0] i + l1[1] j + l1[2] at pixel (i, j)
  float l2[3];             // lambda_2, the same
  std::uint32_t v[3];      // vertices, in rasterization order (counter-clockwise)
  std::uint32_t face;      // index of the source triangle (flat colors)
  std::uint32_t object;    // index of the object
  bool front;              // counter-clockwise in window coordinates
};

// The flat colors of one source triangle.
struct FaceColor {
  LitColor front, back;
};

void parallel_for(int threads, std::size_t count, const std::function<void(std::size_t, std::size_t)>& fn) {
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)),
                                              std::max<std::size_t>(count / 1024, 1));
  if (n <= 1) {
    fn(0, count);
    return;
  }
  std::vector<std::jthread> pool;
  for (std::size_t t = 0; t < n; ++t)
    pool.emplace_back([&, t] { fn(count * t / n, count * (t + 1) / n); });
}

std::int64_t snap(float window) {
  // Pixel centers land on integers: llvmpipe subtracts the half-pixel offset,
  // then rounds to the nearest 1/256 (ties to even, as cvtps2dq).
  return static_cast<std::int64_t>(std::nearbyint((window - 0.5f) * static_cast<float>(subpixel_one)));
}

std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
std::int64_t ceil_div(std::int64_t a, std::int64_t b) { return -floor_div(-a, b); }

// Everything one render holds; the stages fill it in order.
class Pipeline {
public:
  Pipeline(const Scene& scene, const RenderOptions& options)
      : scene_(scene),
        width_(options.width.value_or(scene.width)),
        height_(options.height.value_or(scene.height)),
        model_(options.model.value_or(scene.model)),
        shading_(options.shading.value_or(scene.shading)),
        threads_(options.threads > 0 ? options.threads
                                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))),
        lights_(eye_space_lights(scene)) {
    const float aspect = static_cast<float>(width_) / static_cast<float>(height_);
    clip_from_eye_ = clip_from_eye(scene.camera, aspect);
    eye_from_world_ = eye_from_world(scene.camera);
    // Guard band: x and y are clipped only far outside the viewport, so that
    // fixed-point edge functions stay well inside 64 bits.
    guard_ = std::max(1.0f, static_cast<float>(1 << 21) / static_cast<float>(std::max(width_, height_)));
  }

  Image run(RenderTimings* timings) {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    for (std::uint32_t o = 0; o < scene_.objects.size(); ++o) process_object(o);
    const auto t1 = clock::now();
    rasterize();
    const auto t2 = clock::now();
    Image image = shade();
    const auto t3 = clock::now();
    if (timings) {
      auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
      timings->geometry = ms(t0, t1);
      timings->raster = ms(t1, t2);
      timings->shading = ms(t2, t3);
    }
    return image;
  }

private:
  LitColor light(const Material& material, Vec3 position, Vec3 normal) const {
    return glint::shade(model_, material, lights_, scene_.light_model, position, normal);
  }

  // Vertex stage and primitive assembly of one object.
  void process_object(std::uint32_t object_index) {
    const Object& object = scene_.objects[object_index];
    const Mesh& mesh = *object.mesh;
    const Mat4 eye_from_object = eye_from_world_ * object_to_world(object.transform);
    const Mat3 normals = normal_matrix(eye_from_object);
    const bool two_sided = scene_.light_model.two_sided;
    const bool gouraud = shading_ == Shading::gouraud;

    const std::size_t base = vertices_.size();
    vertices_.resize(base + mesh.positions.size());
    parallel_for(threads_, mesh.positions.size(), [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        Vertex& v = vertices_[base + i];
        const Vec4 eye = eye_from_object * Vec4(mesh.positions[i], 1.0f);
        v.eye = Vec3(eye);
        v.clip = clip_from_eye_ * eye;
        const Vec3 n = normals * mesh.normals[i];
        const float len = glm::length(n);
        v.normal = len > 0.0f ? n / len : n;  // GL_NORMALIZE
        if (gouraud) {
          const LitColor f = light(object.material, v.eye, v.normal);
          v.front = f.primary, v.front_secondary = f.secondary;
          if (two_sided) {
            const LitColor b = light(object.back_material, v.eye, -v.normal);
            v.back = b.primary, v.back_secondary = b.secondary;
          }
        }
        window(v);
      }
    });

    const std::size_t faces = mesh.triangle_count();
    const std::size_t face_base = face_colors_.size();
    if (shading_ == Shading::flat) {
      face_colors_.resize(face_base + faces);
      parallel_for(threads_, faces, [&](std::size_t begin, std::size_t end) {
        for (std::size_t f = begin; f < end; ++f) {
          const Vec3 p0 = mesh.positions[mesh.indices[3 * f]];
          const Vec3 p1 = mesh.positions[mesh.indices[3 * f + 1]];
          const Vec3 p2 = mesh.positions[mesh.indices[3 * f + 2]];
          // The face normal, by the triangle's winding, and its centroid.
          const Vec3 n = normals * glm::cross(p1 - p0, p2 - p0);
          const float len = glm::length(n);
          const Vec3 normal = len > 0.0f ? n / len : Vec3(0.0f, 0.0f, 1.0f);
          const Vec3 centroid = Vec3(eye_from_object * Vec4((p0 + p1 + p2) / 3.0f, 1.0f));
          FaceColor& c = face_colors_[face_base + f];
          c.front = light(object.material, centroid, normal);
          if (two_sided) c.back = light(object.back_material, centroid, -normal);
        }
      });
    }

    for (std::size_t f = 0; f < faces; ++f) {
      const std::uint32_t idx[3] = {static_cast<std::uint32_t>(base + mesh.indices[3 * f]),
                                    static_cast<std::uint32_t>(base + mesh.indices[3 * f + 1]),
                                    static_cast<std::uint32_t>(base + mesh.indices[3 * f + 2])};
      assemble(idx, static_cast<std::uint32_t>(face_base + f), object_index);
    }
  }

  void window(Vertex& v) const {
    const float oow = 1.0f / v.clip.w;
    const float w2 = static_cast<float>(width_) * 0.5f, h2 = static_cast<float>(height_) * 0.5f;
    v.window = {v.clip.x * oow * w2 + w2, v.clip.y * oow * h2 + h2, v.clip.z * oow * 0.5f + 0.5f, oow};
  }

  // Signed distances of a clip-space point to the clip planes (inside >= 0).
  float plane_distance(const Vec4& c, int plane) const {
    switch (plane) {
      case 0: return c.w + c.z;           // near
      case 1: return c.w - c.z;           // far
      case 2: return guard_ * c.w + c.x;  // left (guard band)
      case 3: return guard_ * c.w - c.x;  // right
      case 4: return guard_ * c.w + c.y;  // bottom
      default: return guard_ * c.w - c.y; // top
    }
  }

  void assemble(const std::uint32_t idx[3], std::uint32_t face, std::uint32_t object) {
    unsigned outside_all = 0x3F, outside_any = 0;
    for (int k = 0; k < 3; ++k) {
      const Vec4& c = vertices_[idx[k]].clip;
      unsigned code = 0;
      for (int p = 0; p < 6; ++p)
        if (!(plane_distance(c, p) >= 0.0f)) code |= 1u << p;  // NaN counts as outside
      outside_all &= code;
      outside_any |= code;
    }
    if (outside_all) return;  // wholly outside one plane
    if (!outside_any) {
      setup(idx[0], idx[1], idx[2], face, object);
      return;
    }
    // Sutherland-Hodgman against each plane the triangle crosses, in homogeneous space.
    std::vector<std::uint32_t> polygon(idx, idx + 3), next;
    for (int p = 0; p < 6 && polygon.size() >= 3; ++p) {
      if (!(outside_any & (1u << p))) continue;
      next.clear();
      for (std::size_t k = 0; k < polygon.size(); ++k) {
        const std::uint32_t a = polygon[k], b = polygon[(k + 1) % polygon.size()];
        const float da = plane_distance(vertices_[a].clip, p);
        const float db = plane_distance(vertices_[b].clip, p);
        const bool in_a = da >= 0.0f, in_b = db >= 0.0f;
        if (in_a) next.push_back(a);
        if (in_a != in_b) {
          // Interpolate from the inside vertex, so a shared edge is cut identically.
          Vertex v = in_a ? lerp(vertices_[a], vertices_[b], da / (da - db))
                          : lerp(vertices_[b], vertices_[a], db / (db - da));
          window(v);
          next.push_back(static_cast<std::uint32_t>(vertices_.size()));
          vertices_.push_back(v);
        }
      }
      polygon.swap(next);
    }
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) setup(polygon[0], polygon[k], polygon[k + 1], face, object);
  }

  void setup(std::uint32_t i0, std::uint32_t i1, std::uint32_t i2, std::uint32_t face, std::uint32_t object) {
    Triangle t;
    t.v[0] = i0, t.v[1] = i1, t.v[2] = i2;
    t.face = face;
    t.object = object;
    const Vec4 &w0 = vertices_[i0].window, &w1 = vertices_[i1].window, &w2 = vertices_[i2].window;
    const std::int64_t x0 = snap(w0.x), y0 = snap(w0.y), x1 = snap(w1.x), y1 = snap(w1.y),
                       x2 = snap(w2.x), y2 = snap(w2.y);
    const std::int64_t area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    if (area == 0) return;  // degenerate after snapping: draws nothing, as in GL
    t.front = area > 0;
    if (!t.front) std::swap(t.v[1], t.v[2]);
    triangles_.push_back(t);
  }

  // Rasterizes every triangle in order into the depth and triangle buffers.
  void rasterize() {
    const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
    depth_.assign(pixels, 0xFFFFFFu);  // cleared to 1.0 in 24-bit depth
    ids_.assign(pixels, no_triangle);
    for (std::uint32_t id = 0; id < triangles_.size(); ++id) rasterize(id);
  }

  void rasterize(std::uint32_t id) {
    Triangle& t = triangles_[id];
    const Vec4 &w0 = vertices_[t.v[0]].window, &w1 = vertices_[t.v[1]].window,
               &w2 = vertices_[t.v[2]].window;
    const std::int64_t X[3] = {snap(w0.x), snap(w1.x), snap(w2.x)};
    const std::int64_t Y[3] = {snap(w0.y), snap(w1.y), snap(w2.y)};

    // Barycentric and depth planes over pixel indices (sample (i, j) is at
    // fixed-point (i, j) * 256), from the snapped positions.
    const double fx[3] = {double(X[0]) / subpixel_one, double(X[1]) / subpixel_one, double(X[2]) / subpixel_one};
    const double fy[3] = {double(Y[0]) / subpixel_one, double(Y[1]) / subpixel_one, double(Y[2]) / subpixel_one};
    const double dx1 = fx[1] - fx[0], dy1 = fy[1] - fy[0], dx2 = fx[2] - fx[0], dy2 = fy[2] - fy[0];
    const double inv_area = 1.0 / (dx1 * dy2 - dx2 * dy1);
    // lambda_1 = ((i - x0) dy2 - (j - y0) dx2) / area, lambda_2 = ((j - y0) dx1 - (i - x0) dy1) / area
    const double a1 = dy2 * inv_area, b1 = -dx2 * inv_area, c1 = -(a1 * fx[0] + b1 * fy[0]);
    const double a2 = -dy1 * inv_area, b2 = dx1 * inv_area, c2 = -(a2 * fx[0] + b2 * fy[0]);
    t.l1[0] = float(a1), t.l1[1] = float(b1), t.l1[2] = float(c1);
    t.l2[0] = float(a2), t.l2[1] = float(b2), t.l2[2] = float(c2);
    const double z0 = w0.z, dz1 = double(w1.z) - z0, dz2 = double(w2.z) - z0;
    const double za = a1 * dz1 + a2 * dz2, zb = b1 * dz1 + b2 * dz2, zc = z0 + c1 * dz1 + c2 * dz2;

    // Edge functions E_k = (b - a) x (p - a) for edge a -> b, > 0 inside a
    // counter-clockwise triangle. Samples exactly on an edge belong to it when
    // it is a left edge (going down) or a bottom edge (going right).
    std::int64_t ea[3], eb[3], ec[3];
    for (int k = 0; k < 3; ++k) {
      const int a = k, b = (k + 1) % 3;
      const std::int64_t dx = X[b] - X[a], dy = Y[b] - Y[a];
      ea[k] = -dy * subpixel_one;  // per pixel step in i
      eb[k] = dx * subpixel_one;   // per pixel step in j
      const bool owns_edge = dy < 0 || (dy == 0 && dx > 0);
      ec[k] = dx * (-Y[a]) - dy * (-X[a]) - (owns_edge ? 0 : 1);  // test E >= 0
    }
    const std::int64_t min_x = std::min({X[0], X[1], X[2]}), max_x = std::max({X[0], X[1], X[2]});
    const std::int64_t min_y = std::min({Y[0], Y[1], Y[2]}), max_y = std::max({Y[0], Y[1], Y[2]});
    const std::int64_t i0 = std::max<std::int64_t>(ceil_div(min_x, subpixel_one), 0);
    const std::int64_t i1 = std::min<std::int64_t>(floor_div(max_x, subpixel_one), width_ - 1);
    const std::int64_t j0 = std::max<std::int64_t>(ceil_div(min_y, subpixel_one), 0);
    const std::int64_t j1 = std::min<std::int64_t>(floor_div(max_y, subpixel_one), height_ - 1);
    for (std::int64_t j = j0; j <= j1; ++j) {
      std::int64_t e[3];
      for (int k = 0; k < 3; ++k) e[k] = ea[k] * i0 + eb[k] * j + ec[k];
      const std::size_t row = static_cast<std::size_t>(j) * width_;
      for (std::int64_t i = i0; i <= i1; ++i) {
        if ((e[0] | e[1] | e[2]) >= 0) {
          const double z = za * double(i) + zb * double(j) + zc;
          const double clamped = std::clamp(z, 0.0, 1.0);
          const auto depth = static_cast<std::uint32_t>(clamped * 16777215.0 + 0.5);
          const std::size_t p = row + static_cast<std::size_t>(i);
          if (depth < depth_[p]) {  // GL_LESS
            depth_[p] = depth;
            ids_[p] = id;
          }
        }
        e[0] += ea[0], e[1] += ea[1], e[2] += ea[2];
      }
    }
  }

  // Lights each visible pixel once and writes the image, top row first.
  Image shade() const {
    Image image;
    image.width = width_;
    image.height = height_;
    image.rgb.resize(static_cast<std::size_t>(width_) * height_ * 3);
    auto to_byte = [](float c) {
      return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f));
    };
    const std::uint8_t bg[3] = {to_byte(scene_.background.r), to_byte(scene_.background.g),
                                to_byte(scene_.background.b)};
    const bool two_sided = scene_.light_model.two_sided;
    parallel_for(threads_, static_cast<std::size_t>(height_), [&](std::size_t begin, std::size_t end) {
      for (std::size_t j = begin; j < end; ++j) {
        std::uint8_t* out = image.pixel(0, height_ - 1 - static_cast<int>(j));
        for (int i = 0; i < width_; ++i, out += 3) {
          const std::uint32_t id = ids_[j * width_ + i];
          if (id == no_triangle) {
            out[0] = bg[0], out[1] = bg[1], out[2] = bg[2];
            continue;
          }
          const Color c = pixel_color(triangles_[id], float(i), float(j), two_sided);
          out[0] = to_byte(c.r), out[1] = to_byte(c.g), out[2] = to_byte(c.b);
        }
      }
    });
    return image;
  }

  Color pixel_color(const Triangle& t, float i, float j, bool two_sided) const {
    const bool back = two_sided && !t.front;
    if (shading_ == Shading::flat) {
      const FaceColor& f = face_colors_[t.face];
      return (back ? f.back : f.front).combined();
    }
    // Perspective-correct weights: interpolate lambda_k / w_k, divide by the sum.
    const Vertex &v0 = vertices_[t.v[0]], &v1 = vertices_[t.v[1]], &v2 = vertices_[t.v[2]];
    const float l1 = t.l1[0] * i + t.l1[1] * j + t.l1[2];
    const float l2 = t.l2[0] * i + t.l2[1] * j + t.l2[2];
    float w0 = (1.0f - l1 - l2) * v0.window.w, w1 = l1 * v1.window.w, w2 = l2 * v2.window.w;
    const float inv = 1.0f / (w0 + w1 + w2);
    w0 *= inv, w1 *= inv, w2 *= inv;
    if (shading_ == Shading::gouraud) {
      LitColor c;
      if (back) {
        c.primary = w0 * v0.back + w1 * v1.back + w2 * v2.back;
        c.secondary = w0 * v0.back_secondary + w1 * v1.back_secondary + w2 * v2.back_secondary;
      } else {
        c.primary = w0 * v0.front + w1 * v1.front + w2 * v2.front;
        c.secondary = w0 * v0.front_secondary + w1 * v1.front_secondary + w2 * v2.front_secondary;
      }
      return c.combined();
    }
    const Vec3 position = w0 * v0.eye + w1 * v1.eye + w2 * v2.eye;
    Vec3 normal = w0 * v0.normal + w1 * v1.normal + w2 * v2.normal;
    const float len = glm::length(normal);
    if (len > 0.0f) normal /= len;
    const Object& object = scene_.objects[t.object];
    return back ? light(object.back_material, position, -normal).combined()
                : light(object.material, position, normal).combined();
  }

  const Scene& scene_;
  int width_, height_;
  IlluminationModel model_;
  Shading shading_;
  int threads_;
  std::vector<Light> lights_;
  Mat4 clip_from_eye_{1.0f}, eye_from_world_{1.0f};
  float guard_ = 1.0f;

  std::vector<Vertex> vertices_;
  std::vector<Triangle> triangles_;
  std::vector<FaceColor> face_colors_;
  std::vector<std::uint32_t> depth_;
  std::vector<std::uint32_t> ids_;
};

}  // namespace

std::size_t framebuffer_bytes(int width, int height) noexcept {
  // depth (4) + triangle id (4) + RGB (3) per pixel
  return static_cast<std::size_t>(std::max(width, 0)) * static_cast<std::size_t>(std::max(height, 0)) * 11;
}

Image render(const Scene& scene, const RenderOptions& options, RenderTimings* timings) {
  const int width = options.width.value_or(scene.width);
  const int height = options.height.value_or(scene.height);
  if (width < 1 || height < 1) throw InputError("", "image size must be at least 1x1");
  const std::size_t bytes = framebuffer_bytes(width, height);
  if (bytes > options.max_memory)
    throw InputError("", "a " + std::to_string(width) + "x" + std::to_string(height) + " image needs " +
                             std::to_string(bytes >> 20) + " MiB of framebuffers, over the limit of " +
                             std::to_string(options.max_memory >> 20) + " MiB (--max-memory)");
  return Pipeline(scene, options).run(timings);
}

}  // namespace glint
