// Motion: time-step modes, fixity, applied loads and local damping.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "core/wall_generators.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

TEST_CASE("automatic time step: stiffness limit with safety factor and dashpot factor") {
  const double kn = 1e6, R = 0.01, beta = 0.5;
  Model m;
  m.add_ball(ball_at(Vec3(0, 0, 0), R));
  m.add_ball(ball_at(Vec3(2 * R - 1e-5, 0, 0), R));
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", kn}, {"ks", 0.5 * kn}, {"dp_nratio", beta}});
  m.cycle(1);
  const double mass = m.balls.mass(0), I = m.balls.inertia(0);
  const double f = std::sqrt(1 + beta * beta) - beta;
  const double k = kn / (f * f);
  const auto step = [&](double kt) { return 0.8 * std::sqrt(mass / kt); };
  // the contact keeps k in single precision, rounded up: the step is at most 1.2e-7
  // shorter than from k itself, never longer
  CHECK(m.dt() == doctest::Approx(step(ContactStiffness::float_up(k))).epsilon(1e-12).scale(0));
  CHECK(m.dt() <= step(k) * (1 + 1e-15));
  CHECK(m.dt() >= step(k) * (1 - 1.2e-7));
  // The ball's spin meets the shear spring alone (ks R^2: its limit 0.8 sqrt(0.4 m / ks)
  // is the longer one here); with all of k turning it, the step would be 0.63 times this.
  CHECK(0.8 * std::sqrt(I / (k * R * R)) < 0.65 * m.dt());
}

// Two balls of radius R overlapping by 1e-5, with linear springs kn and ks = kn / 2.
static void add_touching_pair(Model& m, double kn, double R) {
  m.add_ball(ball_at(Vec3(0, 0, 0), R));
  m.add_ball(ball_at(Vec3(2 * R - 1e-5, 0, 0), R));
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", kn}, {"ks", 0.5 * kn}});
}

TEST_CASE("automatic time step: a ball's spin is limited by its contacts' shear springs") {
  // kn = 2 ks, no dashpots: the rotational limit sqrt(I / (ks arm^2)) = sqrt(0.8 m / kn)
  // binds, where sqrt(I / (kn arm^2)) would have been sqrt(0.4 m / kn).
  const double kn = 1e6, R = 0.01;
  Model m;
  add_touching_pair(m, kn, R);
  m.cycle(1);
  const double I = m.balls.inertia(0);
  const double gap = (2 * R - 1e-5) - R - R;
  const double arm = R + 0.5 * double(float(gap));  // from the gap kept in single precision
  // ks / kn = 1/2 is exactly 128 256ths of the float k_tran
  const double ks = 0.5 * double(ContactStiffness::float_up(kn));
  CHECK(m.dt() == doctest::Approx(0.8 * std::sqrt(I / (ks * arm * arm))).epsilon(1e-12).scale(0));
  CHECK(m.dt() <= 0.8 * std::sqrt(I / (0.5 * kn * arm * arm)) * (1 + 1e-15));
}

