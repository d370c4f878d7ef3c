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

TEST_CASE("the model's kinetic energy counts a clump once, as a rigid body") {
  Model m;
  ClumpSpec s;
  s.pos = {Vec3(0, 0, 0), Vec3(1.5e-3, 0, 0), Vec3(0, 1e-3, 0)};
  s.radius = {1e-3, 0.8e-3, 0.6e-3};
  s.density = 2000;
  s.vel = Vec3(0.1, -0.2, 0.3);
  s.spin = Vec3(3, 1, -2);
  m.add_clump(s);
  CHECK(m.kinetic_energy() == doctest::Approx(m.clumps[0].kinetic_energy()).epsilon(1e-14).scale(0));
  // a free ball adds its own
  BallSpec b = ball_at(Vec3(1, 1, 1), 1e-3);
  b.vel = Vec3(1, 0, 0);
  const BallId id = m.add_ball(b);
  const double mb = m.balls.mass(m.balls.slot(id));
  CHECK(m.kinetic_energy() == doctest::Approx(m.clumps[0].kinetic_energy() + 0.5 * mb).epsilon(1e-14).scale(0));
}

TEST_CASE("replacing balls by clumps keeps each ball's volume and centre and turns them at random") {
  Model m(11);
  const int side = 14;  // 2744 balls apart from each other
  std::vector<BallId> ids;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int k = 0; k < side; ++k) {
        BallSpec b = ball_at(Vec3(i, j, k) * 1e-2, 1e-3 * (1 + 0.1 * ((i + j + k) % 5)));
        b.density = 2500;
        b.vel = Vec3(0, 0, -0.5);
        ids.push_back(m.add_ball(b));
      }
  std::vector<Vec3> centre;
  std::vector<double> volume;
  for (BallId id : ids) {
    const std::uint32_t s = m.balls.slot(id);
    centre.push_back(m.balls.pos[s]);
    volume.push_back(4.0 / 3.0 * kPi * std::pow(m.balls.radius[s], 3));
  }
  // an elongated template: two pebbles of radius 1 at distance 1
  const ClumpTemplate t = make_clump_template({Vec3(0, 0, 0), Vec3(1, 0, 0)}, {1, 1}, 96);
  m.replace_by_clumps(t, ids);
  REQUIRE(m.clumps.size() == ids.size());
  CHECK(m.balls.size() == 2 * ids.size());
  double worst_mass = 0, worst_pos = 0, worst_length = 0;
  Eigen::Matrix3d aa = Eigen::Matrix3d::Zero();  // mean of a a^T for the long axis a
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const Clump& c = m.clumps[k];
    worst_mass = std::max(worst_mass, std::abs(c.mass / (2500 * volume[k]) - 1));
    worst_pos = std::max(worst_pos, (c.pos - centre[k]).norm());
    const Vec3 p1 = m.balls.pos[m.balls.slot(c.pebbles[0])], p2 = m.balls.pos[m.balls.slot(c.pebbles[1])];
    const double scale = std::cbrt(volume[k] / t.volume);
    worst_length = std::max(worst_length, std::abs((p2 - p1).norm() / scale - 1));
    const Vec3 a = (p2 - p1).normalized();
    aa += a * a.transpose() / double(ids.size());
    CHECK(c.vel == Vec3(0, 0, -0.5));
  }
  CHECK(worst_mass < 1e-12);
  CHECK(worst_pos < 1e-15);
  CHECK(worst_length < 1e-12);
  // isotropic: the mean of a a^T is I/3 (sampling error about 1/sqrt(n) ~ 0.02)
  MESSAGE("orientation tensor " << aa);
  CHECK((aa - Eigen::Matrix3d::Identity() / 3).cwiseAbs().maxCoeff() < 0.03);
}

TEST_CASE("a pebble's time step keeps its contacts' whole stiffness, a free ball's spin only the shear") {
  // A free ball and a one-pebble clump of the same size, each touching another ball, with
  // kn = 2 ks: the free ball's spin limit is I / (ks arm^2) = 0.8 m / kn, the pebble's
  // stays I / (kn arm^2) = 0.4 m / kn (its clump turns about a centre off the normal,
  // where the normal spring adds torque).
  const double kn = 1e6, R = 0.01, gap = -1e-5;
  auto least = [&](bool clump) {
    Model m;
    m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", kn}, {"ks", 0.5 * kn}});
    m.timestep.safety = 0.01;  // (a step short enough that the pair stays in contact)
    m.add_ball(ball_at(Vec3(0, 0, 0), R));
    const Vec3 at(2 * R + gap, 0, 0);
    if (clump) {
      ClumpSpec s;
      s.pos = {at};
      s.radius = {R};
      s.density = 2000;
      s.grid = 64;
      m.add_clump(s);
    } else {
      m.add_ball(ball_at(at, R));
    }
    m.cycle(1);
    return m.least_m_over_k();
  };
  const double mass = 2000 * sphere_volume(R);  // (the arm is R less 2.5e-4 of it)
  CHECK(least(false) == doctest::Approx(0.8 * mass / kn).epsilon(1e-3).scale(0));
  CHECK(least(true) == doctest::Approx(0.4 * mass / kn).epsilon(1e-3).scale(0));
}
