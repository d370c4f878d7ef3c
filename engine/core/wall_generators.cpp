#include "core/wall_generators.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "core/error.hpp"

namespace talus {

namespace {

using Facet = std::array<std::uint32_t, 3>;

std::string wall_object(const std::string& name) { return "wall '" + name + "'"; }

// A unit direction from a user vector; a zero or non-finite vector is an input error.
Vec3 unit_direction(const std::string& obj, const std::string& key, const Vec3& d) {
  require_finite(obj, key, d);
  const double len = d.norm();
  if (!(len > 0) || !std::isfinite(len))
    throw Error(obj + ": invalid " + key + " " + format_value(d) + " (must be non-zero)");
  return d / len;
}

// Unit tangents u, v with u x v = n, so that points listed by increasing angle in the
// (u, v) plane are counter-clockwise seen from the side n points to.
void tangent_basis(const Vec3& n, Vec3& u, Vec3& v) {
  // Cross with the coordinate axis least aligned with n, for the best-conditioned u.
  const Vec3 a = n.cwiseAbs();
  Vec3 e = Vec3::UnitX();
  if (a.y() <= a.x() && a.y() <= a.z()) e = Vec3::UnitY();
  else if (a.z() <= a.x() && a.z() <= a.y()) e = Vec3::UnitZ();
  u = n.cross(e).normalized();
  v = n.cross(u);
}

void require_resolution(const std::string& obj, int resolution) {
  if (resolution < 3)
    throw Error(obj + ": invalid resolution " + std::to_string(resolution) + " (must be >= 3)");
}

// Points on a circle, angle 2*pi*i/n from u, counter-clockwise about u x v.
std::vector<Vec3> ring(const Vec3& c, const Vec3& u, const Vec3& v, double r, int n) {
  std::vector<Vec3> p(n);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n;
    p[i] = c + r * (std::cos(t) * u + std::sin(t) * v);
  }
  return p;
}

// Twice the signed area of the 2D triangle (a, b, c): > 0 when counter-clockwise.
double orient2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// Whether the closed 2D segments pq and rs share a point (eps: orientation tolerance).
bool segments_touch(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r,
                    const Eigen::Vector2d& s, double eps) {
  const double d1 = orient2d(r, s, p), d2 = orient2d(r, s, q);
  const double d3 = orient2d(p, q, r), d4 = orient2d(p, q, s);
  auto sgn = [eps](double d) { return d > eps ? 1 : (d < -eps ? -1 : 0); };
  const int s1 = sgn(d1), s2 = sgn(d2), s3 = sgn(d3), s4 = sgn(d4);
  if (s1 * s2 < 0 && s3 * s4 < 0) return true;
  // Collinear cases: a point of one segment lying within the other's bounding box.
  auto within = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& x) {
    return std::min(a.x(), b.x()) <= x.x() && x.x() <= std::max(a.x(), b.x()) &&
           std::min(a.y(), b.y()) <= x.y() && x.y() <= std::max(a.y(), b.y());
  };
  return (s1 == 0 && within(r, s, p)) || (s2 == 0 && within(r, s, q)) ||
         (s3 == 0 && within(p, q, r)) || (s4 == 0 && within(p, q, s));
}

}  // namespace

Wall make_plane(const std::string& name, const Vec3& origin, const Vec3& normal, double size) {
  const std::string obj = wall_object(name);
  require_finite(obj, "origin", origin);
  const Vec3 n = unit_direction(obj, "normal", normal);
  require_positive(obj, "size", size);
  Vec3 u, v;
  tangent_basis(n, u, v);
  const double h = 0.5 * size;
  std::vector<Vec3> p = {origin - h * u - h * v, origin + h * u - h * v,
                         origin + h * u + h * v, origin - h * u + h * v};
  return Wall(name, std::move(p), {{0, 1, 2}, {0, 2, 3}});
}

