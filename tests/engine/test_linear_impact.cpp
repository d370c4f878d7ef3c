// Linear spring-dashpot normal impact against the analytical solution
// (verification.md, "Linear spring-dashpot normal impact").
#include <doctest/doctest.h>

#include "support.hpp"

using namespace talus;
using namespace talus::test;

namespace {

struct Impact {
  double en, tc, tc_undamped, ke_before, ke_after;
};

// Two equal balls approach head-on at 1 m/s each; returns restitution, contact duration
// (from the gap's zero crossings) and kinetic energies before and after.
Impact linear_impact(double zeta, double steps_per_tc, double phase = 0) {
  const double R = 0.01, rho = 2000, kn = 1e5;
  Model m;
  const BallId a = m.add_ball(ball_at(Vec3(0, 0, 0), R, rho, Vec3(1, 0, 0)));
  const double mass = rho * 4.0 / 3.0 * kPi * R * R * R, mstar = mass / 2;
  const double tc0 = kPi * std::sqrt(mstar / kn);
  // `phase` shifts where contact starts within a step (the gap closes 2 m/s * dt a step).
  const double gap0 = 1e-4 + phase * 2 * tc0 / steps_per_tc;
  const BallId b = m.add_ball(ball_at(Vec3(2 * R + gap0, 0, 0), R, rho, Vec3(-1, 0, 0)));
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", kn}, {"dp_nratio", zeta}});
  fixed_dt(m, tc0 / steps_per_tc);
  Impact r{};
  r.tc_undamped = tc0;
  r.ke_before = m.kinetic_energy();
  std::vector<double> t, gap;
  for (int i = 0; i < int(4 * steps_per_tc); ++i) {
    m.cycle(1);
    const Vec3 d = m.balls.pos[m.balls.slot(b)] - m.balls.pos[m.balls.slot(a)];
    t.push_back(m.time());
    gap.push_back(d.norm() - 2 * R);
  }
  auto x = zero_crossings(t, gap);
  REQUIRE(x.size() == 2);
  r.tc = x[1] - x[0];
  const Vec3 vrel = m.balls.vel[m.balls.slot(b)] - m.balls.vel[m.balls.slot(a)];
  r.en = vrel.x() / 2.0;  // approach was -2 m/s
  r.ke_after = m.kinetic_energy();
  return r;
}

}  // namespace

TEST_CASE("linear impact: restitution and duration over the damping-ratio table") {
  struct Row {
    double zeta, en, tc_ratio;
  };
  const Row table[] = {{0, 1.000000, 1.000000},    {0.05, 0.854468, 1.001252},
                       {0.10, 0.729248, 1.005038}, {0.30, 0.372326, 1.048285},
                       {0.50, 0.163034, 1.154701}, {0.70, 0.045988, 1.400280}};
  for (const Row& row : table) {
    CAPTURE(row.zeta);
    // With dashpots the restitution converges only at first order in dt (the dashpot
    // sees the half-step velocity and the contact ends on a step boundary): -3.3 % at
    // zeta = 0.7 with tc/200, -0.3 % with tc/1600. See docs/verification.md.
    const Impact r = linear_impact(row.zeta, 1600);
    CHECK(r.en == doctest::Approx(row.en).epsilon(0.005).scale(0));
    CHECK(r.tc / r.tc_undamped == doctest::Approx(row.tc_ratio).epsilon(0.01).scale(0));
  }
}

TEST_CASE("linear impact: energy conserved at zeta = 0, error falling as dt^2") {
  // The error depends on where in a step contact begins and ends, so each time step
  // takes the worst of several phases: the envelope is what converges as dt^2.
  std::vector<double> err;
  for (double n : {50.0, 100.0, 200.0, 400.0}) {
    double worst = 0;
    for (double phase : {0.0, 0.2, 0.4, 0.6, 0.8}) {
      const Impact r = linear_impact(0, n, phase);
      worst = std::max(worst, std::abs(r.ke_after / r.ke_before - 1));
    }
    err.push_back(worst);
    MESSAGE("steps per contact " << n << ": worst relative energy error " << worst);
  }
  CHECK(err[1] < 1e-4);
  // Order of convergence from a least-squares fit of log(err) against log(dt).
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < err.size(); ++i) {
    const double x = std::log(1.0 / (50.0 * std::pow(2.0, double(i)))), y = std::log(err[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double k = double(err.size());
  const double order = (k * sxy - sx * sy) / (k * sxx - sx * sx);
  MESSAGE("observed order " << order);
  CHECK(order > 1.8);
}

TEST_CASE("linear impact: published cross-code displacement case") {
  // Two spheres r = 0.1 m, rho = 2000, touching, +-2 m/s; the suite's kn = 2370.678 N/m
  // and c = 100.864 N s/m act on each sphere's own motion, which for the pair is a contact
  // of stiffness kn/2 (two springs in series, here by inheritance of the balls' kn) and a
  // critical damping ratio 0.357857.
  Model m;
  const double r = 0.1;
  const BallId a = m.add_ball(ball_at(Vec3(0, 0, 0), r, 2000, Vec3(2, 0, 0)));
  m.add_ball(ball_at(Vec3(2 * r, 0, 0), r, 2000, Vec3(-2, 0, 0)));
  auto& kn = m.balls.attribute("kn");
  kn[0] = kn[1] = 2370.678;
  m.assignment.set_default(ContactType::BallBall, "linear", {{"dp_nratio", 0.357857}});
  fixed_dt(m, 1e-5);
  m.cycle(5001);
  CHECK(m.time() == doctest::Approx(0.05001).epsilon(1e-12).scale(0));
  const double disp = m.balls.disp[m.balls.slot(a)].x();
  CHECK(disp == doctest::Approx(0.0666373).epsilon(1e-4).scale(0));
}