TEST_CASE("a contact's stiffness record keeps each part at or just above its value") {
  const double inf = std::numeric_limits<double>::infinity();
  struct Case { double tran, shear, rot; };
  for (const Case c : {Case{0, 0, 0}, Case{1e6, 5e5, 0}, Case{1e6, 4e5, 37.5}, Case{2.5e7, 1e7 / 3, 1e-3},
                       Case{3.0, 3.0, 1e30}, Case{1e-40, 1e-41, 1e-40}, Case{1e9, 0, 2.0}, Case{inf, 1e6, inf}}) {
    CAPTURE(c.tran);
    CAPTURE(c.shear);
    CAPTURE(c.rot);
    const ContactStiffness k = ContactStiffness::of(c.tran, c.shear, c.rot);
    CHECK(double(k.tran) == double(ContactStiffness::float_up(c.tran)));  // as before: full precision
    CHECK(k.shear() >= c.shear);
    CHECK(k.shear() <= double(k.tran));
    // the share in 256ths: at most a 256th of k_tran over
    if (c.tran < inf) CHECK(k.shear() <= c.shear + double(k.tran) / 256 * (1 + 1e-15));
    CHECK(k.rot() >= c.rot);
    if (c.rot < inf) CHECK(k.rot() <= c.rot * (1 + 6.2e-5) + 512 * double(std::numeric_limits<float>::denorm_min()));
    if (c.rot == 0) CHECK(k.rot() == 0);
    if (c.tran == 0) CHECK(k.shear() == 0);
  }
  // kratios 1, 2 and 4 are exact
  CHECK(ContactStiffness::of(2.0, 2.0, 0).shear() == 2.0);
  CHECK(ContactStiffness::of(2.0, 1.0, 0).shear() == 1.0);
  CHECK(ContactStiffness::of(2.0, 0.5, 0).shear() == 0.5);
  // a model that does not report k_shear (ForceResult's infinity) gets all of k_tran
  CHECK(ContactStiffness::of(2.0, ForceResult{}.k_shear, 0).shear() == 2.0);
}

TEST_CASE("a contact's stiffness is kept as the least float at or above it") {
  const double inf = std::numeric_limits<double>::infinity();
  const double fmax = std::numeric_limits<float>::max();
  for (const double k : {0.0, 1e-300, 1e-45, 3.0, 1.0 / 3, 2.5e7, 1e12 + 1, fmax, fmax * (1 + 1e-9), 1e300, inf}) {
    CAPTURE(k);
    const float f = ContactStiffness::float_up(k);
    CHECK(double(f) >= k);
    // the float below it is below k (for k = 0 and k = inf, f is k itself)
    if (k > 0 && k < inf) CHECK(double(std::nextafter(f, 0.0f)) < k);
    else CHECK(double(f) == k);
  }
}

TEST_CASE("automatic time step after fixed steps: the stiffness sums a fixed step skipped are redone") {
  // With a fixed time step the contact loop skips the ball-ball contacts' stiffness
  // records and the gather their per-ball sums; switching to the automatic one must not
  // use stale (zero) ones, which would give the maximum step. (The pair touches from the
  // start, so its record was never made before the switch.)
  const double kn = 1e6, R = 0.01;
  Model m;
  add_touching_pair(m, kn, R);
  m.timestep.kind = TimestepMode::Fixed;
  m.timestep.fixed = 1e-7;
  m.cycle(3);
  CHECK(m.least_m_over_k() == kInf);  // never summed yet
  m.timestep.kind = TimestepMode::Auto;
  m.timestep.safety = 0.01;  // (a step short enough that the pair stays where it is)
  m.cycle(1);
  const double mass = m.balls.mass(0), I = m.balls.inertia(0);
  const double arm = (m.balls.pos[1] - m.balls.pos[0]).norm() / 2;
  // (the spin against ks = kn / 2 binds)
  const double least = std::min(mass / kn, I / (0.5 * kn * arm * arm));
  CHECK(m.dt() == doctest::Approx(0.01 * std::sqrt(least)).epsilon(1e-6).scale(0));
  CHECK(m.least_m_over_k() == doctest::Approx(least).epsilon(1e-6).scale(0));
}

TEST_CASE("with a fixed time step a wall still sums its contacts' stiffness (the servo's gain)") {
  const double kn = 1e6, R = 0.01;
  Model m;
  m.add_ball(ball_at(Vec3(0, 0, R - 1e-5), R));
  m.add_ball(ball_at(Vec3(2 * R - 1e-5, 0, R - 1e-5), R));  // (and a ball-ball contact, skipped)
  const WallId w = m.add_wall(make_plane("floor", Vec3::Zero(), Vec3::UnitZ(), 1));
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 3 * kn}, {"ks", kn}});
  m.assignment.set_default(ContactType::BallFacet, "linear", {{"kn", kn}, {"ks", 0.5 * kn}});
  m.timestep.kind = TimestepMode::Fixed;
  m.timestep.fixed = 1e-7;
  m.cycle(2);
  // two ball-facet contacts of stiffness kn each, as single-precision records
  CHECK(m.wall(w).stiffness == 2 * double(ContactStiffness::float_up(kn)));
}

