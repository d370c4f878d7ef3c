// Quickstart (engine only, until `talus run scenarios/quickstart.lua` replaces it):
// settles 10,000 balls of radii 0.8-1.2 mm into a box of facet walls under gravity and
// writes ParaView snapshots. Usage: talus-quickstart [OUT_DIR]
#include <chrono>
#include <cstdio>
#include <random>
#include <string>

#include "core/error.hpp"
#include "core/model.hpp"
#include "core/wall_generators.hpp"
#include "io/snapshot.hpp"

int main(int argc, char** argv) {
  using namespace talus;
  const std::string out = argc > 1 ? argv[1] : "out/quickstart";
  try {
    Model m(1);
    m.gravity = Vec3(0, 0, -9.81);
    const double L = 0.05;
    for (auto& w : make_box("box", Vec3(0, 0, 0), Vec3(L, L, 2 * L))) m.add_wall(std::move(w));
    const std::vector<NamedValue> props = {{"kn", 2e3}, {"ks", 2e3}, {"fric", 0.5}, {"dp_nratio", 0.2}};
    m.assignment.set_default(ContactType::BallBall, "linear", props);
    m.assignment.set_default(ContactType::BallFacet, "linear", props);
    // A loose lattice, jittered sideways so the balls do not simply stack in columns.
    std::uniform_real_distribution<double> u(0, 1);
    const int nx = 20, ny = 20, nz = 25;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          BallSpec b;
          b.radius = 0.8e-3 + 0.4e-3 * u(m.rng);
          b.pos = Vec3((i + 0.5 + 0.2 * (u(m.rng) - 0.5)) * L / nx,
                       (j + 0.5 + 0.2 * (u(m.rng) - 0.5)) * L / ny, (k + 0.5) * 2.45e-3);
          b.density = 2650;
          b.damp = 0.3;
          m.add_ball(b);
        }
    SnapshotWriter snaps(out, "quickstart");
    snaps.write(m);
    const auto t0 = std::chrono::steady_clock::now();
    SolveLimits lim;
    lim.mean_ratio = 1e-2;
    lim.max_ratio = 1.0;
    lim.max_steps = 2000;
    SolveResult r;
    std::uint64_t steps = 0;
    for (int chunk = 0; chunk < 20 && !r.converged; ++chunk) {
      r = m.solve(lim);
      steps += r.steps;
      snaps.write(m);
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double weight = 0, coordination = 0;
    for (double mass : m.balls.mass) weight += mass * 9.81;
    coordination = 2.0 * double(m.group(model_index("linear")).size()) / double(m.balls.size());
    std::printf("balls %zu  contacts %zu  mean coordination %.2f  (%s after %llu steps, mean ratio %.2g)\n",
                m.balls.size(), m.contact_count(), coordination, r.converged ? "settled" : "not settled",
                (unsigned long long)steps, r.mean_ratio);
    std::printf("model time %.4f s  kinetic energy %.3g J  floor force %.4g N  weight %.4g N\n",
                m.time(), m.kinetic_energy(), -m.wall("box.zmin").force.z(), weight);
    std::printf("wall-clock %.1f s on %d threads: %.3g ball-steps/s\n", secs, m.threads(),
                double(m.balls.size()) * double(steps) / secs);
    std::printf("snapshots: %s (%zu frames)\n", snaps.xdmf_path().c_str(), snaps.count());
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "quickstart: %s\n", e.what());
    return 1;
  }
}
