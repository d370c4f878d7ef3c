#pragma once
// Clumps: rigid bodies made of overlapping pebbles (balls that move together). The clump
// carries the mass, centre of mass and principal inertia of the union of its pebbles;
// it moves by Newton's and Euler's equations under the sum of its pebbles' forces and
// moments, and sets their positions, velocities and spins every step. Pebbles of one
// clump have no contacts with each other.
#include <Eigen/Geometry>
#include <vector>

#include "core/groups.hpp"
#include "core/vec.hpp"

namespace talus {

struct ClumpSpec {
  std::vector<Vec3> pos;        // pebble centres (world)
  std::vector<double> radius;   // pebble radii
  double density = 2650;
  Vec3 vel = Vec3::Zero(), spin = Vec3::Zero();
  double damp = 0;
  GroupMask groups = 0;
  int grid = 96;                // cells per side of the mass-property quadrature
};

// Mass, centre of mass and inertia tensor (about the centre of mass) of the union of
// spheres, by midpoint quadrature on a grid x grid x grid lattice over its bounding box
// (relative error about 1/grid^2 for smooth parts, 1/grid at the surface).
struct MassProperties {
  double mass = 0;
  Vec3 com = Vec3::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};
MassProperties union_mass_properties(const std::vector<Vec3>& pos, const std::vector<double>& radius,
                                     double density, int grid);

// A clump's shape: its pebbles in the principal frame (centre of mass at the origin),
// with the volume and principal moments per unit density of their union; `com` and
// `frame` (body to given coordinates) say where the pebbles it was made from lay. A
// shape scaled by s has s^3 the volume and s^5 the moments, so one quadrature serves a
// whole sample of clumps.
struct ClumpTemplate {
  std::vector<Vec3> body;
  std::vector<double> radius;
  double volume = 0;
  Vec3 inertia = Vec3::Zero();
  Vec3 com = Vec3::Zero();
  Eigen::Quaterniond frame = Eigen::Quaterniond::Identity();
};
ClumpTemplate make_clump_template(const std::vector<Vec3>& pos, const std::vector<double>& radius, int grid);

// Where and how a template becomes a clump.
struct ClumpPlacement {
  Vec3 pos = Vec3::Zero();   // centre of mass
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // body to world
  double scale = 1;
  double density = 2650;
  Vec3 vel = Vec3::Zero(), spin = Vec3::Zero();
  double damp = 0;
  GroupMask groups = 0;
};

struct Clump {
  std::vector<BallId> pebbles;
  std::vector<Vec3> body;            // pebble centres in the body (principal) frame
  double mass = 0;
  Vec3 inertia = Vec3::Zero();       // principal moments
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // body to world
  Vec3 pos = Vec3::Zero();           // centre of mass
  Vec3 vel = Vec3::Zero();
  Vec3 L = Vec3::Zero();             // angular momentum about the centre of mass (world)
  double damp = 0;
  // Angular velocity (world) from the angular momentum: R I^-1 R^T L.
  Vec3 spin() const {
    const Eigen::Matrix3d R = q.toRotationMatrix();
    return R * (R.transpose() * L).cwiseQuotient(inertia);
  }
  double kinetic_energy() const { return 0.5 * (mass * vel.squaredNorm() + L.dot(spin())); }
};

}  // namespace talus
