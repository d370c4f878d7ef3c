// Contact detection: the broad phase finds exactly the pairs a brute-force search finds,
// for sizes spread over a factor of 15; contacts keep their history across rebuilds; a
// positive creation gap creates contacts between near neighbours.
#include <doctest/doctest.h>

#include <random>
#include <set>

#include "core/wall_generators.hpp"
#include "detect/triangle.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

TEST_CASE("broad phase equals brute force for radii spread over a factor of 15") {
  // (again shifted so that the cells cover negative and positive coordinates, where
  // rows of cells wrap in the keys' bits)
  for (const Vec3& offset : {Vec3(0, 0, 0), Vec3(-6, -6, -6)}) {
    Model m(11);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 1500; ++i) {
      const double r = 0.1 * std::pow(15.0, u(m.rng));
      m.add_ball(ball_at(offset + Vec3(u(m.rng), u(m.rng), u(m.rng)) * 12.0, r));
    }
    m.skin = 0.05;
    m.update_forces();
    const double margin = m.effective_skin() + m.assignment.max_gap() + 2 * m.rebuild_reference().rounding();
    std::set<std::pair<BallId, BallId>> found, brute;
    const auto& bb = m.ball_pairs();
    for (std::size_t p = 0; p < bb.size(); ++p)
      found.insert({m.balls.id[bb.a[p]], m.balls.id[bb.b[p]]});
    CHECK(found.size() == bb.size());  // no duplicates
    const auto& B = m.balls;
    // at the reference positions: the balls' rounded to single-precision offsets from
    // the centre of their box, within 1e-6 of them here (6 from the centre)
    const RebuildReference& at = m.rebuild_reference();
    double rounding = 0;
    for (std::size_t i = 0; i < B.size(); ++i) rounding = std::max(rounding, (at[i] - B.pos[i]).norm());
    CHECK(rounding > 0);
    CHECK(rounding < 1e-6);
    for (std::size_t i = 0; i < B.size(); ++i)
      for (std::size_t j = i + 1; j < B.size(); ++j)
        if ((at[i] - at[j]).norm() <= B.radius[i] + B.radius[j] + margin)
          brute.insert({std::min(B.id[i], B.id[j]), std::max(B.id[i], B.id[j])});
    CHECK(found == brute);
    CHECK(brute.size() > 1000);
  }
}

TEST_CASE("ball-facet candidates equal brute force for a faceted cylinder and its end caps") {
  Model m(5);
  std::uniform_real_distribution<double> u(0, 1);
  CylinderSpec side;
  side.base = Vec3(0, 0, -1), side.radius = 2, side.height = 4, side.resolution = 24;
  m.add_wall(make_cylinder("side", side));
  m.add_wall(make_disk("bottom", Vec3(0, 0, -1), Vec3::UnitZ(), 2, 24));
  m.add_wall(make_disk("top", Vec3(0, 0, 3), -Vec3::UnitZ(), 2, 24));
  for (int i = 0; i < 1500; ++i) {
    const double r = 0.05 * std::pow(4.0, u(m.rng));
    m.add_ball(ball_at(Vec3(4.4 * u(m.rng) - 2.2, 4.4 * u(m.rng) - 2.2, 4.4 * u(m.rng) - 1.2), r));
  }
  m.skin = 0.05;
  m.update_forces();
  const double margin = m.effective_skin() + m.assignment.max_gap() + 2 * m.rebuild_reference().rounding();
  const RebuildReference& at = m.rebuild_reference();  // (where the lists were built)
  std::set<std::array<std::uint64_t, 3>> found, brute;
  const auto& bf = m.facet_pairs();
  for (std::size_t p = 0; p < bf.size(); ++p)
    found.insert({m.balls.id[bf.ball[p]], m.walls[bf.wall[p]].id, bf.facet[p]});
  CHECK(found.size() == bf.size());
  for (std::size_t s = 0; s < m.balls.size(); ++s)
    for (const Wall& w : m.walls)
      for (std::uint32_t f = 0; f < w.facet_count(); ++f) {
        const Vec3 p = closest_on_triangle(at[s], w.vertex(f, 0), w.vertex(f, 1), w.vertex(f, 2)).p;
        if ((p - at[s]).norm() <= m.balls.radius[s] + margin) brute.insert({m.balls.id[s], w.id, f});
      }
  CHECK(found == brute);
  CHECK(brute.size() > 500);
}

