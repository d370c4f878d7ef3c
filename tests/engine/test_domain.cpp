// The model domain: a ball that leaves it is deleted at the step it leaves (or stops the
// run), and the domain survives a checkpoint. Also the force servo and ranges, small
// engine pieces the Lua layer drives.
#include <doctest/doctest.h>

#include <filesystem>

#include "core/range.hpp"
#include "core/wall_generators.hpp"
#include "io/checkpoint.hpp"
#include "motion/servo.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

TEST_CASE("a ball leaving the domain is deleted at the step its centre crosses the boundary") {
  Model m;
  fixed_dt(m, 1e-3);
  m.domain.active = true;
  m.domain.lo = Vec3(-1, -1, -1);
  m.domain.hi = Vec3(1.005, 1, 1);
  const BallId a = m.add_ball(ball_at(Vec3(0, 0, 0), 0.1, 2000, Vec3(10, 0, 0)));
  const BallId b = m.add_ball(ball_at(Vec3(0, 0.5, 0), 0.1));
  // x = 10 t: inside after step 100 (x = 1.0), outside after step 101 (x = 1.01)
  m.cycle(100);
  CHECK(m.balls.exists(a));
  m.cycle(1);
  CHECK_FALSE(m.balls.exists(a));
  CHECK(m.balls.exists(b));
  CHECK(m.balls.size() == 1);
}

TEST_CASE("the stop condition ends the run with the ball, the step and its position") {
  Model m;
  fixed_dt(m, 1e-3);
  m.domain = Domain{true, Vec3(-1, -1, -1), Vec3(1, 1, 1), Domain::Stop};
  m.add_ball(ball_at(Vec3(0, 0, 0), 0.1, 2000, Vec3(0, 0, -20.5)));
  const std::string msg = error_of([&] { m.cycle(100); });
  CHECK(msg.find("ball 1 left the domain at step 49") != std::string::npos);
  CHECK(m.step() == 48);  // z = -1.0045 after step 49, -0.984 after step 48
}

TEST_CASE("the domain goes into checkpoints") {
  Model m;
  m.domain = Domain{true, Vec3(-1, -2, -3), Vec3(1, 2, 3), Domain::Stop};
  m.add_ball(ball_at(Vec3(0, 0, 0), 0.1));
  const auto path = (std::filesystem::temp_directory_path() / "talus_domain_ck.h5").string();
  save_checkpoint(m, path);
  Model r;
  restore_checkpoint(r, path);
  CHECK(r.domain.active);
  CHECK(r.domain.lo == Vec3(-1, -2, -3));
  CHECK(r.domain.hi == Vec3(1, 2, 3));
  CHECK(r.domain.condition == Domain::Stop);
  std::filesystem::remove(path);
}

TEST_CASE("the force servo holds a platen at the target load on an elastic ball") {
  // A ball of radius R resting on a floor, a platen pressing down on it; both contacts
  // linear with kn, so at equilibrium the platen has moved F/kn per contact.
  Model m;
  const double kn = 1e6, F = 100, R = 0.01;
  m.assignment.set_default(ContactType::BallFacet, "linear", {{"kn", kn}, {"ks", kn}});
  m.add_wall(make_plane("floor", Vec3(0, 0, 0), Vec3(0, 0, 1), 0.1));
  Wall top = make_plane("top", Vec3(0, 0, 2 * R), Vec3(0, 0, -1), 0.1);
  top.controller = make_force_servo({-Vec3::UnitZ(), F, 1e-4, 0.1});
  const WallId t = m.add_wall(std::move(top));
  BallSpec b = ball_at(Vec3(0, 0, R), R, 2650);
  b.damp = 0.7;
  m.add_ball(b);
  m.cycle(20000);
  CHECK(m.wall(t).force.z() == doctest::Approx(F).epsilon(1e-3).scale(0));
  CHECK(m.wall(t).disp.z() == doctest::Approx(-2 * F / kn).epsilon(1e-3).scale(0));
  CHECK(error_of([&] { make_force_servo({Vec3::Zero(), F, 1, 1}); }).find("axis is zero") != std::string::npos);
}

TEST_CASE("ranges select balls by geometry, group and their combinations") {
  Model m;
  for (int i = 0; i < 10; ++i) m.add_ball(ball_at(Vec3(i, 0, 0), 0.1));
  m.set_ball_group(3, "g");
  m.set_ball_group(4, "g");
  const Range box = Range::box(Vec3(-0.5, -1, -1), Vec3(4.5, 1, 1));     // x = 0..4
  const Range sph = Range::sphere(Vec3(6, 0, 0), 1.0);                   // x = 5, 6, 7
  const Range half = Range::halfspace(Vec3(7.5, 0, 0), Vec3(1, 0, 0));   // x = 8, 9
  const Range cyl = Range::cylinder(Vec3(1, 0, 0), Vec3(2, 0, 0), 0.1);  // x = 1, 2
  CHECK(box.slots(m.balls).size() == 5);
  CHECK(sph.slots(m.balls).size() == 3);
  CHECK(half.slots(m.balls).size() == 2);
  CHECK(cyl.slots(m.balls).size() == 2);
  CHECK(Range::unite({box, sph, half}).slots(m.balls).size() == 10);
  CHECK(Range::intersect({box, Range::complement(cyl)}).slots(m.balls).size() == 3);
  CHECK(Range::group(GroupMask{1} << *m.group_names.find("g")).slots(m.balls).size() == 2);
  const Range odd = Range::predicate([](const Balls& b, std::uint32_t s) { return int(b.pos[s].x()) % 2 == 1; });
  CHECK(Range::intersect({box, odd}).slots(m.balls).size() == 2);
  CHECK(error_of([] { Range::box(Vec3(1, 0, 0), Vec3(0, 1, 1)); }).find("below lo") != std::string::npos);
}
