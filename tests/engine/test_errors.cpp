// Bad input is rejected with a message naming the object, the key and the value; an
// unstable run stops with the ball, the step and the time step.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/wall_generators.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

TEST_CASE("invalid ball values are rejected with the key and the value") {
  Model m;
  const std::string neg = error_of([&] { m.add_ball(ball_at(Vec3::Zero(), -0.5)); });
  CHECK(contains(neg, "ball"));
  CHECK(contains(neg, "radius"));
  CHECK(contains(neg, "-0.5"));
  const std::string nan = error_of([&] { m.add_ball(ball_at(Vec3(0, NAN, 0), 1)); });
  CHECK(contains(nan, "position"));
  CHECK(contains(nan, "nan"));
  const std::string zero_mass = error_of([&] { m.add_ball(ball_at(Vec3::Zero(), 1, 0.0)); });
  CHECK(contains(zero_mass, "density"));
  CHECK(contains(zero_mass, "must be > 0"));
  const std::string damp = error_of([&] { BallSpec b = ball_at(Vec3::Zero(), 1); b.damp = 1.5; m.add_ball(b); });
  CHECK(contains(damp, "damp"));
  CHECK(contains(damp, "[0, 1]"));
  CHECK(m.balls.size() == 0);  // nothing half-created
  const std::string missing = error_of([&] { m.balls.slot(42); });
  CHECK(contains(missing, "ball 42"));
}

TEST_CASE("invalid contact-model input is rejected with close matches") {
  Model m;
  const std::string model = error_of([&] { m.assignment.set_default(ContactType::BallBall, "lineer", {}); });
  CHECK(contains(model, "unknown contact model 'lineer'"));
  CHECK(contains(model, "did you mean 'linear'"));
  const std::string key = error_of([&] { m.assignment.set_default(ContactType::BallBall, "linear", {{"fricc", 0.5}}); });
  CHECK(contains(key, "unknown property 'fricc' for linear"));
  CHECK(contains(key, "did you mean 'fric'"));
  const std::string stiff = error_of([&] { m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", -1e6}}); });
  CHECK(contains(stiff, "kn"));
  CHECK(contains(stiff, "-1000000"));
  CHECK(contains(stiff, "allowed range"));
  const std::string inf = error_of([&] { m.assignment.set_default(ContactType::BallBall, "hertz", {{"hz_shear", INFINITY}}); });
  CHECK(contains(inf, "hz_shear"));
  const std::string state = error_of([&] { m.assignment.set_default(ContactType::BallBall, "linear", {{"fn", 1.0}}); });
  CHECK(contains(state, "state variable"));
  const std::string whole = error_of([&] { m.assignment.set_default(ContactType::BallBall, "linear", {{"dp_mode", 1.5}}); });
  CHECK(contains(whole, "whole number"));
}

TEST_CASE("invalid walls and settings are rejected") {
  Model m;
  const std::string vtx = error_of([&] { Wall w("w", {Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, NAN, 0)}, {{0, 1, 2}}); });
  CHECK(contains(vtx, "wall 'w'"));
  CHECK(contains(vtx, "vertex 2"));
  m.add_wall(make_plane("floor", Vec3::Zero(), Vec3::UnitZ(), 1));
  const std::string dup = error_of([&] { m.add_wall(make_plane("floor", Vec3::Zero(), Vec3::UnitZ(), 1)); });
  CHECK(contains(dup, "'floor'"));
  const std::string dt = error_of([&] {
    m.add_ball(ball_at(Vec3(0, 0, 1), 0.1));
    fixed_dt(m, -1e-3);
    m.cycle(1);
  });
  CHECK(contains(dt, "timestep"));
  CHECK(contains(dt, "-0.001"));
  const std::string threads = error_of([&] { m.set_threads(0); });
  CHECK(contains(threads, "threads"));
}

TEST_CASE("an unstable run stops with the ball, the step and the time step") {
  Model m;
  m.add_ball(ball_at(Vec3(0, 0, 0), 0.01));
  m.add_ball(ball_at(Vec3(0.0199, 0, 0), 0.01));
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 1e9}});
  fixed_dt(m, 1e-3);  // far above the critical step sqrt(m/k) ~ 3e-6 s
  bool thrown = false;
  try {
    m.cycle(100);
  } catch (const InstabilityError& e) {
    thrown = true;
    CHECK(e.ball == 1);
    CHECK(e.step == 1);
    CHECK(e.dt == 1e-3);
    const std::string msg = e.what();
    CHECK(contains(msg, "ball 1"));
    CHECK(contains(msg, "step 1"));
    CHECK(contains(msg, "time step 0.001"));
  }
  CHECK(thrown);
}