TEST_CASE("balls spread over a million radii: the rounded reference still finds every contact") {
  // The reference keeps positions as single-precision offsets from the balls' box centre:
  // a ball 1 km away makes them coarse (some 3e-5 m) beside a skin of 1e-6 m, and the
  // broad phase reaches that much further so that the touching pair is still a pair.
  Model m;
  m.add_ball(ball_at(Vec3(0.1, 0.2, 0.3), 1e-3));
  m.add_ball(ball_at(Vec3(0.1 + 2e-3 - 1e-7, 0.2, 0.3), 1e-3));
  m.add_ball(ball_at(Vec3(1000, 0, 0), 1e-3));
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 1e5}, {"ks", 1e5}});
  m.skin = 1e-6;
  m.update_forces();
  CHECK(m.rebuild_reference().rounding() > 10 * m.effective_skin());
  REQUIRE(m.contact_count() == 1);
  CHECK(m.balls.force[0].x() == doctest::Approx(-1e5 * 1e-7).epsilon(1e-6).scale(0));
  // (the reference is coarser than the skin: a rebuild each step, the pair kept while
  // the two push apart)
  const std::uint32_t rebuilds = m.rebuild_count();
  m.cycle(3);
  CHECK(m.rebuild_count() == rebuilds + 3);
  const auto& bb = m.ball_pairs();
  bool listed = false;
  for (std::size_t p = 0; p < bb.size(); ++p) listed = listed || (m.balls.id[bb.a[p]] == 1 && m.balls.id[bb.b[p]] == 2);
  CHECK(listed);
}

TEST_CASE("a positive creation gap creates contacts before the pieces touch") {
  Model m;
  m.add_ball(ball_at(Vec3(0, 0, 0), 1.0));
  m.add_ball(ball_at(Vec3(2.05, 0, 0), 1.0));
  m.add_ball(ball_at(Vec3(4.3, 0, 0), 1.0));
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 1.0}}, /*gap=*/0.1);
  m.update_forces();
  CHECK(m.contact_count() == 1);  // gaps 0.05 (within 0.1) and 0.25 (not)
  CHECK(m.balls.force[0].norm() == 0.0);  // no force until they touch
}

TEST_CASE("rules choose the model by contact type and groups") {
  Model m;
  const BallId a = m.add_ball(ball_at(Vec3(0, 0, 0), 1.0));
  const BallId b = m.add_ball(ball_at(Vec3(1.99, 0, 0), 1.0));
  const BallId c = m.add_ball(ball_at(Vec3(10, 0, 0), 1.0));
  const BallId d = m.add_ball(ball_at(Vec3(11.99, 0, 0), 1.0));
  m.set_ball_group(a, "rock");
  m.set_ball_group(b, "rock");
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 100.0}});
  m.assignment.add_rule(m.assignment.make_rule("rock", 0, m.group_names.mask("rock"),
                                               m.group_names.mask("rock"), "hertz",
                                               {{"hz_shear", 1e6}, {"hz_poiss", 0.25}}));
  m.rules_changed();
  m.update_forces();
  CHECK(m.group(model_index("hertz")).size() == 1);
  CHECK(m.group(model_index("linear")).size() == 1);
  CHECK(m.balls.force[m.balls.slot(c)].norm() == doctest::Approx(100.0 * 0.01).epsilon(1e-9).scale(0));
  (void)d;
}

