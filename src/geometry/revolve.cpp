// Surfaces of revolution, with normals from the profile's tangent as the
// lecture derives them: for p(t, theta) = (r cos theta, r sin theta, z),
// dp/dt x dp/dtheta = r (-z' cos theta, -z' sin theta, r'), so N is along
// (z' cos theta, z' sin theta, -r'): the profile's 2D normal (z', -r') rotated.
#include "glint/mesh.hpp"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

namespace glint {
namespace {

using Vec2 = glm::vec2;

// A point of the sampled profile and its unit 2D normal (z', -r').
struct ProfileSample {
  Vec2 point;
  Vec2 normal;
};

Vec2 normal_of(Vec2 tangent) {
  const Vec2 n(tangent.y, -tangent.x);
  const float len = glm::length(n);
  return len > 0.0f ? n / len : Vec2(1.0f, 0.0f);
}

// Cubic Bezier and uniform cubic B-spline points and derivatives at u in [0, 1].
void bezier(const Vec2* c, float u, Vec2& p, Vec2& d) {
  const float v = 1.0f - u;
  p = v * v * v * c[0] + 3 * v * v * u * c[1] + 3 * v * u * u * c[2] + u * u * u * c[3];
  d = 3 * v * v * (c[1] - c[0]) + 6 * v * u * (c[2] - c[1]) + 3 * u * u * (c[3] - c[2]);
}
void bspline(const Vec2* c, float u, Vec2& p, Vec2& d) {
  const float u2 = u * u, u3 = u2 * u;
  p = ((1 - 3 * u + 3 * u2 - u3) * c[0] + (4 - 6 * u2 + 3 * u3) * c[1] + (1 + 3 * u + 3 * u2 - 3 * u3) * c[2] +
       u3 * c[3]) /
      6.0f;
  d = ((-3 + 6 * u - 3 * u2) * c[0] + (-12 * u + 9 * u2) * c[1] + (3 + 6 * u - 9 * u2) * c[2] + 3 * u2 * c[3]) / 6.0f;
}

// The profile as samples; a corner sharper than the crease angle appears
// twice, once with each side's normal.
std::vector<ProfileSample> sample(const Profile& profile) {
  const auto& c = profile.points;
  std::vector<ProfileSample> out;
  const float crease = std::cos(glm::radians(profile.crease_angle));
  // Adds a joint between two pieces with tangents before and after.
  auto joint = [&](Vec2 p, Vec2 before, Vec2 after) {
    const Vec2 a = normal_of(before), b = normal_of(after);
    if (glm::dot(a, b) < crease) {
      out.push_back({p, a});
      out.push_back({p, b});
    } else {
      out.push_back({p, normal_of(glm::normalize(before) + glm::normalize(after))});
    }
  };
  if (profile.curve == Profile::Curve::polyline) {
    if (c.size() < 2) throw std::invalid_argument("a polyline profile needs at least 2 points");
    const bool closed = c.size() > 2 && c.front() == c.back();
    for (std::size_t i = 0; i < c.size(); ++i) {
      const bool first = i == 0, last = i + 1 == c.size();
      if ((first || last) && !closed) {
        out.push_back({c[i], normal_of(first ? c[1] - c[0] : c[i] - c[i - 1])});
        continue;
      }
      const Vec2 before = first ? c[i] - c[c.size() - 2] : c[i] - c[i - 1];
      const Vec2 after = last ? c[1] - c[0] : c[i + 1] - c[i];
      joint(c[i], before, after);
    }
    return out;
  }
  const bool is_bezier = profile.curve == Profile::Curve::bezier;
  if (is_bezier && (c.size() < 4 || (c.size() - 1) % 3 != 0))
    throw std::invalid_argument("a Bezier profile needs 3k + 1 control points");
  if (!is_bezier && c.size() < 4) throw std::invalid_argument("a B-spline profile needs at least 4 control points");
  const std::size_t pieces = is_bezier ? (c.size() - 1) / 3 : c.size() - 3;
  const int n = std::max(profile.samples, 1);
  for (std::size_t k = 0; k < pieces; ++k) {
    const Vec2* cp = is_bezier ? &c[3 * k] : &c[k];
    for (int s = 0; s <= n; ++s) {
      if (s == 0 && k > 0) continue;  // the joint was added with the previous piece's end
      Vec2 p, d;
      (is_bezier ? bezier : bspline)(cp, float(s) / float(n), p, d);
      if (s == n && k + 1 < pieces) {  // a joint with the next piece
        Vec2 p2, d2;
        (is_bezier ? bezier : bspline)(is_bezier ? &c[3 * (k + 1)] : &c[k + 1], 0.0f, p2, d2);
        joint(p, d, d2);
        continue;
      }
      if (glm::length(d) == 0.0f) d = s == 0 ? cp[2] - cp[0] : cp[3] - cp[1];  // a doubled control point
      out.push_back({p, normal_of(d)});
    }
  }
  return out;
}

// The sign make_revolve gives the profile's normals: +1 where the profile,
// closed along the axis, runs counter-clockwise in the (r, z) plane.
float orientation(const std::vector<ProfileSample>& samples) {
  double area = 0.0;
  for (std::size_t i = 0; i + 1 < samples.size(); ++i)
    area += double(samples[i].point.x) * samples[i + 1].point.y - double(samples[i + 1].point.x) * samples[i].point.y;
  area += double(samples.back().point.x) * samples.back().point.y -
          double(samples.front().point.x) * samples.front().point.y;
  return area < 0.0 ? -1.0f : 1.0f;
}

}  // namespace

ProfilePoint profile_point(const Profile& profile, Vec2 rz) {
  const auto& c = profile.points;
  ProfilePoint best;
  float best_d = std::numeric_limits<float>::infinity();
  best.orientation = orientation(sample(profile));
  const auto consider = [&](float t, Vec2 p, Vec2 d) {
    const float dist = glm::length(p - rz);
    if (dist < best_d) best_d = dist, best.t = t, best.point = p, best.derivative = d;
  };
  if (profile.curve == Profile::Curve::polyline) {
    for (std::size_t i = 0; i + 1 < c.size(); ++i) {
      const Vec2 d = c[i + 1] - c[i];
      const float len2 = glm::dot(d, d);
      const float u = len2 > 0.0f ? std::clamp(glm::dot(rz - c[i], d) / len2, 0.0f, 1.0f) : 0.0f;
      consider(float(i) + u, c[i] + u * d, d);
    }
    return best;
  }
  const bool is_bezier = profile.curve == Profile::Curve::bezier;
  const std::size_t pieces = is_bezier ? (c.size() - 1) / 3 : c.size() - 3;
  const auto eval = is_bezier ? bezier : bspline;
  for (std::size_t k = 0; k < pieces; ++k) {
    const Vec2* cp = is_bezier ? &c[3 * k] : &c[k];
    // Sampled, then narrowed around the nearest sample.
    constexpr int steps = 64;
    float at = 0, at_d = std::numeric_limits<float>::infinity();
    for (int s = 0; s <= steps; ++s) {
      Vec2 p, d;
      eval(cp, float(s) / steps, p, d);
      if (const float dist = glm::length(p - rz); dist < at_d) at_d = dist, at = float(s) / steps;
    }
    float lo = std::max(0.0f, at - 1.0f / steps), hi = std::min(1.0f, at + 1.0f / steps);
    for (int i = 0; i < 40; ++i) {
      const float a = lo + (hi - lo) / 3, b = hi - (hi - lo) / 3;
      Vec2 pa, pb, d;
      eval(cp, a, pa, d);
      eval(cp, b, pb, d);
      if (glm::length(pa - rz) < glm::length(pb - rz))
        hi = b;
      else
        lo = a;
    }
    Vec2 p, d;
    const float u = 0.5f * (lo + hi);
    eval(cp, u, p, d);
    consider(float(k) + u, p, d);
  }
  return best;
}

Mesh make_revolve(const Profile& profile, int segments, float angle) {
  if (segments < 1) throw std::invalid_argument("a surface of revolution needs at least 1 segment");
  std::vector<ProfileSample> samples = sample(profile);
  // Outward: with the profile and the axis closing it counter-clockwise in
  // the (r, z) plane, (z', -r') points away from the axis side. Otherwise flip.
  // (The signed area of the profile closed along the axis: (0, z_last) then (0, z_first).)
  const bool flip = orientation(samples) < 0.0f;
  for (ProfileSample& s : samples) {
    if (flip) s.normal = -s.normal;
    if (s.point.x == 0.0f) s.normal = Vec2(0.0f, s.normal.y >= 0.0f ? 1.0f : -1.0f);  // a pole: along the axis
  }

  Mesh mesh;
  mesh.profile = std::make_shared<const Profile>(profile);
  const float sweep = glm::radians(angle);
  const int columns = segments;
  for (const ProfileSample& s : samples)
    for (int j = 0; j <= columns; ++j) {
      const float theta = sweep * float(j) / float(columns);
      const float c = std::cos(theta), sn = std::sin(theta);
      mesh.positions.emplace_back(s.point.x * c, s.point.x * sn, s.point.y);
      mesh.normals.emplace_back(s.normal.x * c, s.normal.x * sn, s.normal.y);
    }
  // Cells between consecutive samples; none across a split corner (same point twice).
  for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
    if (samples[i].point == samples[i + 1].point) continue;
    for (int j = 0; j < columns; ++j) {
      const auto a = static_cast<std::uint32_t>(i * (columns + 1) + j), b = a + 1;
      const auto d = static_cast<std::uint32_t>((i + 1) * (columns + 1) + j), e = d + 1;
      // Counter-clockwise seen from outside: first around (theta), then along the profile.
      if (!flip)
        mesh.indices.insert(mesh.indices.end(), {a, b, e, a, e, d});
      else
        mesh.indices.insert(mesh.indices.end(), {a, e, b, a, d, e});
    }
  }
  return mesh;
}

}  // namespace glint
