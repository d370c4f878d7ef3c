// Hertz normal impacts of Chung & Ooi (2011), tests 1-3 (verification.md): maximum
// overlap, maximum force, contact duration and rebound speed.
#include <doctest/doctest.h>

#include "core/wall_generators.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

namespace {

struct HertzCase {
  const char* name;
  bool wall;
  double R, E, nu, rho, v;  // v: speed of each ball (pair) or of the ball (wall)
  double delta_max, f_max, tc;
};

struct Measured {
  double delta_max = 0, f_max = 0, tc = 0, rebound = 0;
};

Measured run(const HertzCase& c) {
  Model m;
  const double G = c.E / (2 * (1 + c.nu));
  const std::vector<NamedValue> props = {{"hz_shear", G}, {"hz_poiss", c.nu}};
  m.assignment.set_default(c.wall ? ContactType::BallFacet : ContactType::BallBall, "hertz", props);
  const double gap0 = 1e-3 * c.R;
  BallId a = 0, b = 0;
  if (c.wall) {
    m.add_wall(make_plane("floor", Vec3::Zero(), Vec3::UnitZ(), 10 * c.R));
    a = m.add_ball(ball_at(Vec3(0, 0, c.R + gap0), c.R, c.rho, Vec3(0, 0, -c.v)));
  } else {
    a = m.add_ball(ball_at(Vec3(0, 0, 0), c.R, c.rho, Vec3(c.v, 0, 0)));
    b = m.add_ball(ball_at(Vec3(2 * c.R + gap0, 0, 0), c.R, c.rho, Vec3(-c.v, 0, 0)));
  }
  const double approach = c.wall ? c.v : 2 * c.v;
  fixed_dt(m, c.tc / 4000);
  Measured r;
  std::vector<double> t, gap;
  const int steps = int(2 * gap0 / approach / (c.tc / 4000)) + 8000;
  for (int i = 0; i < steps; ++i) {
    m.cycle(1);
    const Vec3 xa = m.balls.pos[m.balls.slot(a)];
    const double g = c.wall ? xa.z() - c.R : (m.balls.pos[m.balls.slot(b)] - xa).norm() - 2 * c.R;
    t.push_back(m.time());
    gap.push_back(g);
    r.delta_max = std::max(r.delta_max, -g);
    r.f_max = std::max(r.f_max, m.balls.force[m.balls.slot(a)].norm());
  }
  auto x = zero_crossings(t, gap);
  REQUIRE(x.size() == 2);
  r.tc = x[1] - x[0];
  r.rebound = c.wall ? m.balls.vel[m.balls.slot(a)].z()
                     : (m.balls.vel[m.balls.slot(b)] - m.balls.vel[m.balls.slot(a)]).x() / 2;
  return r;
}

}  // namespace

TEST_CASE("hertz impacts: Chung and Ooi tests 1-3") {
  const HertzCase cases[] = {
      {"glass pair", false, 0.01, 48e9, 0.20, 2800, 10, 2.741e-4, 10.70e3, 40.34e-6},
      {"limestone pair", false, 0.01, 20e9, 0.25, 2500, 10, 3.683e-4, 7.108e3, 54.20e-6},
      {"Al alloy on a rigid wall", true, 0.1, 70e9, 0.30, 2699, 0.2, 4.972e-5, 11.37e3, 0.7320e-3},
      {"Al oxide on a rigid wall", true, 2.5e-3, 380e9, 0.23, 4000, 3.9, 8.092e-6, 615.1, 6.107e-6},
      {"cast iron on a rigid wall", true, 2.5e-3, 100e9, 0.25, 7000, 3.9, 1.720e-5, 506.6, 12.98e-6},
  };
  for (const HertzCase& c : cases) {
    CAPTURE(c.name);
    const Measured r = run(c);
    CHECK(r.delta_max == doctest::Approx(c.delta_max).epsilon(0.01).scale(0));
    CHECK(r.f_max == doctest::Approx(c.f_max).epsilon(0.01).scale(0));
    CHECK(r.tc == doctest::Approx(c.tc).epsilon(0.01).scale(0));
    CHECK(r.rebound == doctest::Approx(c.v).epsilon(0.001).scale(0));
  }
}
