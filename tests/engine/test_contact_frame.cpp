// The contact frame's turn (rotate_into_plane), which carries every shear force, bond
// moment and flat-joint frame from one step to the next: an exact rotation, checked
// against the axis-angle rotations it stands for.
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "contact/model_api.hpp"

using namespace talus;

namespace {
// The tilt taking n_old to n about n_old x n, then the spin about n, with the angles from
// trigonometry. The spin's angle is 2 atan(phi/2) for phi = wmean . n dt: phi less
// phi^3/12, the rotation whose half-angle tangent is phi/2.
Vec3 turned(const Vec3& v, const Kinematics& k) {
  const Vec3 a = k.n_old.cross(k.n);
  const Vec3 tilted = Eigen::AngleAxisd(std::atan2(a.norm(), k.n_old.dot(k.n)), a.normalized()) * v;
  return Eigen::AngleAxisd(2 * std::atan(0.5 * k.wmean.dot(k.n) * k.dt), k.n) * tilted;
}

Kinematics frame(const Vec3& n_old, const Vec3& tilt, const Vec3& wmean, double dt) {
  Kinematics k{};
  k.n_old = n_old.normalized();
  k.n = (k.n_old + tilt).normalized();
  k.wmean = wmean;
  k.dt = dt;
  k.first = false;
  return k;
}
}  // namespace

TEST_CASE("the contact frame's turn is the exact rotation of tilt and spin, at any step size") {
  // from a step's typical turn (1e-5 rad) to a large one (0.3 rad tilt, 0.2 rad spin)
  for (const double scale : {1e-5, 1e-3, 0.3}) {
    CAPTURE(scale);
    const Kinematics k = frame(Vec3(1, 0.3, -0.2), scale * Vec3(0.1, 1, 0.5), Vec3(20, 12.5, -7.5), scale * 0.05);
    const Vec3 v = 3.7 * k.n_old.cross(Vec3::UnitZ()).normalized();  // a force in the old plane
    const Vec3 w = rotate_into_plane(v, k);
    // (the first-order turn of builds before this one was 1e-10 off at scale 1e-5)
    CHECK((w - turned(v, k)).norm() <= 1e-14 * v.norm());
    CHECK(std::abs(w.norm() - v.norm()) <= 1e-14 * v.norm());
    CHECK(std::abs(w.dot(k.n)) <= 1e-15 * v.norm());
  }
}

TEST_CASE("a normal that flips by more than 120 degrees in a step still leaves the force in the new plane") {
  const Kinematics k = frame(Vec3(1, 0, 0), Vec3(-1.9, 0.3, 0), Vec3(0, 0, 0), 1e-6);
  REQUIRE(k.n_old.dot(k.n) < -0.5);
  const Vec3 v(0, 2, 0.5);
  const Vec3 w = rotate_into_plane(v, k);
  CHECK(std::abs(w.dot(k.n)) <= 1e-14 * v.norm());
  CHECK(w.norm() == doctest::Approx(v.norm()).epsilon(1e-14));
}
