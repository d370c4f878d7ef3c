// Bit-identical results for 1 and 2 threads, storage reordering included.
#include <doctest/doctest.h>

#include <random>

#include "core/wall_generators.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

namespace {

struct Snapshot {
  std::vector<BallId> id;
  std::vector<Vec3> pos, vel, spin, force;
  std::vector<Vec3> wall_force;
  double time;
  std::size_t most_contacts;  // during the run
};

Snapshot settle(int threads, bool fire = false, bool energy = false, double fire_dt = 1) {
  Model m(3);
  m.set_threads(threads);
  m.energy_tracking = energy;
  m.gravity = Vec3(0, 0, -9.81);
  m.reorder_every = 2;  // reorder storage often, to show it changes nothing
  const double L = 0.01;
  for (auto& w : make_box("box", Vec3(0, 0, 0), Vec3(L, L, 3 * L))) m.add_wall(std::move(w));
  m.assignment.set_default(ContactType::BallBall, "linear",
                           {{"kn", 1e4}, {"ks", 1e4}, {"fric", 0.5}, {"dp_nratio", 0.1}});
  m.assignment.set_default(ContactType::BallFacet, "rrlinear",
                           {{"kn", 2e4}, {"ks", 2e4}, {"fric", 0.3}, {"rr_fric", 0.1}});
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 12; ++k) {
        BallSpec b = ball_at(Vec3((i + 0.5) * L / 6, (j + 0.5) * L / 6, (k + 0.5) * L / 6),
                             0.3e-3 + 0.4e-3 * u(m.rng));
        b.vel = Vec3(u(m.rng) - 0.5, u(m.rng) - 0.5, 0) * 0.1;
        b.damp = 0.1;
        m.add_ball(b);
      }
  m.wall("box.xmax").velocity = Vec3(-0.01, 0, 0);
  std::size_t most = 0;
  m.add_hook(Model::HookPoint::AfterForces, [&](Model& x) { most = std::max(most, x.contact_count()); });
  if (fire) {
    SolveLimits lim;
    lim.fire = true;
    lim.fire_dt_max = fire_dt;
    lim.max_steps = 3000;
    lim.mean_ratio = lim.max_ratio = 1e-12;  // run all the steps
    m.solve(lim);
  } else {
    m.cycle(3000);
  }
  REQUIRE(m.rebuild_count() > 4);
  Snapshot s;
  // Compare by id: storage order may differ only if reordering were nondeterministic.
  s.id = m.balls.id;
  s.pos = m.balls.pos;
  s.vel = m.balls.vel;
  s.spin = m.balls.spin;
  s.force = m.balls.force;
  for (const auto& w : m.walls) s.wall_force.push_back(w.force);
  s.time = m.time();
  s.most_contacts = most;
  return s;
}

bool same_state(const Snapshot& a, const Snapshot& b) {
  bool same = a.id == b.id && a.time == b.time && a.wall_force == b.wall_force;
  for (std::size_t s = 0; same && s < a.id.size(); ++s)
    same = a.pos[s] == b.pos[s] && a.vel[s] == b.vel[s] && a.spin[s] == b.spin[s] && a.force[s] == b.force[s];
  return same;
}

}  // namespace

TEST_CASE("1 and 2 threads give bit-identical results") {
  for (const double fire_dt : {0.0, 1.0, 2.0}) {
  const bool fire = fire_dt > 0;
  CAPTURE(fire_dt);
  const Snapshot a = settle(1, fire, false, std::max(1.0, fire_dt)), b = settle(2, fire, false, std::max(1.0, fire_dt));
  REQUIRE(a.id == b.id);
  CHECK(a.time == b.time);
  bool same = true;
  for (std::size_t s = 0; s < a.id.size(); ++s)
    same = same && a.pos[s] == b.pos[s] && a.vel[s] == b.vel[s] && a.spin[s] == b.spin[s] &&
           a.force[s] == b.force[s];
  CHECK(same);
  CHECK(a.wall_force == b.wall_force);
  // The packing did something: balls touched during the run (the last step may catch
  // them all in flight).
  CHECK(a.most_contacts == b.most_contacts);
  CHECK(a.most_contacts > 0);
}
}

TEST_CASE("energy tracking changes no result") {
  // The contact loop is compiled twice, with and without keeping the energy increments:
  // both must move the balls identically.
  CHECK(same_state(settle(2, false, true), settle(2, false, false)));
}
