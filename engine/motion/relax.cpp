// FIRE, the fast inertial relaxation engine (Bitzek, Koskinen, Gähler, Moseler and
// Gumbsch, Phys. Rev. Lett. 97, 170201, 2006), for solves that only want the static
// state: after each step the velocities are turned towards the forces while the power
// P = sum F.v stays positive, and stopped when it turns negative. Near jamming (grain
// scaling to a small material pressure) it reaches equilibrium in far fewer steps than
// local damping. The time step stays the automatic one; only the mixing adapts.
#include "core/det_sum.hpp"
#include "core/model.hpp"

namespace talus {

namespace {
constexpr double kMixStart = 0.1, kMixShrink = 0.99;
constexpr std::uint32_t kDownhillSteps = 5;  // steps of positive power before mixing less
}  // namespace

void Model::fire_adjust() {
  const std::size_t n = balls.size();
  auto moving = [&](std::size_t s) { return !(balls.flags[s] & kGhost) && balls.clump[s] < 0; };
  auto net_force = [&](std::size_t s) { return Vec3(balls.force[s] + balls.applied_force[s] + balls.mass[s] * gravity); };
  auto net_moment = [&](std::size_t s) { return Vec3(balls.moment[s] + balls.applied_moment[s]); };
  const double power = det_sum<double>(n, [&](std::size_t s) {
    return moving(s) ? net_force(s).dot(balls.vel[s]) + net_moment(s).dot(balls.spin[s]) : 0.0;
  });
  if (power <= 0) {
    // uphill: stop everything and start mixing afresh
#pragma omp parallel for schedule(static)
    for (std::size_t s = 0; s < n; ++s)
      if (moving(s)) balls.vel[s].setZero(), balls.spin[s].setZero();
    for (auto& c : clumps) c.vel.setZero(), c.L.setZero();
    fire_ = FireState{kMixStart, 0};
    return;
  }
  // downhill: v <- (1 - a) v + a |v| F/|F|, per ball and per rotation (fixed components
  // keep their velocity: the mixing only acts on free degrees of freedom)
  const double a = fire_.mix;
#pragma omp parallel for schedule(static)
  for (std::size_t s = 0; s < n; ++s) {
    if (!moving(s)) continue;
    const std::uint8_t fix = balls.fix[s];
    auto mix = [&](Vec3& v, Vec3 F, unsigned first_bit) {
      for (int k = 0; k < 3; ++k)
        if (fix & (first_bit << k)) F[k] = 0;
      const double fn = F.norm();
      if (fn == 0) return;
      Vec3 free_v = v;
      for (int k = 0; k < 3; ++k)
        if (fix & (first_bit << k)) free_v[k] = 0;
      const Vec3 mixed = (1 - a) * free_v + a * free_v.norm() / fn * F;
      for (int k = 0; k < 3; ++k)
        if (!(fix & (first_bit << k))) v[k] = mixed[k];
    };
    mix(balls.vel[s], net_force(s), 1u);
    mix(balls.spin[s], net_moment(s), 8u);
  }
  if (++fire_.downhill > kDownhillSteps) fire_.mix *= kMixShrink;
}

}  // namespace talus
