// The linear model's options against hand calculations: deformability, incremental
// normal force, dashpot modes.
#include <doctest/doctest.h>

#include "core/wall_generators.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

namespace {
std::size_t field(const char* name) { return field_index(model_index("linear"), name); }
}  // namespace

TEST_CASE("deformability: kn = pi r^2 E*/L, ks = kn/kratio") {
  Model m;
  m.add_ball(ball_at(Vec3(0, 0, 0), 1.0));
  m.add_ball(ball_at(Vec3(1.49, 0, 0), 0.5));
  m.add_wall(make_plane("floor", Vec3(0, 0, -0.99), Vec3::UnitZ(), 4));
  m.assignment.set_default(ContactType::BallBall, "linear", {{"emod", 1e6}, {"kratio", 2.0}});
  m.assignment.set_default(ContactType::BallFacet, "linear", {{"emod", 1e6}, {"kratio", 2.0}});
  m.update_forces();
  const auto& g = m.group(model_index("linear"));
  REQUIRE(g.size() == 2);
  for (std::uint32_t i = 0; i < g.size(); ++i) {
    const bool facet = g.common[i].type == ContactType::BallFacet;
    const double r = facet ? 1.0 : 0.5, L = facet ? 1.0 : 1.5;
    const double kn = kPi * r * r * 1e6 / L;
    CHECK(g.get(i, field("kn"))[0] == doctest::Approx(kn).epsilon(1e-14).scale(0));
    CHECK(g.get(i, field("ks"))[0] == doctest::Approx(kn / 2).epsilon(1e-14).scale(0));
    CHECK(g.common[i].force.norm() == doctest::Approx(kn * 0.01).epsilon(1e-6).scale(0));
  }
}

TEST_CASE("incremental normal force starts from zero at creation") {
  Model m;
  const BallId a = m.add_ball(ball_at(Vec3(0, 0, 0), 1.0));
  const BallId b = m.add_ball(ball_at(Vec3(1.9, 0, 0), 1.0, 2000, Vec3(-1e-3, 0, 0)));
  m.balls.fix[m.balls.slot(a)] = kFixAll;
  m.balls.fix[m.balls.slot(b)] = kFixAll;
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 1e4}, {"lin_mode", 1.0}});
  fixed_dt(m, 1e-2);
  m.update_forces();
  CHECK(m.balls.force[0].norm() == 0.0);  // an existing overlap of 0.1 makes no force
  m.cycle(10);  // then pressed 1e-4 further
  CHECK(m.balls.force[m.balls.slot(b)].x() == doctest::Approx(1e4 * 1e-4).epsilon(1e-9).scale(0));
}

TEST_CASE("dashpot modes: the no-tension normal dashpot never pulls") {
  auto min_normal_force = [](double mode) {
    Model m;
    const BallId a = m.add_ball(ball_at(Vec3(0, 0, 0), 0.01, 2000, Vec3(1, 0, 0)));
    m.add_ball(ball_at(Vec3(0.0201, 0, 0), 0.01, 2000, Vec3(-1, 0, 0)));
    m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 1e5}, {"dp_nratio", 0.7}, {"dp_mode", mode}});
    fixed_dt(m, 1e-6);
    double fmin = 0;
    for (int i = 0; i < 3000; ++i) {
      m.cycle(1);
      fmin = std::min(fmin, -m.balls.force[m.balls.slot(a)].x());  // compression positive
    }
    return fmin;
  };
  CHECK(min_normal_force(0) < -1.0);  // full dashpot pulls as the balls part
  CHECK(min_normal_force(1) == 0.0);
  CHECK(min_normal_force(3) == 0.0);
}
