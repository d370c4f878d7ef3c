// Periodic domains: contacts through a periodic face act as between the nearest images,
// a ball leaving through one face comes back through the other with its contacts, and
// measurements take the image nearest the region's centre (the whole cell's box gives
// the cell's stress).
#include <doctest/doctest.h>

#include <filesystem>

#include "core/clump.hpp"
#include "core/wall_generators.hpp"
#include "io/checkpoint.hpp"
#include "measure/measurement.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

namespace {
Domain periodic_cube(double L) {
  Domain d;
  d.active = true;
  d.lo = Vec3::Zero();
  d.hi = Vec3::Constant(L);
  d.periodic = {true, true, true};
  return d;
}
}  // namespace

TEST_CASE("a contact through a periodic face has the force of the same pair inside the cell") {
  auto force_on_first = [](const Vec3& p1, const Vec3& p2) {
    Model m;
    m.domain = periodic_cube(1.0);
    m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 1e5}, {"ks", 1e5}});
    m.add_ball(ball_at(p1, 0.05));
    m.add_ball(ball_at(p2, 0.05));
    m.update_forces();
    REQUIRE(m.contact_count() == 1);
    return std::pair(m.balls.force[0], m.balls.force[1]);
  };
  // 0.09 apart through the face x = 0 (x = 1), and the same pair in the middle
  const auto [f1, f2] = force_on_first(Vec3(0.05, 0.5, 0.5), Vec3(0.96, 0.52, 0.5));
  const auto [g1, g2] = force_on_first(Vec3(0.55, 0.5, 0.5), Vec3(0.46, 0.52, 0.5));
  CHECK((f1 - g1).norm() <= 1e-9 * g1.norm());
  CHECK((f1 + f2).norm() <= 1e-12 * f1.norm());
  CHECK(f1.x() > 0);  // pushed away from its neighbour's image at x = -0.04
  CHECK(g1.norm() == doctest::Approx(1e5 * (0.1 - std::sqrt(0.09 * 0.09 + 0.02 * 0.02))).epsilon(1e-9));
}

TEST_CASE("a pair crossing a periodic face comes back in at the other and keeps its contact") {
  Model m;
  m.domain = periodic_cube(1.0);
  fixed_dt(m, 1e-3);
  // a contact made within 0.1 of touching, carrying no force: the pair moves rigidly
  m.assignment.add_rule(m.assignment.make_rule("near", -1, 0, 0, "linear", {{"kn", 1e5}}, 0.1));
  m.rules_changed();
  const Vec3 v(3, 0.5, 0);
  const BallId a = m.add_ball(ball_at(Vec3(0.80, 0.5, 0.5), 0.05, 2000, v));
  const BallId b = m.add_ball(ball_at(Vec3(0.90, 0.5, 0.5), 0.04, 2000, v));
  m.update_forces();
  REQUIRE(m.contact_count() == 1);
  bool kept = true, wrapped = false;
  for (int i = 0; i < 200; ++i) {  // 0.6 m along x: both go through x = 1
    m.cycle(1);
    kept = kept && m.contact_count() == 1;
    const Vec3& xa = m.balls.pos[m.balls.slot(a)];
    const Vec3& xb = m.balls.pos[m.balls.slot(b)];
    CHECK((xa.array() >= 0).all());
    CHECK((xa.array() < 1).all());
    wrapped = wrapped || xb.x() < xa.x();
  }
  CHECK(kept);
  CHECK(wrapped);
  const Vec3 xa = m.balls.pos[m.balls.slot(a)], xb = m.balls.pos[m.balls.slot(b)];
  CHECK(xa.x() == doctest::Approx(0.80 + 0.6 - 1).epsilon(1e-9));
  CHECK(xb.x() == doctest::Approx(0.90 + 0.6 - 1).epsilon(1e-9));
  CHECK(m.balls.disp[m.balls.slot(a)].x() == doctest::Approx(0.6).epsilon(1e-9));  // the real travel
  CHECK(m.balls.force[m.balls.slot(a)].norm() == 0);
}