TEST_CASE("automatic time step: kinematic limit for a fast free ball") {
  Model m;
  m.skin = 1e-3;
  m.add_ball(ball_at(Vec3::Zero(), 0.01, 2000, Vec3(10, 0, 0)));
  m.cycle(1);
  CHECK(m.dt() == doctest::Approx(0.05 * 1e-3 / 10).epsilon(1e-12).scale(0));
}

TEST_CASE("measured time step is frozen after the measuring steps") {
  Model m;
  m.add_ball(ball_at(Vec3(0, 0, 0), 0.01, 2000, Vec3(0.05, 0, 0)));
  m.add_ball(ball_at(Vec3(0.0201, 0, 0), 0.01, 2000, Vec3(-0.05, 0, 0)));
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 1e5}});
  m.timestep.kind = TimestepMode::Measure;
  m.timestep.measure_steps = 50;
  double smallest = kInf;
  for (int i = 0; i < 50; ++i) {
    m.cycle(1);
    smallest = std::min(smallest, m.dt());
  }
  m.cycle(1);
  const double frozen = m.dt();
  CHECK(frozen == smallest);  // the smallest step seen while measuring
  m.cycle(2000);  // the balls collide and separate: the automatic step would change
  CHECK(m.dt() == frozen);
  Model a;
  a.add_ball(ball_at(Vec3(0, 0, 0), 0.01, 2000, Vec3(0.05, 0, 0)));
  a.cycle(10);
  CHECK(std::isfinite(a.dt()));
}

TEST_CASE("fixed components do not move; applied loads accelerate as F/m") {
  Model m;
  m.gravity = Vec3(0, 0, -9.81);
  const BallId a = m.add_ball(ball_at(Vec3::Zero(), 0.01));
  const BallId b = m.add_ball(ball_at(Vec3(1, 0, 0), 0.01));
  m.balls.fix[m.balls.slot(a)] = kFixVz;
  m.balls.use_applied();
  m.balls.applied_force[m.balls.slot(a)] = Vec3(2e-3, 0, 0);
  m.balls.applied_moment[m.balls.slot(b)] = Vec3(0, 0, 1e-6);
  m.balls.fix[m.balls.slot(b)] = kFixWx | kFixWy;
  fixed_dt(m, 1e-3);
  m.cycle(1000);
  const std::uint32_t sa = m.balls.slot(a), sb = m.balls.slot(b);
  CHECK(m.balls.pos[sa].z() == 0.0);
  CHECK(m.balls.vel[sa].x() == doctest::Approx(2e-3 / m.balls.mass(sa) * m.time()).epsilon(1e-12).scale(0));
  CHECK(m.balls.spin[sb].z() == doctest::Approx(1e-6 / m.balls.inertia(sb) * m.time()).epsilon(1e-12).scale(0));
  CHECK(m.balls.vel[sb].z() == doctest::Approx(-9.81 * m.time()).epsilon(1e-12).scale(0));
}

TEST_CASE("local damping reduces a steady force by the factor (1 - alpha)") {
  Model m;
  m.gravity = Vec3(0, 0, -10);
  BallSpec b = ball_at(Vec3::Zero(), 0.01);
  b.damp = 0.7;
  m.add_ball(b);
  fixed_dt(m, 1e-3);
  m.cycle(101);
  // The first step starts at rest (no damping); then every step adds g (1 - alpha) dt.
  CHECK(m.balls.vel[0].z() == doctest::Approx(-10 * 1e-3 * (1 + 100 * 0.3)).epsilon(1e-12).scale(0));
}
