// Cycling: hooks at their steps, wall controllers every step, balls created and deleted
// during cycling with ids and contacts kept consistent, solve limits.
#include <doctest/doctest.h>

#include <random>

#include "core/wall_generators.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

TEST_CASE("hooks run every N steps, before and after the force computation") {
  Model m;
  m.add_ball(ball_at(Vec3::Zero(), 0.01));
  fixed_dt(m, 1e-3);
  std::vector<std::uint64_t> before, after;
  m.add_hook(Model::HookPoint::BeforeForces, [&](Model& x) { before.push_back(x.step()); }, 5);
  const int h = m.add_hook(Model::HookPoint::AfterForces, [&](Model& x) { after.push_back(x.step()); }, 7);
  m.cycle(30);
  CHECK(before == std::vector<std::uint64_t>{5, 10, 15, 20, 25, 30});
  CHECK(after == std::vector<std::uint64_t>{7, 14, 21, 28});
  m.remove_hook(h);
  m.cycle(14);
  CHECK(after.size() == 4);
}

TEST_CASE("a wall controller sets the velocity every step") {
  Model m;
  m.add_ball(ball_at(Vec3(0, 0, 1), 0.01));
  const WallId w = m.add_wall(make_plane("platen", Vec3::Zero(), Vec3::UnitZ(), 1));
  int calls = 0;
  m.wall(w).controller = [&](Wall& wall, double t, double dt) {
    ++calls;
    CHECK(dt == 1e-3);
    wall.velocity = Vec3(0, 0, t < 0.05 ? 1.0 : 0.0);  // moves for the first 50 steps
  };
  fixed_dt(m, 1e-3);
  m.cycle(100);
  CHECK(calls == 100);
  CHECK(m.wall(w).disp.z() == doctest::Approx(0.05).epsilon(1e-9).scale(0));
  CHECK(m.wall(w).vertices[0].z() == doctest::Approx(0.05).epsilon(1e-9).scale(0));
}

TEST_CASE("balls created and deleted during cycling keep ids and contacts consistent") {
  Model m(9);
  m.gravity = Vec3(0, 0, -9.81);
  for (auto& w : make_box("bin", Vec3(0, 0, 0), Vec3(0.02, 0.02, 0.1))) m.add_wall(std::move(w));
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 1e4}, {"ks", 1e4}, {"fric", 0.3}, {"dp_nratio", 0.3}});
  m.assignment.set_default(ContactType::BallFacet, "linear", {{"kn", 1e4}, {"ks", 1e4}, {"fric", 0.3}, {"dp_nratio", 0.3}});
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<BallId> emitted;
  // An emitter drops a ball every 300 steps; every 1000 steps the lowest ball is removed.
  m.add_hook(Model::HookPoint::BeforeForces, [&](Model& x) {
    BallSpec b = ball_at(Vec3(0.005 + 0.01 * u(x.rng), 0.005 + 0.01 * u(x.rng), 0.08), 1.5e-3);
    emitted.push_back(x.add_ball(b));
  }, 300);
  int removed = 0;
  m.add_hook(Model::HookPoint::AfterForces, [&](Model& x) {
    std::size_t low = 0;
    for (std::size_t s = 1; s < x.balls.size(); ++s)
      if (x.balls.pos[s].z() < x.balls.pos[low].z()) low = s;
    if (x.balls.size() > 3) x.delete_ball(x.balls.id[low]), ++removed;
  }, 1000);
  fixed_dt(m, 1e-5);
  m.cycle(60000);
  CHECK(emitted.size() == 200);
  CHECK(m.balls.size() == emitted.size() - std::size_t(removed));
  // Every surviving id still finds its ball; every contact joins live pieces that overlap.
  std::size_t alive = 0;
  for (BallId id : emitted) alive += m.balls.exists(id);
  CHECK(alive == m.balls.size());
  // (and `near`: the pairs within 1 % of touching, below)
  std::size_t overlapping = 0, near = 0;
  for (std::size_t i = 0; i < m.balls.size(); ++i)
    for (std::size_t j = i + 1; j < m.balls.size(); ++j) {
      const double dist = (m.balls.pos[i] - m.balls.pos[j]).norm(), touch = m.balls.radius[i] + m.balls.radius[j];
      overlapping += dist <= touch;
      near += dist <= 1.01 * touch;
    }
  const auto& g = m.group(model_index("linear"));
  std::size_t bb = 0;
  for (const auto& c : g.common) {
    CHECK(m.balls.exists(c.id1));
    if (c.type == ContactType::BallBall) {
      ++bb;
      CHECK(m.balls.exists(c.piece2));
    }
  }
  CHECK(bb == overlapping);
  // A real pile, not an empty test: most balls rest on others (86 pairs within 1 % of
  // touching, of 141 balls). Fewer overlap at any one step (6 to over 10 as rounding moves
  // the chattering pile), so those are not what this counts.
  CHECK(near > 40);
}

