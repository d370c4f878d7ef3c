#pragma once
// Wall generators: plane, box, cylinder, disk, polygon. Each returns facet meshes with
// shared vertices (so that edges and vertices are known to the contact detection).
#include <string>
#include <vector>

#include "core/wall.hpp"

namespace talus {

// A square of side `size` centred at `origin` with unit normal `normal` (2 facets).
Wall make_plane(const std::string& name, const Vec3& origin, const Vec3& normal, double size);

// An axis-aligned box from `lo` to `hi` with normals pointing inwards. As six walls
// (name.xmin, name.xmax, name.ymin, ... as PFC does) or, with one_wall, a single closed wall.
std::vector<Wall> make_box(const std::string& name, const Vec3& lo, const Vec3& hi,
                           bool one_wall = false);

struct CylinderSpec {
  Vec3 base = Vec3::Zero();         // centre of the bottom circle
  Vec3 axis = Vec3::UnitZ();        // direction from bottom to top (normalised)
  double radius = 1, height = 1;
  int resolution = 32;              // facets around the circumference (>= 3)
  bool inner_facing = true;         // normals towards the axis (a vessel)
  bool cap_bottom = false, cap_top = false;
};
Wall make_cylinder(const std::string& name, const CylinderSpec& spec);

// A disk of `radius` at `center` with normal `normal`, `resolution` segments.
Wall make_disk(const std::string& name, const Vec3& center, const Vec3& normal, double radius,
               int resolution = 32);

// A planar simple polygon (vertices in order, counter-clockwise about its normal).
Wall make_polygon(const std::string& name, const std::vector<Vec3>& vertices);

}  // namespace talus