TEST_CASE("contact state survives rebuilds and storage reordering") {
  // A ball pressed on another and sheared at constant speed: the shear force grows by
  // ks * v * dt every step until it slides, whatever the rebuilds do in between.
  Model m;
  m.reorder_every = 1;
  for (int i = 0; i < 50; ++i) m.add_ball(ball_at(Vec3(10 + 3 * i, 0, 0), 1.0));  // bystanders
  const BallId a = m.add_ball(ball_at(Vec3(0, 0, 0), 1.0));
  const BallId b = m.add_ball(ball_at(Vec3(0, 0, 1.99), 1.0, 2000, Vec3(1e-3, 0, 0)));
  m.balls.fix[m.balls.slot(a)] = kFixAll;
  m.balls.fix[m.balls.slot(b)] = kFixAll;
  for (std::size_t s = 0; s < m.balls.size(); ++s)
    if (m.balls.id[s] != a && m.balls.id[s] != b) m.balls.vel[s] = Vec3(0, 1e-3, 0);
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 1e5}, {"ks", 1e5}, {"fric", 10.0}});
  m.skin = 1e-5;
  fixed_dt(m, 1e-3);
  m.cycle(100);
  CHECK(m.rebuild_count() > 5);
  const auto refs = m.contacts_of_ball(b);
  REQUIRE(refs.size() == 1);
  const ContactCommon& c = m.group(refs[0].model).common[refs[0].index];
  const double shear = (c.force - c.force.dot(c.normal) * c.normal).norm();
  // 100 steps of motion (the force is computed after each), each adding ks v dt.
  CHECK(shear == doctest::Approx(1e5 * 1e-3 * 1e-3 * 100).epsilon(1e-6).scale(0));
}

TEST_CASE("removing rules re-matches existing contacts") {
  Model m;
  m.add_ball(ball_at(Vec3(0, 0, 0), 1.0));
  m.add_ball(ball_at(Vec3(2.05, 0, 0), 1.0));
  m.assignment.add_rule(m.assignment.make_rule("near", -1, 0, 0, "linear", {{"kn", 1.0}}, 0.1));
  m.rules_changed();
  m.update_forces();
  REQUIRE(m.contact_count() == 1);  // created within the rule's gap of 0.1
  m.assignment.clear_rules();
  m.rules_changed();
  fixed_dt(m, 1e-3);
  m.cycle(1);
  CHECK(m.contact_count() == 0);  // the default rule (gap 0) now decides: gap 0.05 ends it
}

TEST_CASE("a ball's contacts from its pair lists are exactly those a scan of every contact finds") {
  Model m(5);
  m.gravity = Vec3(0, 0, -9.81);
  const double L = 0.01;
  for (auto& w : make_box("box", Vec3(0, 0, 0), Vec3(L, L, 2 * L))) m.add_wall(std::move(w));
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 1e4}, {"ks", 1e4}, {"fric", 0.3}});
  m.assignment.set_default(ContactType::BallFacet, "rrlinear", {{"kn", 2e4}, {"ks", 2e4}, {"rr_fric", 0.1}});
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 8; ++k) {
        BallSpec b = ball_at(Vec3((i + 0.5) * L / 5, (j + 0.5) * L / 5, (k + 0.5) * L / 5), 0.7e-3 + 0.3e-3 * u(m.rng));
        b.damp = 0.7;
        m.add_ball(b);
      }
  SolveLimits settle;
  settle.mean_ratio = settle.max_ratio = 1e-3;
  settle.max_steps = 200000;
  REQUIRE(m.solve(settle).converged);
  auto scan = [&](BallId id) {
    std::vector<std::pair<int, std::uint32_t>> out;
    for (std::uint8_t g = 0; g < m.model_count(); ++g)
      for (std::uint32_t i = 0; i < m.group(g).size(); ++i) {
        const ContactCommon& c = m.group(g).common[i];
        if (c.id1 == id || (c.type == ContactType::BallBall && c.piece2 == id)) out.push_back({g, i});
      }
    return out;
  };
  auto listed = [&](BallId id) {
    std::vector<std::pair<int, std::uint32_t>> out;
    for (const ContactRef& r : m.contacts_of_ball(id)) out.push_back({r.model, r.index});
    return out;
  };
  auto all_agree = [&] {
    bool same = true;
    for (BallId id : m.balls.id) same = same && listed(id) == scan(id);
    return same;
  };
  std::size_t wall_contacts = 0;
  for (BallId id : m.balls.id)
    for (const ContactRef& r : m.contacts_of_ball(id))
      wall_contacts += m.group(r.model).common[r.index].type == ContactType::BallFacet;
  CHECK(wall_contacts > 20);
  CHECK(m.contact_count() > 150);
  CHECK(all_agree());
  // with a rebuild pending (a ball deleted), the lists are stale: the answer must not be
  m.delete_ball(m.balls.id[17]);
  CHECK(m.rebuild_pending());
  CHECK(all_agree());
}

