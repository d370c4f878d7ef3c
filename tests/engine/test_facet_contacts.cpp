// Ball-facet contacts: a ball touching a face, a shared edge or a shared vertex of a
// closed box gets exactly one contact with the right force; a ball in an inside corner
// touches all three faces; a ball rolling across facet edges keeps its shear history.
#include <doctest/doctest.h>

#include "core/wall_generators.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

namespace {
constexpr double kR = 0.1, kKn = 1e6, kDelta = 1e-3;

// A ball whose centre is at `dir` (unit) * (R - delta) from `feature` on the box surface.
Model& setup(Model& m, const Vec3& feature, const Vec3& dir) {
  auto walls = make_box("box", Vec3(-1, -1, -1), Vec3(1, 1, 1), /*one_wall=*/true);
  REQUIRE(walls.size() == 1);
  m.add_wall(std::move(walls[0]));
  m.assignment.set_default(ContactType::BallFacet, "linear", {{"kn", kKn}});
  m.add_ball(ball_at(feature + (kR - kDelta) * dir.normalized(), kR));
  m.update_forces();
  return m;
}
}  // namespace

TEST_CASE("a ball on a face, an edge or a vertex of a box gets one contact") {
  struct Place {
    const char* name;
    Vec3 feature, dir;
  };
  const Place places[] = {
      {"face centre (on the diagonal of its two facets)", Vec3(0, 0, 1), Vec3(0, 0, 1)},
      {"face, off the diagonal", Vec3(0.3, -0.2, 1), Vec3(0, 0, 1)},
      {"edge", Vec3(0.2, 1, 1), Vec3(0, 1, 1)},
      {"edge, off the bisector", Vec3(-0.4, 1, 1), Vec3(0, 1, 2)},
      {"vertex", Vec3(1, 1, 1), Vec3(1, 1, 1)},
      {"vertex, off the diagonal", Vec3(1, -1, 1), Vec3(2, -1, 1.5)},
  };
  for (const Place& p : places) {
    CAPTURE(p.name);
    Model m;
    setup(m, p.feature, p.dir);
    CHECK(m.contact_count() == 1);
    const Vec3 f = m.balls.force[0];
    CHECK(f.norm() == doctest::Approx(kKn * kDelta).epsilon(1e-9).scale(0));
    CHECK(f.normalized().dot(p.dir.normalized()) == doctest::Approx(1.0).epsilon(1e-12).scale(0));
    CHECK((m.walls[0].force + f).norm() < 1e-9 * f.norm());
  }
}

TEST_CASE("a ball in an inside corner of a box touches three faces") {
  Model m;
  auto walls = make_box("box", Vec3(-1, -1, -1), Vec3(1, 1, 1), true);
  m.add_wall(std::move(walls[0]));
  m.assignment.set_default(ContactType::BallFacet, "linear", {{"kn", kKn}});
  m.add_ball(ball_at(Vec3(-1, -1, -1) + Vec3::Constant(kR - kDelta), kR));
  m.update_forces();
  CHECK(m.contact_count() == 3);
  for (int k = 0; k < 3; ++k) CHECK(m.balls.force[0][k] == doctest::Approx(kKn * kDelta).epsilon(1e-9).scale(0));
}

TEST_CASE("a sliding ball keeps its contact and shear force across facet edges") {
  Model m;
  // A floor of two triangles; the ball slides across the diagonal at a fixed velocity.
  m.add_wall(make_plane("floor", Vec3::Zero(), Vec3::UnitZ(), 2.0));
  m.assignment.set_default(ContactType::BallFacet, "linear", {{"kn", kKn}, {"ks", kKn}, {"fric", 0.5}});
  const BallId id = m.add_ball(ball_at(Vec3(-0.3, -0.2, kR - kDelta), kR, 2000, Vec3(1, 0.5, 0)));
  m.balls.fix[0] = kFixAll;
  int created = 0, deleted = 0;
  m.on_contact_events = [&](Model&, const std::vector<ContactEvent>& ev) {
    for (const auto& e : ev) created += e.kind == ContactEvent::Created, deleted += e.kind == ContactEvent::Deleted;
  };
  fixed_dt(m, 1e-4);
  double shear_before = 0;
  std::uint64_t facet_before = 0, facet_after = 0;
  for (int i = 0; i < 6000; ++i) {
    m.cycle(1);
    REQUIRE(m.contact_count() == 1);
    const auto refs = m.contacts_of_ball(id);
    const auto& c = m.group(refs[0].model).common[refs[0].index];
    if (i == 100) shear_before = (c.force - c.force.dot(Vec3::UnitZ()) * Vec3::UnitZ()).norm(), facet_before = c.piece2;
    facet_after = c.piece2;
  }
  const auto refs = m.contacts_of_ball(id);
  const auto& c = m.group(refs[0].model).common[refs[0].index];
  const double shear_after = (c.force - c.force.dot(Vec3::UnitZ()) * Vec3::UnitZ()).norm();
  CHECK(facet_before != facet_after);  // it did cross onto the other facet
  CHECK(shear_before == doctest::Approx(0.5 * kKn * kDelta).epsilon(1e-9).scale(0));  // sliding
  CHECK(shear_after == doctest::Approx(shear_before).epsilon(1e-9).scale(0));
  CHECK(created == 1);  // once, at the start; moving to the next facet is not a new contact
  CHECK(deleted == 0);
}
