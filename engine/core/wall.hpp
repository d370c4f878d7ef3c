#pragma once
// Walls: rigid sets of triangular facets moving with a translational velocity and a spin
// about a pivot. A controller (a servo, a membrane driver) may set the velocity every step.
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/groups.hpp"
#include "core/vec.hpp"

namespace talus {

class Wall;
// Called once per step before walls move, with the time and the step's time step.
using WallController = std::function<void(Wall&, double time, double dt)>;

class Wall {
 public:
  Wall() = default;
  // Builds a wall from vertices and facets (vertex indices, counter-clockwise seen from
  // the side the facet normal points to). Validates and builds the topology.
  Wall(std::string name, std::vector<Vec3> vertices,
       std::vector<std::array<std::uint32_t, 3>> facets);

  WallId id = 0;
  std::string name;

  std::vector<Vec3> vertices;  // world coordinates, moved rigidly every step
  std::vector<std::array<std::uint32_t, 3>> facets;
  std::vector<Vec3> normal;  // unit facet normals (right-hand rule)

  // Topology for ball-facet contacts: the facet across edge k (from vertex k to k+1) of
  // each facet, or -1; and the facets around each vertex (CSR).
  std::vector<std::array<std::int32_t, 3>> edge_neighbor;
  std::vector<std::uint32_t> vertex_facet_start, vertex_facet;

  Vec3 velocity = Vec3::Zero();
  Vec3 spin = Vec3::Zero();   // angular velocity about the pivot
  Vec3 pivot = Vec3::Zero();  // moves with the wall
  Vec3 force = Vec3::Zero();  // total contact force on the wall, this step
  double stiffness = 0;       // sum of its contacts' (timestep) stiffnesses, this step
  Vec3 moment = Vec3::Zero(); // total contact moment about the pivot, this step
  Vec3 disp = Vec3::Zero();   // translation of the pivot since creation
  GroupMask groups = 0;
  bool one_sided = false;     // true: balls behind a facet (against its normal) are ignored
  std::map<std::string, double> attributes;  // e.g. kn, ks, fric for contact inheritance
  WallController controller;

  std::size_t facet_count() const { return facets.size(); }
  const Vec3& vertex(std::size_t f, int k) const { return vertices[facets[f][k]]; }
  Vec3 velocity_at(const Vec3& p) const { return velocity + spin.cross(p - pivot); }
  // Moves the wall rigidly by its velocity and spin over dt.
  void move(double dt);
  // Total facet area, and the area-weighted centroid.
  double area() const;
  Vec3 centroid() const;
  // Recomputes facet normals (after vertices changed) and validates them.
  void update_normals();
  // Translates every vertex and the pivot.
  void translate(const Vec3& d);

 private:
  void build_topology();
};

}  // namespace talus
