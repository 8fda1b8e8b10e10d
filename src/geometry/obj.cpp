// Wavefront OBJ loading: the file read in blocks of whole lines, each block
// parsed in parts on the arena's threads, fast_float for the numbers; MTL
// files through tinyobjloader's LoadMtl. Every malformed statement is an
// error naming the file, line and column.
#include "glint/mesh.hpp"
#include "glint/texture.hpp"

#include "platform/platform.hpp"
#include "util/huge_pages.hpp"
#include "util/threads.hpp"

#include <fast_float/fast_float.h>
#include <tiny_obj_loader.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <string_view>

namespace glint {
namespace {

bool is_space(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Parses one OBJ file's statements; numbers via fast_float.
class ObjParser {
 public:
  explicit ObjParser(std::string file) : file_(std::move(file)) {}

  // A later part of a block, parsed ahead on another thread before the parts
  // in front of it are done: then only v, vn, vt, f with positive indices and
  // the statements that carry nothing are taken, and anything else, any
  // error included, throws Speculation (the part is parsed again, in order).
  // Index ranges are checked when the part joins: need_* is how many of each
  // the parts in front must have defined.
  struct Speculation {};
  void speculate() { speculative_ = true; }
  std::size_t need_positions = 0, need_normals = 0, need_texcoords = 0;

  // Appends a part parsed ahead, whose lines come right after this one's;
  // false where its indices reach past what this one defined (nothing joined).
  bool join(const ObjParser& part) {
    if (part.need_positions > positions.size() || part.need_normals > normals.size() ||
        part.need_texcoords > texcoords.size())
      return false;
    const std::size_t faces = part.corner_position.size() / 3;
    const std::size_t base = corner_position.size() / 3;
    for (const Polygon& q : part.polygons) polygons.push_back({q.first_triangle + base, q.corners});
    not_drawn += part.not_drawn;
    if (!part.colors.empty() || !colors.empty()) {  // white where a part had none
      colors.resize(positions.size(), white);
      colors.insert(colors.end(), part.colors.begin(), part.colors.end());
      colors.resize(positions.size() + part.positions.size(), white);
    }
    positions.insert(positions.end(), part.positions.begin(), part.positions.end());
    normals.insert(normals.end(), part.normals.begin(), part.normals.end());
    texcoords.insert(texcoords.end(), part.texcoords.begin(), part.texcoords.end());
    if (part.any_texcoord || any_texcoord) {  // -1 (none) for the corners of a part without
      if (!any_texcoord) corner_texcoord.assign(corner_position.size(), -1);
      any_texcoord = true;
      if (part.any_texcoord)
        corner_texcoord.insert(corner_texcoord.end(), part.corner_texcoord.begin(), part.corner_texcoord.end());
      else
        corner_texcoord.resize(corner_position.size() + part.corner_position.size(), -1);
    }
    non_finite += part.non_finite;
    all_normals = all_normals && part.all_normals;
    if (paired && !part.paired) {
      paired = false;
      corner_normal.assign(corner_position.begin(), corner_position.end());
    }
    corner_position.insert(corner_position.end(), part.corner_position.begin(), part.corner_position.end());
    if (!paired) {
      if (part.paired)
        corner_normal.insert(corner_normal.end(), part.corner_position.begin(), part.corner_position.end());
      else
        corner_normal.insert(corner_normal.end(), part.corner_normal.begin(), part.corner_normal.end());
    }
    if (has_groups) face_groups.insert(face_groups.end(), faces, group);
    if (faces > 0 && first_material.empty() && !current_material.empty()) first_material = current_material;
    line_ += part.line_;
    return true;
  }

  // Room for what a typical file of this size holds (a `v` line is about 30
  // bytes, an `f` line about 40); reserved but untouched memory costs nothing,
  // and what a huge page holds past the parsed mesh is given back after it.
  void reserve(std::size_t bytes) {
    reserve_huge(positions, bytes / 64);
    reserve_huge(normals, bytes / 64);
    reserve_huge(corner_position, bytes / 24);
  }

  // Parses whole lines (the last one may lack its newline).
  void parse(std::string_view text) {
    text_ = text;
    std::size_t pos = 0;
    while (pos < text_.size()) {
      const char* nl = static_cast<const char*>(std::memchr(text_.data() + pos, '\n', text_.size() - pos));
      const std::size_t eol = nl ? static_cast<std::size_t>(nl - text_.data()) : text_.size();
      ++line_;
      line_start_ = pos;
      statement(pos, eol);
      pos = eol + 1;
    }
  }

  static inline const Vec3 white{1.0f, 1.0f, 1.0f};
  std::vector<Vec3> positions, normals;
  std::vector<Vec3> colors;  // empty, or one per position up to the last colored one
  std::vector<Vec2> texcoords;
  mutable std::size_t non_finite = 0;  // NaN or infinite numbers seen

  // Bytes the mesh read so far takes.
  std::size_t bytes() const noexcept {
    return (positions.size() + normals.size() + colors.size()) * sizeof(Vec3) + texcoords.size() * sizeof(Vec2) +
           (corner_position.size() + corner_normal.size() + corner_texcoord.size()) * 4;
  }
  // Face corners: position, normal (or -1), both 0-based; three per triangle.
  // While every corner names the normal of its position's number (the usual
  // v//vn pairing), corner_normal stays empty and `paired` true.
  std::vector<std::uint32_t> corner_position;
  std::vector<std::int32_t> corner_normal;
  // Each corner's texture coordinate (or -1), once any corner has one; empty before.
  std::vector<std::int32_t> corner_texcoord;
  bool any_texcoord = false;
  bool all_normals = true;
  bool paired = true;
  bool has_groups = false;                 // the file has `s` statements
  std::uint32_t group = 0;                 // the smoothing group in force (0: off)
  std::vector<std::uint32_t> face_groups;  // each triangle's group
  std::vector<std::string> mtllibs;
  std::string first_material;  // the usemtl in force at the first face
  std::string current_material;
  // Where `usemtl` changed the material: the first triangle after it and the name.
  std::vector<std::pair<std::size_t, std::string>> run_starts{{0, ""}};
  void use_material(const std::string& name) {
    current_material = name;
    if (run_starts.back().second == name) return;
    if (run_starts.back().first == corner_position.size() / 3)
      run_starts.back().second = name;  // no face since the last usemtl
    else
      run_starts.emplace_back(corner_position.size() / 3, name);
  }
  // Faces of more than three corners, first laid out as a fan around their
  // first corner: the fan's first triangle and the corner count. Those that
  // are not convex are cut again by ear clipping once every position is known.
  struct Polygon {
    std::size_t first_triangle;
    std::size_t corners;
  };
  std::vector<Polygon> polygons;
  std::size_t not_drawn = 0;  // `l` and `p` statements: lines and points, which glint does not draw
  Warnings notes;             // what the file does that is read leniently, by line
  int lines() const noexcept { return line_; }

 private:
  [[noreturn]] void fail(std::size_t at, const std::string& what) const {
    if (speculative_) throw Speculation{};
    throw InputError(file_, what, line_, static_cast<int>(at - line_start_) + 1);
  }

  // The next token in [pos, end): returns false at the end of the line or a comment.
  bool token(std::size_t& pos, std::size_t end, std::string_view& out) const {
    while (pos < end && is_space(text_[pos])) ++pos;
    if (pos >= end || text_[pos] == '#') return false;
    const std::size_t start = pos;
    while (pos < end && !is_space(text_[pos]) && text_[pos] != '#') ++pos;
    out = text_.substr(start, pos - start);
    return true;
  }

  float number(std::string_view tok) const {
    float value = 0.0f;
    const char* first = tok.data();
    if (!tok.empty() && *first == '+') ++first;  // fast_float, like from_chars, takes no '+'
    const auto r = fast_float::from_chars(first, tok.data() + tok.size(), value);
    const std::size_t at = static_cast<std::size_t>(tok.data() - text_.data());
    if (r.ec != std::errc() || r.ptr != tok.data() + tok.size()) fail(at, "'" + std::string(tok) + "' is not a number");
    if (!std::isfinite(value)) ++non_finite;  // drawn as GL would: its triangles are skipped
    return value;
  }

  // Reads the numbers of the rest of a statement: the first `room` into v,
  // and how many there are; fewer than `min` is an error at the statement.
  std::size_t numbers(std::size_t pos, std::size_t end, std::size_t kind_at, std::string_view kind, float* v,
                      std::size_t room, std::size_t min) const {
    std::size_t n = 0;
    std::string_view tok;
    while (token(pos, end, tok)) {
      const float value = number(tok);
      if (n < room) v[n] = value;
      ++n;
    }
    if (n < min)
      fail(kind_at,
           "'" + std::string(kind) + "' needs " + std::to_string(min) + " numbers, found " + std::to_string(n));
    return n;
  }

  void vector3(std::size_t pos, std::size_t end, std::size_t kind_at, std::string_view kind, std::vector<Vec3>& out,
               std::size_t min) {
    float v[3] = {0, 0, 0};
    numbers(pos, end, kind_at, kind, v, 3, min);
    out.emplace_back(v[0], v[1], v[2]);
  }

  // `v x y z [w]` or, as tinyobjloader and assimp read it, `v x y z r g b`:
  // a vertex color. Vertices without one are white once any has one.
  void vertex(std::size_t pos, std::size_t end, std::size_t kind_at) {
    float v[6] = {0, 0, 0, 1, 1, 1};
    const std::size_t n = numbers(pos, end, kind_at, "v", v, 6, 3);
    if (n >= 6 && colors.size() < positions.size()) colors.resize(positions.size(), white);
    positions.emplace_back(v[0], v[1], v[2]);
    if (n >= 6)
      colors.emplace_back(v[3], v[4], v[5]);
    else if (!colors.empty())
      colors.push_back(white);
  }

  // An index of a face corner, resolved to 0-based (negative: relative to the
  // end); `need` is raised to what a speculative part needs defined before it.
  std::int32_t index(std::string_view part, std::string_view ref, std::size_t count, const char* what,
                     std::size_t& need) const {
    const std::size_t at = static_cast<std::size_t>(ref.data() - text_.data());
    long long value = 0;
    const char* first = part.data();
    const auto r = std::from_chars(first, part.data() + part.size(), value);
    if (r.ec != std::errc() || r.ptr != part.data() + part.size())
      fail(at, "'" + std::string(ref) + "' is not a face vertex (v, v/vt, v//vn or v/vt/vn)");
    const auto n = static_cast<long long>(count);
    if (speculative_) {
      if (value <= 0 || value > INT32_MAX) throw Speculation{};
      if (value > n) need = std::max(need, static_cast<std::size_t>(value - n));
      return static_cast<std::int32_t>(value - 1);
    }
    if (value == 0 || value > n || value < -n)
      fail(at, std::string(what) + " index " + std::to_string(value) + " is out of range (" + std::to_string(n) +
                   " defined so far)");
    return static_cast<std::int32_t>(value > 0 ? value - 1 : n + value);
  }

  void face(std::size_t pos, std::size_t end, std::size_t kind_at) {
    std::string_view tok;
    std::int32_t first_p = 0, first_n = 0, first_t = -1, prev_p = 0, prev_n = 0, prev_t = -1;
    int corners = 0;
    while (token(pos, end, tok)) {
      const std::size_t s1 = tok.find('/');
      const std::string_view vpart = tok.substr(0, s1);
      if (vpart.empty())
        fail(static_cast<std::size_t>(tok.data() - text_.data()),
             "face vertex '" + std::string(tok) + "' has no position index");
      const std::int32_t p = index(vpart, tok, positions.size(), "vertex", need_positions);
      std::int32_t n = -1, t = -1;
      if (s1 != std::string_view::npos) {
        const std::size_t s2 = tok.find('/', s1 + 1);
        const std::string_view tpart =
            tok.substr(s1 + 1, s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
        if (!tpart.empty()) t = index(tpart, tok, texcoords.size(), "texture coordinate", need_texcoords);
        if (s2 != std::string_view::npos) {
          const std::string_view npart = tok.substr(s2 + 1);
          if (npart.empty() || npart.find('/') != std::string_view::npos)
            fail(static_cast<std::size_t>(tok.data() - text_.data()),
                 "'" + std::string(tok) + "' is not a face vertex (v, v/vt, v//vn or v/vt/vn)");
          n = index(npart, tok, normals.size(), "normal", need_normals);
        }
      }
      if (n < 0) all_normals = false;
      // A polygon becomes a fan of triangles around its first corner.
      if (corners == 0) first_p = p, first_n = n, first_t = t;
      if (corners >= 2) {
        if (!any_texcoord && (first_t >= 0 || prev_t >= 0 || t >= 0)) {
          any_texcoord = true;
          corner_texcoord.assign(corner_position.size(), -1);
        }
        if (any_texcoord) corner_texcoord.insert(corner_texcoord.end(), {first_t, prev_t, t});
        if (paired && (first_n != first_p || prev_n != prev_p || n != p)) {
          paired = false;
          corner_normal.assign(corner_position.begin(), corner_position.end());
        }
        corner_position.insert(corner_position.end(),
                               {std::uint32_t(first_p), std::uint32_t(prev_p), std::uint32_t(p)});
        if (!paired) corner_normal.insert(corner_normal.end(), {first_n, prev_n, n});
        if (has_groups) face_groups.push_back(group);
      }
      prev_p = p, prev_n = n, prev_t = t;
      ++corners;
    }
    if (corners < 3) fail(kind_at, "a face needs at least 3 vertices, found " + std::to_string(corners));
    if (corners > 3) polygons.push_back({corner_position.size() / 3 - std::size_t(corners - 2), std::size_t(corners)});
    if (first_material.empty() && !current_material.empty()) first_material = current_material;
  }

  void statement(std::size_t pos, std::size_t end) {
    std::string_view kind;
    if (!token(pos, end, kind)) return;
    const std::size_t kind_at = static_cast<std::size_t>(kind.data() - text_.data());
    if (kind == "v") {
      vertex(pos, end, kind_at);
    } else if (kind == "vn") {
      vector3(pos, end, kind_at, kind, normals, 3);
    } else if (kind == "vt") {  // u [v [w]]: (s, t); v defaults to 0, w is not used
      float v[2] = {0, 0};
      numbers(pos, end, kind_at, kind, v, 2, 1);
      texcoords.emplace_back(v[0], v[1]);
    } else if (kind == "f") {
      face(pos, end, kind_at);
    } else if (speculative_ && (kind == "s" || kind == "mtllib" || kind == "usemtl")) {
      throw Speculation{};  // state that the parts in front decide
    } else if (kind == "l" || kind == "p") {
      ++not_drawn;
    } else if (kind == "s") {
      std::string_view value;
      // A bare `s`: tinyobjloader skips it and assimp ignores smoothing
      // groups altogether; here too it changes nothing.
      if (!token(pos, end, value)) return;
      if (!has_groups) face_groups.assign(corner_position.size() / 3, 0);  // faces so far: no group
      has_groups = true;
      if (value == "off") {
        group = 0;
      } else {
        const auto r = std::from_chars(value.data(), value.data() + value.size(), group);
        if (r.ec != std::errc() || r.ptr != value.data() + value.size())
          fail(static_cast<std::size_t>(value.data() - text_.data()),
               "'" + std::string(value) + "' is not a smoothing group (a number or off)");
      }
    } else if (kind == "mtllib" || kind == "usemtl") {
      while (pos < end && is_space(text_[pos])) ++pos;
      std::size_t stop = end;
      while (stop > pos && is_space(text_[stop - 1])) --stop;
      const std::string name(text_.substr(pos, stop - pos));
      if (name.empty() && kind == "usemtl") {
        notes.push_back("line " + std::to_string(line_) +
                        ": 'usemtl' without a name; the faces after it get the default material");
        current_material.clear();
        return;
      }
      if (name.empty()) fail(kind_at, "'" + std::string(kind) + "' needs a name");
      if (kind == "mtllib")
        mtllibs.push_back(name);
      else
        use_material(name);
    }
    // o, g and the rest carry nothing glint draws.
  }

  std::string_view text_;  // the lines being parsed
  std::string file_;
  bool speculative_ = false;
  int line_ = 0;
  std::size_t line_start_ = 0;
};

// Parses a block of whole lines: the first part in order, the others at the
// same time ahead on the arena's other threads, each then joined in order or,
// where its speculation failed, parsed again in order.
void parse_block(ObjParser& parser, const std::string& file, std::string_view text) {
  constexpr std::size_t min_part = std::size_t{1} << 18;
  const auto threads = static_cast<std::size_t>(std::max(1, current_concurrency()));
  const std::size_t count = std::min(threads, text.size() / min_part);
  std::vector<std::string_view> pieces;
  for (std::size_t k = 0, begin = 0; k < count && begin < text.size(); ++k) {
    std::size_t end = k + 1 == count ? text.size() : text.find('\n', text.size() * (k + 1) / count);
    end = end == std::string_view::npos ? text.size() : std::max(end + 1, begin);
    pieces.push_back(text.substr(begin, end - begin));
    begin = end;
  }
  if (pieces.size() < 2) {
    parser.parse(text);
    return;
  }
  std::vector<ObjParser> ahead(pieces.size() - 1, ObjParser(file));
  std::vector<char> failed(ahead.size(), 0);
  TaskGroup group;
  for (std::size_t k = 0; k < ahead.size(); ++k)
    group.run([&, k] {
      ahead[k].speculate();
      try {
        ahead[k].parse(pieces[k + 1]);
      } catch (const ObjParser::Speculation&) {
        failed[k] = 1;
      }
    });
  std::exception_ptr error;
  try {
    parser.parse(pieces[0]);
  } catch (...) {
    error = std::current_exception();
  }
  try {
    group.wait();
  } catch (...) {
    if (!error) error = std::current_exception();
  }
  if (error) std::rethrow_exception(error);
  for (std::size_t k = 0; k < ahead.size(); ++k)
    if (failed[k] || !parser.join(ahead[k])) parser.parse(pieces[k + 1]);
}

// A polygon laid out as a fan (ObjParser::Polygon) cut again by ear clipping
// in its plane (Newell's normal), unless it is convex there: then the fan
// stays. Either way it is n - 2 triangles in the polygon's winding, so the
// triangles after it keep their places.
void triangulate(ObjParser& parser, const ObjParser::Polygon& q) {
  constexpr std::size_t most = 8192;  // ear clipping is O(n^2): larger polygons keep their fan
  const std::size_t n = q.corners;
  if (n > most) {
    parser.notes.push_back("a face of " + std::to_string(n) + " corners is cut as a fan, not checked for concavity");
    return;
  }
  std::uint32_t* tri = &parser.corner_position[3 * q.first_triangle];
  std::int32_t* tri_n = parser.paired ? nullptr : &parser.corner_normal[3 * q.first_triangle];
  std::int32_t* tri_t = parser.any_texcoord ? &parser.corner_texcoord[3 * q.first_triangle] : nullptr;
  std::vector<std::uint32_t> p(n);
  std::vector<std::int32_t> nrm(tri_n ? n : 0), tex(tri_t ? n : 0);
  p[0] = tri[0], p[1] = tri[1];
  for (std::size_t k = 0; k + 2 < n; ++k) p[k + 2] = tri[3 * k + 2];
  const auto corners_of = [&](const std::int32_t* fan, std::vector<std::int32_t>& out) {
    out[0] = fan[0], out[1] = fan[1];
    for (std::size_t k = 0; k + 2 < n; ++k) out[k + 2] = fan[3 * k + 2];
  };
  if (tri_n) corners_of(tri_n, nrm);
  if (tri_t) corners_of(tri_t, tex);
  // Newell's normal, then the corners in a 2D basis of its plane, where the
  // polygon winds counter-clockwise.
  glm::dvec3 normal(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 a(parser.positions[p[i]]), b(parser.positions[p[(i + 1) % n]]);
    normal += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  const double len = glm::length(normal);
  if (!(len > 0.0) || !std::isfinite(len)) return;  // degenerate: the fan is as good as any
  normal /= len;
  const glm::dvec3 u = glm::normalize(std::fabs(normal.x) < 0.9 ? glm::cross(normal, glm::dvec3(1, 0, 0))
                                                                : glm::cross(normal, glm::dvec3(0, 1, 0)));
  const glm::dvec3 v = glm::cross(normal, u);
  std::vector<glm::dvec2> at(n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 x(parser.positions[p[i]]);
    at[i] = {glm::dot(x, u), glm::dot(x, v)};
  }
  const auto turn = [&](std::size_t a, std::size_t b, std::size_t c) {
    const glm::dvec2 e = at[b] - at[a], f = at[c] - at[b];
    return e.x * f.y - e.y * f.x;
  };
  bool convex = true;
  for (std::size_t i = 0; i < n && convex; ++i) convex = turn(i, (i + 1) % n, (i + 2) % n) >= 0.0;
  if (convex) return;

  // Ear clipping: a convex corner whose triangle holds no other corner is cut
  // off, until a triangle is left.
  std::vector<std::size_t> ring(n);
  for (std::size_t i = 0; i < n; ++i) ring[i] = i;
  const auto inside = [&](std::size_t a, std::size_t b, std::size_t c, std::size_t x) {
    if (at[x] == at[a] || at[x] == at[b] || at[x] == at[c]) return false;
    const auto side = [&](std::size_t i, std::size_t j) {
      const glm::dvec2 e = at[j] - at[i], f = at[x] - at[i];
      return e.x * f.y - e.y * f.x;
    };
    return side(a, b) >= 0.0 && side(b, c) >= 0.0 && side(c, a) >= 0.0;
  };
  std::vector<std::array<std::size_t, 3>> out;
  out.reserve(n - 2);
  std::size_t i = 0;
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    std::size_t ear = m, best = 0;
    double best_turn = -std::numeric_limits<double>::infinity();
    for (std::size_t step = 0; step < m; ++step) {
      const std::size_t k = (i + step) % m;
      const std::size_t a = ring[(k + m - 1) % m], b = ring[k], c = ring[(k + 1) % m];
      const double t = turn(a, b, c);
      if (t > best_turn) best_turn = t, best = k;
      if (!(t > 0.0)) continue;
      bool empty = true;
      for (std::size_t r = 0; r < m && empty; ++r)
        if (r != k && r != (k + m - 1) % m && r != (k + 1) % m) empty = !inside(a, b, c, ring[r]);
      if (empty) {
        ear = k;
        break;
      }
    }
    if (ear == m) ear = best;  // no clean ear (a self-crossing or degenerate polygon): the most convex corner
    out.push_back({ring[(ear + m - 1) % m], ring[ear], ring[(ear + 1) % m]});
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(ear));
    i = ear == 0 ? ring.size() - 1 : ear - 1;
  }
  out.push_back({ring[0], ring[1], ring[2]});
  for (std::size_t t = 0; t < out.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      tri[3 * t + k] = p[out[t][k]];
      if (tri_n) tri_n[3 * t + k] = nrm[out[t][k]];
      if (tri_t) tri_t[3 * t + k] = tex[out[t][k]];
    }
}

// The textures MTL files name (map_Kd), each file read once. A file that is
// missing is drawn without, with a warning (model folders often lack their
// textures); one that is there but is no readable image is an error.
struct MtlTextures {
  std::size_t max_pixels = SIZE_MAX;
  std::map<std::filesystem::path, std::shared_ptr<const Texture>> loaded;

  std::shared_ptr<const Texture> get(const tinyobj::material_t& m, const std::filesystem::path& mtl,
                                     Warnings* warnings) {
    if (m.diffuse_texname.empty()) return nullptr;
    const std::string where = mtl.string() + ": material '" + m.name + "'";
    std::filesystem::path path = mtl.parent_path() / m.diffuse_texname;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {  // written on Windows: backslashes
      std::string slashes = m.diffuse_texname;
      std::replace(slashes.begin(), slashes.end(), '\\', '/');
      if (std::filesystem::is_regular_file(mtl.parent_path() / slashes, ec)) path = mtl.parent_path() / slashes;
    }
    const auto [it, inserted] = loaded.try_emplace(path);
    if (!inserted) return it->second;
    if (!std::filesystem::is_regular_file(path, ec)) {
      if (warnings) warnings->push_back(where + ": texture '" + m.diffuse_texname + "' not found; drawn without it");
      return nullptr;
    }
    const tinyobj::texture_option_t& o = m.diffuse_texopt;
    if (warnings &&
        (o.scale[0] != 1 || o.scale[1] != 1 || o.origin_offset[0] != 0 || o.origin_offset[1] != 0 || o.clamp))
      warnings->push_back(where + ": map_Kd's -s, -o and -clamp options are not applied");
    it->second = load_texture(path, max_pixels);
    return it->second;
  }
};

Material material_from_mtl(const tinyobj::material_t& m) {
  Material mat;
  mat.emission = {m.emission[0], m.emission[1], m.emission[2], 1.0f};
  mat.ambient = {m.ambient[0], m.ambient[1], m.ambient[2], 1.0f};
  mat.diffuse = {m.diffuse[0], m.diffuse[1], m.diffuse[2], m.dissolve};
  mat.specular = {m.specular[0], m.specular[1], m.specular[2], 1.0f};
  mat.shininess = std::max(m.shininess, 0.0f);
  return mat;
}

// The named material from the OBJ's MTL libraries, if one defines it.
std::optional<Material> find_material(const std::vector<std::string>& libraries, const std::string& name,
                                      const std::filesystem::path& dir, const std::string& file, Warnings* warnings,
                                      MtlTextures& textures) {
  if (name.empty()) return std::nullopt;  // the default material
  for (const std::string& lib : libraries) {
    std::ifstream in(dir / lib);
    if (!in) {
      if (warnings) warnings->push_back(file + ": material library '" + lib + "' not found");
      continue;
    }
    std::map<std::string, int> ids;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    tinyobj::LoadMtl(&ids, &materials, &in, &warn, &err);
    if (warnings && !warn.empty()) warnings->push_back((dir / lib).string() + ": " + warn.substr(0, warn.find('\n')));
    const auto it = ids.find(name);
    if (it != ids.end() && it->second >= 0 && static_cast<std::size_t>(it->second) < materials.size()) {
      const tinyobj::material_t& m = materials[static_cast<std::size_t>(it->second)];
      Material material = material_from_mtl(m);
      material.texture = textures.get(m, dir / lib, warnings);
      return material;
    }
  }
  if (warnings) warnings->push_back(file + ": material '" + name + "' is not in its material libraries");
  return std::nullopt;
}

// The runs of faces `usemtl` gave materials, each with its vertices apart
// (copies of those it shares with another run): OpenGL lights a vertex once
// per draw call that uses it, with that call's material.
void split_runs(Mesh& mesh, const ObjParser& parser, const std::filesystem::path& dir, const std::string& file,
                Warnings* warnings, MtlTextures& textures) {
  std::vector<std::pair<std::size_t, std::string>> starts = parser.run_starts;
  const std::size_t triangles = mesh.triangle_count();
  while (!starts.empty() && starts.back().first >= triangles) starts.pop_back();  // a usemtl after the last face
  if (starts.size() < 2) return;
  std::map<std::string, std::optional<Material>> found;
  found[parser.first_material] = mesh.material;
  std::vector<MeshRun> runs;
  for (const auto& [first, name] : starts) {
    MeshRun run;
    run.first_triangle = first;
    run.name = name;
    auto [it, inserted] = found.try_emplace(run.name);
    if (inserted) it->second = find_material(parser.mtllibs, run.name, dir, file, warnings, textures);
    run.material = it->second;
    runs.push_back(std::move(run));
  }
  set_runs(mesh, std::move(runs));
}

// Gives the mesh the corners' texture coordinates (-1: none, (0, 0)): one
// vertex per distinct pair of vertex and texture coordinate, as a vertex
// array holds them (the normals are made before, so that a seam of the
// texture is none of the shading's).
void add_texcoords(Mesh& mesh, const std::vector<std::int32_t>& corner_texcoord, const std::vector<Vec2>& values) {
  const std::size_t vertices = mesh.positions.size();
  std::vector<std::int32_t> texcoord_of(vertices, INT32_MIN);
  std::map<std::pair<std::uint32_t, std::int32_t>, std::uint32_t> extra;
  mesh.texcoords.assign(vertices, Vec2(0.0f));
  for (std::size_t c = 0; c < mesh.indices.size(); ++c) {
    const std::uint32_t v = mesh.indices[c];
    const std::int32_t t = corner_texcoord[c];
    const Vec2 value = t >= 0 ? values[static_cast<std::size_t>(t)] : Vec2(0.0f);
    if (texcoord_of[v] == INT32_MIN) {
      texcoord_of[v] = t;
      mesh.texcoords[v] = value;
    } else if (texcoord_of[v] != t) {
      const auto [it, inserted] = extra.try_emplace({v, t}, static_cast<std::uint32_t>(mesh.positions.size()));
      if (inserted) {
        mesh.positions.push_back(mesh.positions[v]);
        mesh.normals.push_back(mesh.normals[v]);
        if (!mesh.colors.empty()) mesh.colors.push_back(mesh.colors[v]);
        mesh.texcoords.push_back(value);
      }
      mesh.indices[c] = it->second;
    }
  }
}

// Text that is no OBJ: UTF-16 or UTF-32 (by their byte order marks).
void check_text_start(const char* data, std::size_t size, const std::string& file) {
  const auto starts = [&](const char* mark, std::size_t n) { return size >= n && std::memcmp(data, mark, n) == 0; };
  const char* what = starts("\xFF\xFE\x00\x00", 4)   ? "UTF-32 (little-endian)"
                     : starts("\x00\x00\xFE\xFF", 4) ? "UTF-32 (big-endian)"
                     : starts("\xFF\xFE", 2)         ? "UTF-16 (little-endian)"
                     : starts("\xFE\xFF", 2)         ? "UTF-16 (big-endian)"
                                                     : nullptr;
  if (what)
    throw InputError(file, std::string("the file is ") + what +
                               " text (by its byte order mark); OBJ files are read as ASCII or UTF-8");
}

}  // namespace

Mesh load_obj(const std::filesystem::path& path, Warnings* warnings, std::size_t max_bytes,
              const NormalOptions& normal_options) {
  const std::string file = path.string();
  // Read in blocks of whole lines, so the file's text never has to be in memory at once.
  platform::SequentialFile in(path);
  if (in.error()) throw InputError(file, in.error());
  ObjParser parser(file);
  parser.reserve(static_cast<std::size_t>(in.size()));
  constexpr std::size_t block = std::size_t{1} << 22;
  uninitialized_vector<char> buffer;
  reserve_huge(buffer, std::clamp<std::size_t>(static_cast<std::size_t>(in.size()) + 1, 4096, block));
  buffer.resize(buffer.capacity());
  std::size_t kept = 0;  // bytes of an unfinished line carried to the next block
  bool first = true;
  for (;;) {
    if (kept == buffer.size()) buffer.resize(buffer.size() * 2);  // a very long line
    const std::ptrdiff_t got = in.read(buffer.data() + kept, buffer.size() - kept);
    if (got < 0) throw InputError(file, "cannot read file");
    std::size_t have = kept + static_cast<std::size_t>(got);
    if (first) {
      first = false;
      check_text_start(buffer.data(), have, file);
      if (have >= 3 && std::memcmp(buffer.data(), "\xEF\xBB\xBF", 3) == 0) {  // UTF-8's byte order mark
        std::memmove(buffer.data(), buffer.data() + 3, have - 3);
        have -= 3;
      }
    }
    if (const void* nul = std::memchr(buffer.data() + kept, 0, have - kept)) {
      const std::string_view before(buffer.data(),
                                    static_cast<std::size_t>(static_cast<const char*>(nul) - buffer.data()));
      const std::size_t line_start = before.rfind('\n') == std::string_view::npos ? 0 : before.rfind('\n') + 1;
      throw InputError(file, "a NUL byte: this is not a text OBJ file",
                       parser.lines() + 1 + static_cast<int>(std::count(before.begin(), before.end(), '\n')),
                       static_cast<int>(before.size() - line_start) + 1);
    }
    if (got == 0) {
      if (have > 0) parse_block(parser, file, std::string_view(buffer.data(), have));
      break;
    }
    const std::string_view text(buffer.data(), have);
    const std::size_t last_newline = text.rfind('\n');
    if (last_newline == std::string_view::npos) {
      kept = have;
      continue;
    }
    parse_block(parser, file, text.substr(0, last_newline + 1));
    if (parser.bytes() > max_bytes)
      throw InputError(file, "the mesh needs more than the memory limit of " + std::to_string(max_bytes >> 20) +
                                 " MiB (--max-memory)");
    kept = have - (last_newline + 1);
    std::memmove(buffer.data(), buffer.data() + last_newline + 1, kept);
  }
  for (const ObjParser::Polygon& q : parser.polygons) triangulate(parser, q);
  if (parser.corner_position.empty())
    throw InputError(file, parser.not_drawn > 0 ? "nothing to draw: no faces, only lines and points (" +
                                                      std::to_string(parser.not_drawn) +
                                                      " l and p statements), which glint does not draw"
                                                : "nothing to draw: the OBJ file has no faces");
  if (warnings)
    for (const std::string& note : parser.notes) warnings->push_back(file + ": " + note);
  Mesh mesh;
  const std::size_t corners = parser.corner_position.size();
  if (!parser.colors.empty()) parser.colors.resize(parser.positions.size(), ObjParser::white);
  if (parser.all_normals && parser.paired && corners > 0) {
    // Position i goes with normal i: the parsed arrays are the mesh.
    mesh.positions = std::move(parser.positions);
    mesh.normals = std::move(parser.normals);
    mesh.normals.resize(mesh.positions.size(), Vec3(0.0f, 0.0f, 1.0f));
    mesh.colors = std::move(parser.colors);
    mesh.indices = std::move(parser.corner_position);
  } else if (parser.all_normals && corners > 0) {
    // One glint vertex per distinct (position, normal) pair.
    std::vector<std::int32_t> normal_of(parser.positions.size(), -1);
    std::vector<std::uint32_t> vertex_of(parser.positions.size(), 0);
    std::map<std::pair<std::uint32_t, std::int32_t>, std::uint32_t> extra;
    mesh.indices.resize(corners);
    mesh.positions.reserve(parser.positions.size());
    mesh.normals.reserve(parser.positions.size());
    for (std::size_t c = 0; c < corners; ++c) {
      const std::uint32_t p = parser.corner_position[c];
      const std::int32_t n = parser.corner_normal[c];
      std::uint32_t v;
      if (normal_of[p] == n) {
        v = vertex_of[p];
      } else if (normal_of[p] < 0) {
        normal_of[p] = n;
        v = vertex_of[p] = static_cast<std::uint32_t>(mesh.positions.size());
        mesh.positions.push_back(parser.positions[p]);
        mesh.normals.push_back(parser.normals[static_cast<std::size_t>(n)]);
        if (!parser.colors.empty()) mesh.colors.push_back(parser.colors[p]);
      } else {
        auto [it, inserted] = extra.try_emplace({p, n}, static_cast<std::uint32_t>(mesh.positions.size()));
        if (inserted) {
          mesh.positions.push_back(parser.positions[p]);
          mesh.normals.push_back(parser.normals[static_cast<std::size_t>(n)]);
          if (!parser.colors.empty()) mesh.colors.push_back(parser.colors[p]);
        }
        v = it->second;
      }
      mesh.indices[c] = v;
    }
  } else {
    mesh.positions = std::move(parser.positions);
    mesh.colors = std::move(parser.colors);
    mesh.indices = std::move(parser.corner_position);
    const NormalOptions defaults;
    const bool plain = !parser.has_groups && !normal_options.faceted &&
                       normal_options.weighting == defaults.weighting && normal_options.crease_angle >= 180.0f;
    if (plain)
      compute_smooth_normals(mesh);  // one normal per vertex, no splitting
    else
      compute_normals(mesh, normal_options, parser.has_groups ? &parser.face_groups : nullptr);
  }
  for (Vec3& n : mesh.normals) {
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : Vec3(0.0f, 0.0f, 1.0f);
  }
  if (parser.any_texcoord) add_texcoords(mesh, parser.corner_texcoord, parser.texcoords);
  // The room reserved from the file's size and not filled.
  release_unused(mesh.positions);
  release_unused(mesh.normals);
  release_unused(mesh.indices);
  // Textures take at most the mesh's memory limit, 4 bytes a texel with the mipmaps.
  MtlTextures textures{max_bytes / 4, {}};
  if (!parser.first_material.empty())
    mesh.material = find_material(parser.mtllibs, parser.first_material, path.parent_path(), file, warnings, textures);
  split_runs(mesh, parser, path.parent_path(), file, warnings, textures);
  if (parser.non_finite && warnings)
    warnings->push_back(file + ": " + std::to_string(parser.non_finite) +
                        " NaN or infinite numbers; triangles with such vertices are not drawn");
  return mesh;
}

}  // namespace glint
