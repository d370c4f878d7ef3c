// Clumps: mass properties of pebble unions, free rigid rotation (angular momentum and
// energy kept), and a clump resting on a floor.
#include <doctest/doctest.h>

#include "core/clump.hpp"
#include "core/wall_generators.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

TEST_CASE("a two-pebble clump has the analytic mass and inertia") {
  const double r = 1, rho = 1000, ms = rho * 4.0 / 3.0 * kPi;
  // touching pebbles: two spheres and the parallel-axis theorem
  const auto a = union_mass_properties({Vec3(-1, 0, 0), Vec3(1, 0, 0)}, {r, r}, rho, 160);
  CHECK(a.mass == doctest::Approx(2 * ms).epsilon(2e-3).scale(0));
  CHECK(a.inertia(0, 0) == doctest::Approx(2 * 0.4 * ms).epsilon(3e-3).scale(0));
  CHECK(a.inertia(1, 1) == doctest::Approx(2 * (0.4 * ms + ms)).epsilon(3e-3).scale(0));
  CHECK(std::abs(a.com.x()) < 1e-12);
  // overlapping pebbles at distance d: two spheres less the lens pi (4r + d)(2r - d)^2 / 12
  const double d = 1;
  const auto b = union_mass_properties({Vec3(0, 0, 0), Vec3(d, 0, 0)}, {r, r}, rho, 160);
  const double lens = kPi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  CHECK(b.mass == doctest::Approx(rho * (2 * 4.0 / 3.0 * kPi - lens)).epsilon(2e-3).scale(0));
  CHECK(b.com.x() == doctest::Approx(0.5).epsilon(1e-9).scale(0));
}

TEST_CASE("a freely spinning asymmetric clump keeps its angular momentum and energy") {
  Model m;
  fixed_dt(m, 1e-4);
  ClumpSpec s;
  s.pos = {Vec3(0, 0, 0), Vec3(1.5, 0, 0), Vec3(0, 0.8, 0.3)};
  s.radius = {1, 0.7, 0.5};
  s.spin = Vec3(1, 2, 0.5);
  s.grid = 64;
  m.add_clump(s);
  const Clump& c = m.clumps[0];
  const Vec3 L0 = c.L;
  const double e0 = c.kinetic_energy();
  auto dist = [&] { return (m.balls.pos[m.balls.slot(c.pebbles[1])] - m.balls.pos[m.balls.slot(c.pebbles[0])]).norm(); };
  const double d01 = dist();
  m.cycle(20000);  // two seconds: several turns
  CHECK(c.L == L0);  // no moment: exactly
  CHECK(c.kinetic_energy() == doctest::Approx(e0).epsilon(1e-4).scale(0));
  CHECK(dist() == doctest::Approx(d01).epsilon(1e-12).scale(0));  // rigid
  CHECK(m.contact_count() == 0);  // pebbles of one clump never touch each other
  CHECK(error_of([&] { m.delete_ball(c.pebbles[0]); }).find("pebble of clump 1") != std::string::npos);
}

TEST_CASE("a clump dropped on a floor comes to rest carrying its weight") {
  Model m;
  m.gravity = Vec3(0, 0, -9.81);
  m.assignment.set_default(ContactType::BallFacet, "linear", {{"kn", 1e5}, {"ks", 1e5}, {"fric", 0.5}});
  m.add_wall(make_plane("floor", Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0));
  ClumpSpec s;
  s.pos = {Vec3(0, 0, 0.03), Vec3(0.015, 0, 0.035), Vec3(0, 0.012, 0.04)};
  s.radius = {0.01, 0.008, 0.009};
  s.damp = 0.7;
  s.grid = 64;
  m.add_clump(s);
  m.cycle(40000);
  const double weight = m.clumps[0].mass * 9.81;
  CHECK(-m.wall("floor").force.z() == doctest::Approx(weight).epsilon(1e-3).scale(0));
  CHECK(m.clumps[0].vel.norm() < 1e-4);
}
