// Friction and rolling resistance against Newton's second law.
#include <doctest/doctest.h>

#include "core/wall_generators.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

namespace {
// A ball that cannot spin, resting on a floor under gravity, pushed sideways by a force
// larger than friction: it slides with a = (F - mu m g)/m.
double sliding_acceleration(const char* model, const std::vector<NamedValue>& props, double mu) {
  Model m;
  m.gravity = Vec3(0, 0, -9.81);
  m.add_wall(make_plane("floor", Vec3::Zero(), Vec3::UnitZ(), 10));
  const double R = 0.01;
  const BallId id = m.add_ball(ball_at(Vec3(0, 0, R), R));
  const std::uint32_t s = m.balls.slot(id);
  m.balls.fix[s] = kFixSpin;
  m.assignment.set_default(ContactType::BallFacet, model, props);
  // Settle on the floor first (with damping), then push.
  m.balls.damp[s] = 0.7;
  m.cycle(20000);
  m.balls.damp[s] = 0;
  const double weight = m.balls.mass(s) * 9.81;
  m.balls.use_applied();
  m.balls.applied_force[s] = Vec3(2 * mu * weight, 0, 0);
  m.cycle(2000);
  const double v0 = m.balls.vel[s].x(), t0 = m.time();
  m.cycle(5000);
  (void)mu;
  return (m.balls.vel[s].x() - v0) / (m.time() - t0);
}
}  // namespace

TEST_CASE("a sliding ball obeys Coulomb friction (linear and hertz)") {
  const double mu = 0.4, g = 9.81;
  const double lin = sliding_acceleration("linear", {{"kn", 1e5}, {"ks", 1e5}, {"fric", mu}, {"dp_nratio", 0.3}}, mu);
  CHECK(lin == doctest::Approx(mu * g).epsilon(1e-3).scale(0));  // (2 mu W - mu W)/m
  const double hz = sliding_acceleration("hertz", {{"hz_shear", 1e8}, {"hz_poiss", 0.25}, {"fric", mu}, {"dp_nratio", 0.3}}, mu);
  CHECK(hz == doctest::Approx(mu * g).epsilon(1e-3).scale(0));
}

TEST_CASE("rolling resistance decelerates a rolling ball at 5/7 mu_r g") {
  Model m;
  m.gravity = Vec3(0, 0, -9.81);
  m.add_wall(make_plane("floor", Vec3::Zero(), Vec3::UnitZ(), 100));
  const double R = 0.01, mur = 0.05, v = 0.5;
  const BallId id = m.add_ball(ball_at(Vec3(0, 0, R), R));
  const std::uint32_t s = m.balls.slot(id);
  m.assignment.set_default(ContactType::BallFacet, "rrlinear",
                           {{"kn", 1e6}, {"ks", 1e6}, {"fric", 1.0}, {"rr_fric", mur}, {"dp_nratio", 0.5}});
  m.balls.damp[s] = 0.7;
  m.cycle(20000);  // settle
  m.balls.damp[s] = 0;
  m.balls.vel[s] = Vec3(v, 0, 0);
  m.balls.spin[s] = Vec3(0, v / R, 0);  // rolling without slip
  m.cycle(2000);
  const double v0 = m.balls.vel[s].x(), t0 = m.time();
  m.cycle(10000);
  const double a = (m.balls.vel[s].x() - v0) / (m.time() - t0);
  // Moment mu_r R Fn (Rbar = R against a wall) against a ball of inertia 2/5 m R^2:
  // a = -mu_r g / (1 + 2/5).
  CHECK(a == doctest::Approx(-mur * 9.81 / 1.4).epsilon(2e-3).scale(0));
  CHECK(m.balls.vel[s].x() > 0);
}