TEST_CASE("a periodic simple-cubic lattice: six contacts a ball, no net force, the cell stress kn delta / a^2") {
  const int N = 4;
  const double a = 0.1, r = 0.051, kn = 1e5, delta = 2 * r - a;
  Model m;
  m.domain = periodic_cube(N * a);
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", kn}, {"ks", kn}});
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      for (int k = 0; k < N; ++k) m.add_ball(ball_at(Vec3(i + 0.5, j + 0.5, k + 0.5) * a, r));
  m.update_forces();
  CHECK(m.contact_count() == std::size_t(3 * N * N * N));
  for (std::uint32_t s = 0; s < m.balls.size(); ++s) {
    CHECK(m.contacts_of_ball(m.balls.id[s]).size() == 6);
    CHECK(m.balls.force[s].norm() <= 1e-9 * kn * delta);
  }
  const Measurement cell = measure(m, Region::box(m.domain.lo, m.domain.hi));
  CHECK(cell.balls == std::size_t(N * N * N));
  CHECK(cell.contacts == std::size_t(3 * N * N * N));
  const double sigma = kn * delta / (a * a);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) CHECK(std::abs(cell.stress(i, j) - (i == j ? -sigma : 0.0)) <= 1e-9 * sigma);
  // A sphere centred on the cell's corner holds the eight balls around it, through the
  // faces, and reads what the same sphere centred inside the cell reads.
  const Measurement corner = measure(m, Region::sphere(Vec3::Zero(), 0.12));
  const Measurement inner = measure(m, Region::sphere(Vec3::Constant(2 * a), 0.12));
  CHECK(corner.balls == 8);
  CHECK(inner.balls == 8);
  CHECK(corner.contacts == inner.contacts);
  CHECK(corner.porosity == doctest::Approx(inner.porosity).epsilon(1e-12));
  CHECK((corner.stress - inner.stress).norm() <= 1e-9 * inner.stress.norm());
}

TEST_CASE("a periodic cell shorter than three detection cells is refused with the sizes") {
  Model m;
  m.domain = periodic_cube(1.0);
  m.domain.periodic = {false, true, false};
  m.add_ball(ball_at(Vec3(0.5, 0.5, 0.5), 0.2));
  m.add_ball(ball_at(Vec3(0.5, 0.1, 0.5), 0.2));
  const std::string msg = error_of([&] { m.update_forces(); });
  CHECK(contains(msg, "periodic domain: its length along y (1 m) must be at least 3 times"));
}

TEST_CASE("the periodic axes go into checkpoints") {
  Model m;
  m.domain = periodic_cube(2.0);
  m.domain.periodic = {true, false, true};
  m.domain.condition = Domain::Stop;
  m.add_ball(ball_at(Vec3(1, 1, 1), 0.1));
  TempDir dir("periodic_ck");
  save_checkpoint(m, dir.file("p.h5"));
  Model r;
  restore_checkpoint(r, dir.file("p.h5"));
  CHECK(r.domain.periodic == std::array<bool, 3>{true, false, true});
  CHECK(r.domain.condition == Domain::Stop);
  CHECK(r.domain.cell().length == Vec3(2, 0, 2));
}

TEST_CASE("a periodic gas: the same bits on 1 and 2 threads, momentum kept, balls through the faces") {
  struct Run {
    std::vector<Vec3> pos, vel;
    Vec3 momentum0, momentum;
    std::size_t crossed = 0, most_contacts = 0;
  };
  auto run = [](int threads) {
    Model m(7);
    m.set_threads(threads);
    m.reorder_every = 2;  // storage reordered often, to show it changes nothing
    const double L = 0.01;
    m.domain = periodic_cube(L);
    m.assignment.set_default(ContactType::BallBall, "linear",
                             {{"kn", 1e4}, {"ks", 1e4}, {"fric", 0.5}});
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 6; ++k)
          m.add_ball(ball_at(Vec3(i + 0.5, j + 0.5, k + 0.5) * (L / 6), 0.5e-3 + 0.3e-3 * u(m.rng), 2000,
                             Vec3(u(m.rng) - 0.5, u(m.rng) - 0.5, u(m.rng) - 0.5) * 0.2));
    auto momentum = [&] {
      Vec3 p = Vec3::Zero();
      for (std::uint32_t s = 0; s < m.balls.size(); ++s) p += m.balls.mass(s) * m.balls.vel[s];
      return p;
    };
    Run r;
    r.momentum0 = momentum();
    const std::vector<Vec3> start = m.balls.pos;  // ids 1.. in slot order before any step
    m.add_hook(Model::HookPoint::AfterForces,
               [&](Model& x) { r.most_contacts = std::max(r.most_contacts, x.contact_count()); });
    m.cycle(3000);
    REQUIRE(m.rebuild_count() > 4);
    // by id, so storage order does not matter
    for (BallId id = 1; id <= m.balls.size(); ++id) {
      const std::uint32_t s = m.balls.slot(id);
      r.pos.push_back(m.balls.pos[s]);
      r.vel.push_back(m.balls.vel[s]);
      // went through a face: where it is differs from where it started plus its travel
      if ((m.balls.pos[s] - (start[id - 1] + m.balls.disp[s])).norm() > L / 2) ++r.crossed;
      CHECK(m.domain.contains(m.balls.pos[s]));
      CHECK(((m.balls.pos[s].array() >= 0) && (m.balls.pos[s].array() < L)).all());
    }
    r.momentum = momentum();
    return r;
  };
  const Run a = run(1), b = run(2);
  CHECK(a.pos == b.pos);
  CHECK(a.vel == b.vel);
  CHECK(a.most_contacts == b.most_contacts);
  CHECK(a.most_contacts > 0);
  CHECK(a.crossed > 0);
  // no walls, no gravity, no damping: only pair forces, equal and opposite
  CHECK((a.momentum - a.momentum0).norm() <= 1e-12 * a.momentum0.norm() + 1e-15);
}