std::vector<Wall> make_box(const std::string& name, const Vec3& lo, const Vec3& hi,
                           bool one_wall) {
  const std::string obj = wall_object(name);
  require_finite(obj, "lo", lo);
  require_finite(obj, "hi", hi);
  for (int k = 0; k < 3; ++k)
    if (!(lo[k] < hi[k]))
      throw Error(obj + ": invalid box corners lo " + format_value(lo) + " hi " +
                  format_value(hi) + " (lo must be < hi in every component)");
  // Corner i takes hi in component k when bit k of i is set.
  std::vector<Vec3> c(8);
  for (int i = 0; i < 8; ++i)
    c[i] = Vec3(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  // Each face's corners counter-clockwise seen from inside the box (inward normals).
  static const std::uint32_t quads[6][4] = {
      {0, 2, 6, 4},  // xmin, normal +x
      {1, 5, 7, 3},  // xmax, normal -x
      {0, 4, 5, 1},  // ymin, normal +y
      {2, 3, 7, 6},  // ymax, normal -y
      {0, 1, 3, 2},  // zmin, normal +z
      {4, 6, 7, 5},  // zmax, normal -z
  };
  static const char* suffix[6] = {".xmin", ".xmax", ".ymin", ".ymax", ".zmin", ".zmax"};
  std::vector<Wall> walls;
  if (one_wall) {
    // One closed mesh sharing the eight corners, so every edge has a neighbour.
    std::vector<Facet> f;
    for (const auto& q : quads) {
      f.push_back({q[0], q[1], q[2]});
      f.push_back({q[0], q[2], q[3]});
    }
    walls.emplace_back(name, c, std::move(f));
    return walls;
  }
  for (int s = 0; s < 6; ++s) {
    const auto& q = quads[s];
    std::vector<Vec3> p = {c[q[0]], c[q[1]], c[q[2]], c[q[3]]};
    walls.emplace_back(name + suffix[s], std::move(p), std::vector<Facet>{{0, 1, 2}, {0, 2, 3}});
  }
  return walls;
}

Wall make_cylinder(const std::string& name, const CylinderSpec& spec) {
  const std::string obj = wall_object(name);
  require_finite(obj, "base", spec.base);
  const Vec3 a = unit_direction(obj, "axis", spec.axis);
  require_positive(obj, "radius", spec.radius);
  require_positive(obj, "height", spec.height);
  require_resolution(obj, spec.resolution);
  const int n = spec.resolution;
  const auto un = static_cast<std::uint32_t>(n);
  Vec3 u, v;
  tangent_basis(a, u, v);
  const Vec3 top = spec.base + spec.height * a;
  // Vertices: bottom ring 0..n-1, top ring n..2n-1, then the cap centres if any.
  std::vector<Vec3> p = ring(spec.base, u, v, spec.radius, n);
  const std::vector<Vec3> pt = ring(top, u, v, spec.radius, n);
  p.insert(p.end(), pt.begin(), pt.end());
  std::vector<Facet> f;
  f.reserve(2 * n + (spec.cap_bottom ? n : 0) + (spec.cap_top ? n : 0));
  for (std::uint32_t i = 0; i < un; ++i) {
    const std::uint32_t j = (i + 1) % un, bi = i, bj = j, ti = un + i, tj = un + j;
    // (bi, bj, tj) is counter-clockwise seen from outside; reverse it for a vessel.
    if (spec.inner_facing) {
      f.push_back({bi, tj, bj});
      f.push_back({bi, ti, tj});
    } else {
      f.push_back({bi, bj, tj});
      f.push_back({bi, tj, ti});
    }
  }
  // Caps face into the cylinder for a vessel (bottom +axis, top -axis), else outwards.
  if (spec.cap_bottom) {
    const auto cb = static_cast<std::uint32_t>(p.size());
    p.push_back(spec.base);
    for (std::uint32_t i = 0; i < un; ++i) {
      const std::uint32_t j = (i + 1) % un;
      if (spec.inner_facing) f.push_back({cb, i, j});  // +axis
      else f.push_back({cb, j, i});                    // -axis
    }
  }
  if (spec.cap_top) {
    const auto ct = static_cast<std::uint32_t>(p.size());
    p.push_back(top);
    for (std::uint32_t i = 0; i < un; ++i) {
      const std::uint32_t j = (i + 1) % un;
      if (spec.inner_facing) f.push_back({ct, un + j, un + i});  // -axis
      else f.push_back({ct, un + i, un + j});                    // +axis
    }
  }
  return Wall(name, std::move(p), std::move(f));
}

Wall make_disk(const std::string& name, const Vec3& center, const Vec3& normal, double radius,
               int resolution) {
  const std::string obj = wall_object(name);
  require_finite(obj, "center", center);
  const Vec3 n = unit_direction(obj, "normal", normal);
  require_positive(obj, "radius", radius);
  require_resolution(obj, resolution);
  Vec3 u, v;
  tangent_basis(n, u, v);
  // Rim 0..n-1 and the centre last; a fan keeps every spoke shared by two facets.
  std::vector<Vec3> p = ring(center, u, v, radius, resolution);
  const auto c = static_cast<std::uint32_t>(resolution);
  p.push_back(center);
  std::vector<Facet> f;
  f.reserve(resolution);
  for (std::uint32_t i = 0; i < c; ++i) f.push_back({c, i, (i + 1) % c});
  return Wall(name, std::move(p), std::move(f));
}

Wall make_polygon(const std::string& name, const std::vector<Vec3>& vertices) {
  const std::string obj = wall_object(name);
  const std::size_t n = vertices.size();
  if (n < 3)
    throw Error(obj + ": a polygon needs at least 3 vertices, got " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i)
    require_finite(obj, "vertex " + std::to_string(i), vertices[i]);

  // Newell's normal: robust for non-convex polygons, its length is twice the area and its
  // direction follows the vertex order.
  Vec3 lo = vertices[0], hi = vertices[0], newell = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& a = vertices[i];
    const Vec3& b = vertices[(i + 1) % n];
    newell += a.cross(b);
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(a);
  }
  const double diag = (hi - lo).norm();
  const double area2 = newell.norm();
  if (!(area2 > 1e-12 * diag * diag))
    throw Error(obj + ": polygon has zero area (collinear or self-cancelling vertices)");
  const Vec3 nrm = newell / area2;
  for (std::size_t i = 0; i < n; ++i) {
    const double off = std::abs(nrm.dot(vertices[i] - vertices[0]));
    if (off > 1e-9 * diag)
      throw Error(obj + ": polygon is not planar: vertex " + std::to_string(i) + " lies " +
                  format_value(off) + " off the plane of the others");
    if ((vertices[i] - vertices[(i + 1) % n]).norm() <= 1e-12 * diag)
      throw Error(obj + ": polygon vertices " + std::to_string(i) + " and " +
                  std::to_string((i + 1) % n) + " coincide");
  }

  // Work in the polygon's plane; with u x v = normal the vertices are counter-clockwise.
  Vec3 u, v;
  tangent_basis(nrm, u, v);
  std::vector<Eigen::Vector2d> q(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = vertices[i] - vertices[0];
    q[i] = Eigen::Vector2d(d.dot(u), d.dot(v));
  }
  const double eps = 1e-12 * diag * diag;  // orientation tolerance, in area units

  // Reject self-intersection up front: ear clipping of a crossing polygon may "succeed"
  // with overlapping facets. O(n^2) is fine for hand-written polygons.
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // adjacent edges share a vertex
      if (segments_touch(q[i], q[(i + 1) % n], q[j], q[(j + 1) % n], eps))
        throw Error(obj + ": polygon is not simple: edges " + std::to_string(i) + " and " +
                    std::to_string(j) + " intersect");
    }

  // Ear clipping: repeatedly cut a strictly convex corner whose triangle holds no other
  // remaining vertex (on its boundary counts, so a diagonal never runs through a vertex).
  std::vector<std::uint32_t> rest(n);
  std::iota(rest.begin(), rest.end(), 0u);
  std::vector<Facet> f;
  f.reserve(n - 2);
  std::size_t i = 0, since_clip = 0;
  while (rest.size() > 3) {
    const std::size_t m = rest.size();
    const std::uint32_t a = rest[(i + m - 1) % m], b = rest[i % m], c = rest[(i + 1) % m];
    bool ear = orient2d(q[a], q[b], q[c]) > eps;
    for (std::size_t k = 0; ear && k < m; ++k) {
      const std::uint32_t x = rest[k];
      if (x == a || x == b || x == c) continue;
      ear = !(orient2d(q[a], q[b], q[x]) >= -eps && orient2d(q[b], q[c], q[x]) >= -eps &&
              orient2d(q[c], q[a], q[x]) >= -eps);
    }
    if (ear) {
      f.push_back({a, b, c});
      rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i % m));
      since_clip = 0;
      i = i % (m - 1);
    } else {
      i = (i + 1) % m;
      if (++since_clip > m)
        throw Error(obj + ": polygon could not be triangulated (ear clipping found no ear; "
                          "is it self-overlapping?)");
    }
  }
  if (!(orient2d(q[rest[0]], q[rest[1]], q[rest[2]]) > eps))
    throw Error(obj + ": polygon could not be triangulated (last triangle is degenerate)");
  f.push_back({rest[0], rest[1], rest[2]});
  return Wall(name, vertices, std::move(f));
}

}  // namespace talus
