// Energy bookkeeping: what is stored plus what was dissipated equals what was put in.
#include <doctest/doctest.h>

#include "core/wall_generators.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

TEST_CASE("energy balance with gravity, dashpots, friction, damping and a moving wall") {
  Model m(5);
  m.energy_tracking = true;
  m.gravity = Vec3(0, 0, -9.81);
  m.add_wall(make_plane("floor", Vec3::Zero(), Vec3::UnitZ(), 1));
  const WallId pusher = m.add_wall(make_plane("pusher", Vec3(-0.05, 0, 0.05), Vec3::UnitX(), 0.2));
  m.wall(pusher).velocity = Vec3(0.05, 0, 0);
  m.assignment.set_default(ContactType::BallBall, "linear",
                           {{"kn", 1e4}, {"ks", 1e4}, {"fric", 0.3}, {"dp_nratio", 0.2}, {"dp_sratio", 0.1}});
  m.assignment.set_default(ContactType::BallFacet, "linear",
                           {{"kn", 2e4}, {"ks", 2e4}, {"fric", 0.4}, {"dp_nratio", 0.2}});
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 40; ++i) {
    BallSpec b = ball_at(Vec3(0.06 * (u(m.rng) - 0.5), 0.06 * (u(m.rng) - 0.5), 0.005 + 0.05 * u(m.rng)), 0.004);
    b.vel = Vec3(u(m.rng) - 0.5, u(m.rng) - 0.5, 0);
    b.spin = Vec3(u(m.rng) - 0.5, u(m.rng) - 0.5, u(m.rng) - 0.5) * 50;
    b.damp = 0.1;
    m.add_ball(b);
  }
  fixed_dt(m, 2e-6);
  m.update_forces();
  const double e0 = m.kinetic_energy() + m.strain_energy();
  m.cycle(100000);
  const Energy& e = m.energy();
  const double stored = m.kinetic_energy() + m.strain_energy();
  const double balance = stored - (e0 + e.body_work + e.boundary_work - e.local_damping - e.slip - e.dashpot);
  MESSAGE("stored " << stored << " body " << e.body_work << " boundary " << e.boundary_work << " damping "
                    << e.local_damping << " slip " << e.slip << " dashpot " << e.dashpot);
  CHECK(e.slip > 0);
  CHECK(e.dashpot > 0);
  CHECK(e.local_damping > 0);
  CHECK(e.boundary_work > 0);
  CHECK(std::abs(balance) < 1e-3 * (e0 + e.body_work + e.boundary_work));
}