TEST_CASE("solve stops at its step cap when not converged") {
  Model m;
  m.add_ball(ball_at(Vec3::Zero(), 0.01));
  m.gravity = Vec3(0, 0, -9.81);  // falling forever: never in equilibrium
  fixed_dt(m, 1e-4);
  SolveLimits lim;
  lim.max_steps = 250;
  const SolveResult r = m.solve(lim);
  CHECK_FALSE(r.converged);
  CHECK(r.steps == 250);
  CHECK(m.step() == 250);
  CHECK(r.mean_ratio == doctest::Approx(1.0).scale(0));
}

// The ratios' loads: each ball's contact force magnitudes summed (plus its weight), from
// the contacts themselves; the gather no longer keeps them per ball.
TEST_CASE("the unbalanced-force ratios divide by each ball's contact force magnitudes and weight") {
  Model m(4);
  m.gravity = Vec3(0, 0, -9.81);
  for (auto& w : make_box("bin", Vec3(0, 0, 0), Vec3(0.012, 0.012, 0.04))) m.add_wall(std::move(w));
  m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 1e4}, {"ks", 1e4}, {"fric", 0.3}, {"dp_nratio", 0.3}});
  m.assignment.set_default(ContactType::BallFacet, "linear", {{"kn", 1e4}, {"ks", 1e4}, {"fric", 0.3}, {"dp_nratio", 0.3}});
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 6; ++k)
        m.add_ball(ball_at(Vec3(0.002 + 0.004 * i + 1e-4 * k, 0.002 + 0.004 * j, 0.002 + 0.0041 * k), 1.8e-3));
  fixed_dt(m, 1e-5);
  m.cycle(4000);
  auto expected = [&] {
    std::vector<double> load(m.balls.size(), 0.0);
    std::size_t bb = 0;
    const auto& g = m.group(model_index("linear"));
    for (const auto& c : g.common) {
      load[m.balls.slot(c.id1)] += c.force.norm();
      if (c.type == ContactType::BallBall) load[m.balls.slot(c.piece2)] += c.force.norm(), ++bb;
    }
    double su = 0, sl = 0, mx = 0;
    for (std::size_t s = 0; s < m.balls.size(); ++s) {
      const double u = (m.balls.force[s] + m.balls.mass(s) * m.gravity).norm();
      const double l = load[s] + m.balls.mass(s) * m.gravity.norm();
      su += u, sl += l, mx = std::max(mx, u / l);
    }
    CHECK(bb > 20);  // a pile, its balls touching
    return std::pair<double, double>{su / sl, mx};
  };
  auto [mean, max] = expected();
  CHECK(m.unbalanced_ratios().first == doctest::Approx(mean).epsilon(1e-12));
  CHECK(m.unbalanced_ratios().second == doctest::Approx(max).epsilon(1e-12));
  CHECK(mean < 0.5);  // settling: far below a free fall's 1
  // A deleted ball's contacts go with it: the ratios follow at once, before any step.
  m.delete_ball(m.balls.id[7]);
  std::tie(mean, max) = expected();
  CHECK(m.unbalanced_ratios().first == doctest::Approx(mean).epsilon(1e-12));
  CHECK(m.unbalanced_ratios().second == doctest::Approx(max).epsilon(1e-12));
}
