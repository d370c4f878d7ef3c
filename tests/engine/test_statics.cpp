// Gravity and statics (verification.md): free fall, the weight of a settled packing on
// the floor, and the elastic constants of a simple cubic lattice.
#include <doctest/doctest.h>

#include <random>

#include "core/wall_generators.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

TEST_CASE("free fall matches g t^2 / 2 and g t") {
  Model m;
  m.gravity = Vec3(0, 0, -9.81);
  const BallId id = m.add_ball(ball_at(Vec3(0, 0, 0), 0.01));
  fixed_dt(m, 1e-4);
  m.cycle(10000);
  const double t = m.time();
  const std::uint32_t s = m.balls.slot(id);
  CHECK(t == doctest::Approx(1.0).epsilon(1e-12).scale(0));
  CHECK(m.balls.pos[s].z() == doctest::Approx(-0.5 * 9.81 * t * t).epsilon(1e-3).scale(0));
  CHECK(m.balls.vel[s].z() == doctest::Approx(-9.81 * t).epsilon(1e-3).scale(0));
  CHECK(m.balls.pos[s].x() == 0.0);
}

TEST_CASE("floor force equals the weight of balls settled in a facet box") {
  // with local damping, and with FIRE relaxation (which must give the same statics; FIRE
  // is for conservative, here frictionless, systems: it stalls where friction slips),
  // also with FIRE's time step allowed to grow to twice the automatic one
  for (const double fire_dt : {0.0, 1.0, 2.0}) {
  const bool fire = fire_dt > 0;
  CAPTURE(fire_dt);
  Model m(7);
  m.gravity = Vec3(0, 0, -9.81);
  const double L = 0.01;
  for (auto& w : make_box("box", Vec3(0, 0, 0), Vec3(L, L, 2 * L))) m.add_wall(std::move(w));
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 1e4}, {"ks", 1e4}, {"fric", fire ? 0.0 : 0.3}});
  // Frictionless walls, so the side walls carry no weight.
  m.assignment.set_default(ContactType::BallFacet, "linear", {{"kn", 2e4}, {"ks", 2e4}});
  std::uniform_real_distribution<double> u(0, 1);
  double weight = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 8; ++k) {
        BallSpec b = ball_at(Vec3((i + 0.5) * L / 4, (j + 0.5) * L / 4, (k + 0.5) * L / 4),
                             0.8e-3 + 0.3e-3 * u(m.rng));
        b.damp = 0.7;
        m.add_ball(b);
      }
  for (std::size_t s = 0; s < m.balls.size(); ++s) weight += m.balls.mass(s) * 9.81;
  // a ball far away, moving at a fixed velocity: neither damping nor FIRE may change it
  BallSpec driven = ball_at(Vec3(1, 0, 0), 1e-3);
  driven.vel = Vec3(0.01, 0, 0);
  const BallId driven_id = m.add_ball(driven);
  m.balls.fix[m.balls.slot(driven_id)] = kFixVel;
  SolveLimits lim;
  lim.mean_ratio = 1e-7;
  lim.max_ratio = 1e-5;
  lim.max_steps = 200000;
  lim.fire = fire;
  lim.fire_dt_max = std::max(1.0, fire_dt);
  const SolveResult r = m.solve(lim);
  MESSAGE("settled in " << r.steps << " steps, mean ratio " << r.mean_ratio << " max " << r.max_ratio);
  REQUIRE(r.converged);
  CHECK(-m.wall("box.zmin").force.z() == doctest::Approx(weight).epsilon(1e-4).scale(0));
  CHECK(m.wall("box.zmax").force.norm() == 0.0);
  CHECK(m.balls.vel[m.balls.slot(driven_id)] == Vec3(0.01, 0, 0));
  }
}

TEST_CASE("a FIRE solve turns local damping off, and it comes back afterwards") {
  Model m;
  m.gravity = Vec3(0, 0, -9.81);
  BallSpec b = ball_at(Vec3(0, 0, 0), 0.01);
  b.damp = 0.7;
  const BallId id = m.add_ball(b);
  fixed_dt(m, 1e-4);
  SolveLimits lim;
  lim.fire = true;
  lim.max_steps = 1000;
  m.solve(lim);  // free fall: the power F.v stays positive and the mixing keeps v along g
  const std::uint32_t s = m.balls.slot(id);
  CHECK(m.balls.vel[s].z() == doctest::Approx(-9.81 * m.time()).epsilon(1e-12).scale(0));
  m.balls.vel[s].setZero();
  const double t0 = m.time();
  m.cycle(1000);  // damped fall: (1 - 0.7) g after the first step (v = 0 has no damping)
  CHECK(m.balls.vel[s].z() == doctest::Approx(-0.3 * 9.81 * (m.time() - t0)).epsilon(1e-2).scale(0));
}

TEST_CASE("simple cubic lattice: E = kn/(2R), nu = 0") {
  const int n = 4;
  const double R = 1e-3, kn = 1e6;
  Model m;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        BallSpec b = ball_at(Vec3((2 * i + 1) * R, (2 * j + 1) * R, (2 * k + 1) * R), R);
        b.damp = 0.7;
        m.add_ball(b);
      }
  const double h = 2 * R * n;
  const WallId bottom = m.add_wall(make_plane("bottom", Vec3(n * R, n * R, 0), Vec3::UnitZ(), 4 * h));
  const WallId top = m.add_wall(make_plane("top", Vec3(n * R, n * R, h), -Vec3::UnitZ(), 4 * h));
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", kn}, {"ks", 0.5 * kn}});
  m.assignment.set_default(ContactType::BallFacet, "linear", {{"kn", 2 * kn}, {"ks", kn}});
  auto layer_mean = [&](int axis, double target) {
    double sum = 0;
    int cnt = 0;
    for (std::size_t s = 0; s < m.balls.size(); ++s)
      if (std::abs(m.balls.pos[s][axis] - m.balls.disp[s][axis] - target) < 0.5 * R)
        sum += m.balls.pos[s][axis], ++cnt;
    return sum / cnt;
  };
  const double z0 = layer_mean(2, (2 * n - 1) * R) - layer_mean(2, R);
  const double x0 = layer_mean(0, (2 * n - 1) * R) - layer_mean(0, R);
  // Push the top platen down by 1e-5 of the height, then let the lattice come to rest.
  m.wall(top).velocity = Vec3(0, 0, -1e-3);
  fixed_dt(m, 1e-6);
  const double travel = 1e-5 * h;
  m.cycle(std::uint64_t(std::llround(travel / 1e-3 / 1e-6)));
  m.wall(top).velocity.setZero();
  SolveLimits lim;
  lim.mean_ratio = 1e-9;
  lim.max_ratio = 1e-7;
  REQUIRE(m.solve(lim).converged);
  const double eps_z = (layer_mean(2, (2 * n - 1) * R) - layer_mean(2, R)) / z0 - 1;
  const double eps_x = (layer_mean(0, (2 * n - 1) * R) - layer_mean(0, R)) / x0 - 1;
  const double stress = m.wall(top).force.z() / (h * h);  // compressive, positive
  const double E = stress / -eps_z;
  MESSAGE("E " << E << "  expected " << kn / (2 * R) << "  nu " << -eps_x / eps_z);
  CHECK(m.wall(bottom).force.z() == doctest::Approx(-m.wall(top).force.z()).epsilon(1e-6).scale(0));
  CHECK(E == doctest::Approx(kn / (2 * R)).epsilon(0.005).scale(0));
  CHECK(std::abs(eps_x / eps_z) < 1e-3);
}