TEST_CASE("a clump going through a periodic face comes back whole") {
  Model m;
  m.domain = periodic_cube(10.0);
  fixed_dt(m, 1e-3);
  ClumpSpec s;
  s.pos = {Vec3(7, 5, 5), Vec3(8.5, 5, 5)};
  s.radius = {1, 0.7};
  s.vel = Vec3(5, 0, 0);
  s.spin = Vec3(0, 0, 2);
  s.grid = 32;
  m.add_clump(s);
  const Clump& c = m.clumps[0];
  auto pebble = [&](int i) { return m.balls.pos[m.balls.slot(c.pebbles[i])]; };
  const double d01 = (pebble(1) - pebble(0)).norm();
  bool wrapped = false;
  for (int i = 0; i < 1000; ++i) {  // 5 m along x: the centre goes through x = 10
    const double x = c.pos.x();
    m.cycle(1);
    wrapped = wrapped || c.pos.x() < x;
    CHECK((c.pos.array() >= 0).all());
    CHECK((c.pos.array() < 10).all());
    // the pebbles go with the centre, wherever it is put back
    CHECK((pebble(1) - pebble(0)).norm() == doctest::Approx(d01).epsilon(1e-12));
    CHECK((pebble(0) - c.pos).norm() < 2);
  }
  CHECK(wrapped);
  CHECK(m.contact_count() == 0);  // its own pebbles, through the face or not, do not touch
}

TEST_CASE("a ball rolling through a periodic face keeps its floor, which is not periodic") {
  Model m;
  m.domain = periodic_cube(1.0);
  m.domain.lo.z() = -1;
  m.domain.periodic = {true, true, false};
  fixed_dt(m, 1e-4);
  m.gravity = Vec3(0, 0, -9.81);
  // a floor of two triangles, their shared diagonal across the cell: a ball that comes
  // back in at x = 0 is over the other triangle than the one it left at x = 1
  m.add_wall(make_plane("floor", Vec3(0.5, 0.5, 0), Vec3(0, 0, 1), 2.0));
  m.assignment.set_default(ContactType::BallFacet, "linear", {{"kn", 1e5}, {"ks", 1e5}});
  const double r = 0.05, weight = 1000 * 4.0 / 3.0 * kPi * r * r * r * 9.81;
  BallSpec b = ball_at(Vec3(0.5, 0.2, r - weight / 1e5), r, 1000, Vec3(4, 0, 0));
  const BallId id = m.add_ball(b);
  bool touching = true, wrapped = false;
  double deepest = 0;
  for (int i = 0; i < 3000; ++i) {  // 1.2 m along x: through x = 1 once
    const double x = m.balls.pos[m.balls.slot(id)].x();
    m.cycle(1);
    wrapped = wrapped || m.balls.pos[m.balls.slot(id)].x() < x;
    touching = touching && m.contact_count() == 1;
    deepest = std::max(deepest, r - m.balls.pos[m.balls.slot(id)].z());
  }
  CHECK(wrapped);
  CHECK(touching);
  CHECK(deepest < 2 * weight / 1e5);  // resting overlap mg/kn, never sinking through
}

TEST_CASE("a measurement region wider than the periodic cell is refused") {
  Model m;
  m.domain = periodic_cube(1.0);
  m.add_ball(ball_at(Vec3(0.5, 0.5, 0.5), 0.1));
  CHECK(contains(error_of([&] { measure(m, Region::sphere(Vec3(0.5, 0.5, 0.5), 0.6)); }),
                 "measurement region: it spans 1.2 m along x, more than the periodic cell's length 1 m"));
  CHECK(measure(m, Region::box(Vec3::Zero(), Vec3::Constant(1))).balls == 1);  // the whole cell is fine
}
