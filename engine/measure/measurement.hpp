#pragma once
// Measurement regions (PFC's measurement spheres, also boxes and cylinders): average
// stress, strain rate, porosity and coordination number of the material inside
// (physics.md, "Measurement regions").
#include <Eigen/Core>

#include "core/vec.hpp"

namespace talus {

class Model;

struct Region {
  enum Kind { Sphere, Box, Cylinder } kind = Sphere;
  Vec3 a = Vec3::Zero();  // sphere centre, box lo, cylinder base centre
  Vec3 b = Vec3::Zero();  // box hi, cylinder top centre
  double radius = 0;      // sphere and cylinder
  static Region sphere(const Vec3& center, double radius);
  static Region box(const Vec3& lo, const Vec3& hi);
  static Region cylinder(const Vec3& base, const Vec3& top, double radius);
  double volume() const;
  bool contains(const Vec3& p) const;
  Vec3 center() const { return kind == Sphere ? a : Vec3(0.5 * (a + b)); }
  double extent(int axis) const;  // of its bounding box along an axis
};

struct Measurement {
  double volume = 0;
  std::size_t balls = 0;      // balls whose centre is inside
  std::size_t contacts = 0;   // contacts whose contact point is inside
  // -(1/V) sum over contacts inside of F (x) L, tension positive; L is the branch vector
  // from piece 1 to piece 2 (ball-facet: ball centre to contact point).
  Eigen::Matrix3d stress = Eigen::Matrix3d::Zero();
  // Symmetric part of the least-squares velocity gradient of the balls inside.
  Eigen::Matrix3d strain_rate = Eigen::Matrix3d::Zero();
  // Force-carrying contacts per ball, over the balls inside.
  double coordination = 0;
  // 1 - V_solid / V; spheres only (NaN for other shapes). Ball volumes inside the region
  // are exact; lens overlaps of balls are subtracted exactly when the lens lies wholly
  // inside or outside the region, in proportion to the two balls' inside fractions when
  // the region boundary cuts it.
  double porosity = 0;
};

// In a periodic domain each ball, contact and lens is taken at its image nearest to the
// region's centre: a region may cross a periodic face, and a box that is the whole cell
// measures the cell's average stress.
Measurement measure(const Model& m, const Region& r);

// Volume of a sphere (centre c, radius r) inside a sphere region (centre C, radius R).
double sphere_sphere_overlap(const Vec3& c, double r, const Vec3& C, double R);

}  // namespace talus
