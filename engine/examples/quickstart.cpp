// Quickstart (engine only, until the Lua `talus run scenarios/quickstart.lua` lands):
// settles about 10,000 balls of radii 0.8-1.2 mm into a facet box under gravity.
#include <chrono>
#include <cstdio>
#include <random>

#include "core/model.hpp"
#include "core/wall_generators.hpp"

int main(int argc, char** argv) {
  using namespace talus;
  (void)argc;
  (void)argv;
  Model m(1);
  m.gravity = Vec3(0, 0, -9.81);
  const double L = 0.05;
  for (auto& w : make_box("box", Vec3(0, 0, 0), Vec3(L, L, 2 * L))) m.add_wall(std::move(w));
  m.assignment.set_default(ContactType::BallBall, "linear",
                           {{"kn", 2e4}, {"ks", 2e4}, {"fric", 0.5}, {"dp_nratio", 0.2}});
  m.assignment.set_default(ContactType::BallFacet, "linear",
                           {{"kn", 4e4}, {"ks", 4e4}, {"fric", 0.5}, {"dp_nratio", 0.2}});
  std::uniform_real_distribution<double> u(0, 1);
  const int nx = 20, ny = 20, nz = 25;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        BallSpec b;
        b.radius = 0.8e-3 + 0.4e-3 * u(m.rng);
        b.pos = Vec3((i + 0.5 + 0.1 * (u(m.rng) - 0.5)) * L / nx,
                     (j + 0.5 + 0.1 * (u(m.rng) - 0.5)) * L / ny, (k + 0.5) * 2.5e-3);
        b.density = 2650;
        b.damp = 0.3;
        m.add_ball(b);
      }
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint64_t steps = 20000;
  m.cycle(steps);
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double floor_force = m.wall("box.zmin").force.z();
  double weight = 0;
  for (double mass : m.balls.mass) weight += mass * 9.81;
  std::printf("balls %zu  contacts %zu  time %.4f s  steps %llu  dt %.3g s\n", m.balls.size(),
              m.contact_count(), m.time(), (unsigned long long)m.step(), m.dt());
  std::printf("kinetic energy %.4g J  floor force %.4g N  weight %.4g N\n", m.kinetic_energy(),
              -floor_force, weight);
  std::printf("wall time %.2f s  %.3g ball-steps/s\n", secs, double(m.balls.size()) * steps / secs);
  return 0;
}
