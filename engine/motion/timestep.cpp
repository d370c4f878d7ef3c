// The time step: automatic (stiffness limit with a safety factor, plus the kinematic
// limit), fixed, or measured over the first N steps and then frozen (physics.md).
#include <cmath>

#include "core/error.hpp"
#include "core/model.hpp"

namespace talus {

bool Model::needs_stiffness() const {
  return timestep.kind == TimestepMode::Auto ||
         (timestep.kind == TimestepMode::Measure &&
          (step_ < timestep.measure_steps || !std::isfinite(measured_dt_)));
}

double Model::compute_dt() {
  if (timestep.kind == TimestepMode::Fixed) {
    require_positive("timestep", "fixed", timestep.fixed);
    return timestep.fixed;
  }
  if (timestep.kind == TimestepMode::Measure && step_ >= timestep.measure_steps &&
      std::isfinite(measured_dt_))
    return measured_dt_;
  require_range("timestep", "safety", timestep.safety, 1e-6, 1.0);
  require_positive("timestep", "max", timestep.max);
  // (here needs_stiffness() holds, so the refresh sums them)
  if (!stiffness_valid_) refresh_forces(0);  // the last gather ran with a fixed time step
  const std::size_t n = balls.size();
  // Kinematic limit: no ball travels more than a twentieth of the skin in one step,
  // |v| dt + |a| dt^2 <= tol, so an approaching pair cannot jump deep into overlap and
  // the candidate lists last at least ten steps.
  const double tol = 0.05 * skin_;
  const double crit = least_m_over_k_;
  double kin = kInf;
#pragma omp parallel for schedule(static) reduction(min : kin)
  for (std::size_t s = 0; s < n; ++s) {
    if (balls.flags[s] & kGhost) continue;
    if (tol > 0) {
      const double v = balls.vel[s].norm();
      const double a =
          (balls.force[s] + balls.applied_force_at(s) + balls.mass(s) * gravity).norm() / balls.mass(s);
      const double denom = v + std::sqrt(v * v + 4 * a * tol);
      if (denom > 0) kin = std::min(kin, 2 * tol / denom);
    }
  }
  for (const auto& w : walls) {
    const double speed = w.velocity.norm();
    if (speed > 0 && tol > 0) kin = std::min(kin, tol / speed);
  }
  // (a FIRE solve may stretch the stiffness limit, never the kinematic one)
  const double stretch = relaxing_ && timestep.kind == TimestepMode::Auto ? fire_.dt_factor : 1.0;
  // crit held the least m/k: its square root is the least sqrt(m/k), to the bit (sqrt is
  // correctly rounded and monotone), with one square root instead of two per ball
  double dt = std::min(timestep.safety * std::sqrt(crit) * stretch, kin);
  if (!std::isfinite(dt)) dt = timestep.max;
  dt = std::min(dt, timestep.max);
  if (timestep.kind == TimestepMode::Measure) measured_dt_ = std::min(measured_dt_, dt);
  return dt;
}

}  // namespace talus
