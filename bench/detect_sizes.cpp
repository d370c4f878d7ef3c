// Broad-phase cost per ball for a monodisperse packing and for packings whose radii
// spread over a factor of 10 and 30 (a fine PSD tail), at the same solid fraction.
// Usage: talus-bench-detect [BALLS]   (prints microseconds per ball per rebuild)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "core/model.hpp"

int main(int argc, char** argv) {
  using namespace talus;
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 200000;
  std::printf("%-28s %10s %12s %14s\n", "radii", "balls", "pairs/ball", "us/ball/rebuild");
  for (double spread : {1.0, 10.0, 30.0}) {
    Model m(1);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(0, 1);
    // Radii log-uniform in [1, spread] mm; box sized for a solid fraction of about 0.3.
    double volume = 0;
    std::vector<double> radii(n);
    for (auto& r : radii) r = 1e-3 * std::pow(spread, u(rng)), volume += sphere_volume(r);
    const double side = std::cbrt(volume / 0.3);
    for (double r : radii) {
      BallSpec b;
      b.radius = r;
      b.pos = Vec3(u(rng), u(rng), u(rng)) * side;
      m.add_ball(b);
    }
    m.skin = 1e-4;
    m.update_forces();  // first rebuild (untimed: allocations)
    const int reps = 5;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) {
      m.rules_changed();  // forces a rebuild
      m.update_forces();
    }
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    char label[64];
    std::snprintf(label, sizeof label, "1-%g mm (ratio %g)", spread, spread);
    std::printf("%-28s %10zu %12.2f %14.3f\n", label, n, double(m.ball_pairs().size()) / double(n),
                us / reps / double(n));
  }
  return 0;
}
