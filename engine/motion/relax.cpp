// FIRE, the fast inertial relaxation engine (Bitzek, Koskinen, Gähler, Moseler and
// Gumbsch, Phys. Rev. Lett. 97, 170201, 2006), for solves that only want the static
// state: after each step the velocities are turned towards the forces while the power
// P = sum F.v stays positive, and stopped when it turns negative. Near jamming (grain
// scaling to a small material pressure) it reaches equilibrium in far fewer steps than
// local damping. The time step may grow past the automatic one while the power stays
// positive (fire_dt_max; FIRE's dt_max). Beyond about sqrt(2) / safety times it a step
// can be unstable (a neighbour moving the other way doubles a contact's stiffness); an
// unstable step turns the power negative within a few steps, which halves the factor.
#include "core/det_sum.hpp"
#include "core/model.hpp"

namespace talus {

namespace {
constexpr double kMixStart = 0.1, kMixShrink = 0.99;
constexpr double kDtGrow = 1.1, kDtShrink = 0.5;
constexpr std::uint32_t kDownhillSteps = 5;  // steps of positive power before mixing less

// The free components of a ball's velocity or spin (fixity bits first_bit << 0..2 set
// mean fixed): FIRE neither counts nor changes the fixed ones.
Vec3 free_part(Vec3 v, std::uint8_t fix, unsigned first_bit) {
  for (int k = 0; k < 3; ++k)
    if (fix & (first_bit << k)) v[k] = 0;
  return v;
}
}  // namespace

void Model::fire_adjust(double dt_max) {
  const std::size_t n = balls.size();
  auto moving = [&](std::size_t s) { return !(balls.flags[s] & kGhost) && balls.clump[s] < 0; };
  auto net_force = [&](std::size_t s) {
    return free_part(balls.force[s] + balls.applied_force_at(s) + balls.mass(s) * gravity, balls.fix[s], 1u);
  };
  auto net_moment = [&](std::size_t s) {
    return free_part(balls.moment[s] + balls.applied_moment_at(s), balls.fix[s], 8u);
  };
  const double power = det_sum<double>(n, [&](std::size_t s) {
    return moving(s) ? net_force(s).dot(balls.vel[s]) + net_moment(s).dot(balls.spin[s]) : 0.0;
  });
  // v <- (1 - a) v + a |v| F/|F| over the free components (a = 0 stops them: uphill)
  const bool uphill = power <= 0;
  const double a = uphill ? 0.0 : fire_.mix;
  auto turn = [&](Vec3& v, const Vec3& F, std::uint8_t fix, unsigned first_bit) {
    const Vec3 free_v = free_part(v, fix, first_bit);
    const double fn = F.norm();
    const Vec3 mixed = uphill ? Vec3::Zero() : fn == 0 ? free_v : Vec3((1 - a) * free_v + a * free_v.norm() / fn * F);
    v += mixed - free_v;  // fixed components are unchanged
  };
#pragma omp parallel for schedule(static)
  for (std::size_t s = 0; s < n; ++s) {
    if (!moving(s)) continue;
    turn(balls.vel[s], net_force(s), balls.fix[s], 1u);
    turn(balls.spin[s], net_moment(s), balls.fix[s], 8u);
  }
  if (uphill) {
    for (auto& c : clumps) c.vel.setZero(), c.L.setZero();
    fire_.mix = kMixStart;
    fire_.downhill = 0;
    fire_.dt_factor = std::max(1.0, fire_.dt_factor * kDtShrink);
  } else if (++fire_.downhill > kDownhillSteps) {
    fire_.mix *= kMixShrink;
    fire_.dt_factor = std::min(dt_max, fire_.dt_factor * kDtGrow);
  }
}

}  // namespace talus
