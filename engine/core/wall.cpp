#include "core/wall.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace talus {

Wall::Wall(std::string name_, std::vector<Vec3> verts,
           std::vector<std::array<std::uint32_t, 3>> facs)
    : name(std::move(name_)), vertices(std::move(verts)), facets(std::move(facs)) {
  const std::string obj = "wall '" + name + "'";
  if (facets.empty()) throw Error(obj + ": a wall needs at least one facet");
  for (std::size_t v = 0; v < vertices.size(); ++v)
    require_finite(obj, "vertex " + std::to_string(v), vertices[v]);
  for (std::size_t f = 0; f < facets.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (facets[f][k] >= vertices.size())
        throw Error(obj + ": facet " + std::to_string(f) + " names vertex " +
                    std::to_string(facets[f][k]) + " but the wall has " +
                    std::to_string(vertices.size()) + " vertices");
  update_normals();
  pivot = centroid();
  build_topology();
}

void Wall::update_normals() {
  normal.resize(facets.size());
  for (std::size_t f = 0; f < facets.size(); ++f) {
    Vec3 c = (vertex(f, 1) - vertex(f, 0)).cross(vertex(f, 2) - vertex(f, 0));
    double len = c.norm();
    if (!(len > 0))
      throw Error("wall '" + name + "': facet " + std::to_string(f) +
                  " is degenerate (zero area)");
    normal[f] = c / len;
  }
}

void Wall::build_topology() {
  const std::size_t nf = facets.size(), nv = vertices.size();
  vertex_facet_start.assign(nv + 1, 0);
  for (const auto& f : facets)
    for (int k = 0; k < 3; ++k) ++vertex_facet_start[f[k] + 1];
  for (std::size_t v = 0; v < nv; ++v) vertex_facet_start[v + 1] += vertex_facet_start[v];
  vertex_facet.assign(vertex_facet_start[nv], 0);
  std::vector<std::uint32_t> fill(vertex_facet_start.begin(), vertex_facet_start.end() - 1);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) vertex_facet[fill[facets[f][k]]++] = static_cast<std::uint32_t>(f);
  // Edge neighbours by sorting every facet edge by its vertex pair: O(n log n) even
  // when one vertex is shared by very many facets (a disk's centre).
  struct Edge {
    std::uint32_t lo, hi, facet;
    int k;
  };
  std::vector<Edge> edges;
  edges.reserve(3 * nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = facets[f][k], b = facets[f][(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), std::uint32_t(f), k});
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    return x.lo != y.lo ? x.lo < y.lo : (x.hi != y.hi ? x.hi < y.hi : x.facet < y.facet);
  });
  edge_neighbor.assign(nf, {-1, -1, -1});
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    const Edge &e = edges[i], &g = edges[i + 1];
    if (e.lo != g.lo || e.hi != g.hi) continue;
    if (edge_neighbor[e.facet][e.k] < 0) edge_neighbor[e.facet][e.k] = std::int32_t(g.facet);
    if (edge_neighbor[g.facet][g.k] < 0) edge_neighbor[g.facet][g.k] = std::int32_t(e.facet);
  }
}

void Wall::move(double dt) {
  const Vec3 d = velocity * dt;
  const double angle = spin.norm() * dt;
  if (angle > 0) {
    const Eigen::AngleAxisd rot(angle, spin.normalized());
    const Mat3 R = rot.toRotationMatrix();
    for (auto& v : vertices) v = pivot + R * (v - pivot) + d;
    for (auto& n : normal) n = (R * n).normalized();
  } else if (d.squaredNorm() > 0) {
    for (auto& v : vertices) v += d;
  }
  pivot += d;
  disp += d;
}

void Wall::translate(const Vec3& d) {
  for (auto& v : vertices) v += d;
  pivot += d;
}

double Wall::area() const {
  double a = 0;
  for (std::size_t f = 0; f < facets.size(); ++f)
    a += 0.5 * (vertex(f, 1) - vertex(f, 0)).cross(vertex(f, 2) - vertex(f, 0)).norm();
  return a;
}

Vec3 Wall::centroid() const {
  Vec3 c = Vec3::Zero();
  double a = 0;
  for (std::size_t f = 0; f < facets.size(); ++f) {
    const double af =
        0.5 * (vertex(f, 1) - vertex(f, 0)).cross(vertex(f, 2) - vertex(f, 0)).norm();
    c += af * (vertex(f, 0) + vertex(f, 1) + vertex(f, 2)) / 3.0;
    a += af;
  }
  return a > 0 ? Vec3(c / a) : Vec3::Zero();
}

}  // namespace talus
